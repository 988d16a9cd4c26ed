// The camera's response: Planck emission through a silicon sensor, gain,
// saturation, and the faint ambient light on unreacted grains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/planck_table.hpp"
#include "render/render_test_support.hpp"

namespace millfire::render::testing {
namespace {

const CameraSpec& overhead_camera() {
  static const CameraSpec camera = test_camera({0, 0, 0.2}, {0, 0, 0}, {0, 1, 0});
  return camera;
}

int brightest_pixel(const Image& image) { return *std::max_element(image.pixels.begin(), image.pixels.end()); }

int centre_of_grain(const CameraSpec& camera, float temperature_k) {
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {0, 0, 0}, 0.003f, temperature_k);
  return render_frame(camera, scene).at(128, 128);
}

TEST(Shading, HotterGrainIsBrighter) {
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {-0.01f, 0, 0}, 0.003f, 1500);
  add_grain(scene, {0.01f, 0, 0}, 0.003f, 1800);
  const Image image = render_frame(overhead_camera(), scene);
  const int left = image.at(128 - 24, 128), right = image.at(128 + 24, 128);
  EXPECT_GT(left, 0);
  EXPECT_GT(right, left + 10);
  EXPECT_LT(right, 255) << "1800 K should not saturate at the default gain";
}

TEST(Shading, HottestGrainsSaturateAtDefaultGain) {
  EXPECT_EQ(centre_of_grain(overhead_camera(), 2183), 255);
  EXPECT_EQ(centre_of_grain(overhead_camera(), 2500), 255);
  EXPECT_LT(centre_of_grain(overhead_camera(), 2000), 255);
}

TEST(Shading, BelowNineHundredKelvinEmissionIsBlack) {
  SceneSnapshot scene = empty_scene();
  for (int i = 0; i < 5; ++i) add_grain(scene, {-0.012f + 0.006f * i, 0, 0}, 0.002f, 300.0f + 150.0f * i);  // to 900 K
  EXPECT_EQ(brightest_pixel(render_frame(overhead_camera(), scene)), 0);
  const SensorEmissionTable table;
  EXPECT_LT(255 * table.monochrome(900), 0.5);
  EXPECT_GT(centre_of_grain(overhead_camera(), 1300), 0) << "a grain at 1300 K should glow";
}

TEST(Shading, GainScalesEmission) {
  CameraSpec camera = overhead_camera();
  const int default_gain = centre_of_grain(camera, 1600);
  camera.gain = 3;
  const int triple_gain = centre_of_grain(camera, 1600);
  EXPECT_NEAR(triple_gain, std::min(255, 3 * default_gain), 3);
}

// One cold grain (298 K) at the origin, 3 mm in radius (7.2 px), seen from overhead.
SceneSnapshot one_cold_grain() {
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {0, 0, 0}, 0.003f, 298);
  return scene;
}

TEST(Shading, AmbientLightsAnUnreactedGrainAtItsLevel) {
  CameraSpec camera = overhead_camera();
  camera.ambient = 0.08;
  const SceneSnapshot scene = one_cold_grain();
  const Image image = render_frame(camera, scene);
  EXPECT_NEAR(image.at(128, 128), 0.08 * 255, 1.0) << "face-on: the full ambient level";
  const int rim = image.at(128 + 6, 128);  // radius 7.2 px: near the limb, Lambert dims it
  EXPECT_GT(rim, 0);
  EXPECT_LT(rim, image.at(128, 128));
  EXPECT_EQ(image.at(5, 250), 0) << "background stays black";

  camera.ambient = 0.3;
  EXPECT_NEAR(render_frame(camera, scene).at(128, 128), 0.3 * 255, 1.0);
}

// The key light comes from the image's upper left: a cold grain is lit there, dark at its
// lower right limb.
TEST(Shading, KeyLightShowsAColdGrainFromTheUpperLeft) {
  CameraSpec camera = overhead_camera();
  camera.diffuse = 0.3;
  const Image image = render_frame(camera, one_cold_grain());
  // Where the normal points at the light (it faces the camera there too: the light's z is
  // 0.5) the grain shows the full diffuse level; the gradient runs from upper left to lower
  // right.
  EXPECT_NEAR(brightest_pixel(image), 0.3 * 255, 2.0);
  EXPECT_GT(image.at(128 - 4, 128 - 4), image.at(128 + 2, 128 + 2)) << "(image rows grow downwards)";
  EXPECT_GT(image.at(128 + 2, 128 + 2), image.at(128 + 4, 128 + 4));
  EXPECT_EQ(image.at(5, 250), 0) << "background stays black";
}

TEST(Shading, ColourCameraGivesRgbAndWarmColours) {
  CameraSpec camera = overhead_camera();
  camera.colour = true;
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {-0.01f, 0, 0}, 0.003f, 1600);
  add_grain(scene, {0.01f, 0, 0}, 0.003f, 2183);
  const Image image = render_frame(camera, scene);
  ASSERT_EQ(image.channels, 3);
  const int x_warm = 128 - 24, x_hot = 128 + 24;
  EXPECT_GT(image.at(x_warm, 128, 0), image.at(x_warm, 128, 2)) << "a cooler grain looks red";
  for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at(x_hot, 128, c), 255) << "the hottest saturates white";
}

TEST(SensorEmissionTable, IsOneAtReferenceAndRisesWithTemperature) {
  const SensorEmissionTable table;
  EXPECT_NEAR(table.monochrome(SensorEmissionTable::kReferenceTemperatureK), 1.0, 1e-3);
  double previous = 0;
  for (double t = 600; t <= 3000; t += 100) {
    EXPECT_GT(table.monochrome(t), previous) << t << " K";
    previous = table.monochrome(t);
  }
}

// S(T) = integral over 400-1000 nm of QE(lambda) B_photon(lambda, T), computed here from
// docs/rendering.md's QE points by Simpson's rule at 0.1 nm, independently of the table.
double sensor_signal(double temperature_k) {
  constexpr double h = 6.62607015e-34, c = 2.99792458e8, k = 1.380649e-23;
  constexpr double qe_points[13] = {0.30, 0.40, 0.48, 0.53, 0.55, 0.54, 0.50, 0.45, 0.38, 0.30, 0.21, 0.12, 0.05};
  auto integrand = [&](double nm) {
    const double position = (nm - 400) / 50;
    const int i = std::min(static_cast<int>(position), 11);
    const double qe = qe_points[i] + (qe_points[i + 1] - qe_points[i]) * (position - i);
    const double lambda = nm * 1e-9;
    return qe / (std::pow(lambda, 4) * std::expm1(h * c / (lambda * k * temperature_k)));
  };
  constexpr int intervals = 6000;  // 0.1 nm, even
  double sum = integrand(400) + integrand(1000);
  for (int j = 1; j < intervals; ++j) sum += (j % 2 ? 4 : 2) * integrand(400 + 0.1 * j);
  return sum * 0.1 / 3;
}

// A 10 % hotter grain, 1500 K -> 1650 K: Planck through the sensor gives S(1650)/S(1500) =
// 2.8701 (Wien's law at 700 nm alone would give 3.5, at 900 nm 2.6). The table holds it to
// float precision: both temperatures are entries (2 K steps), each stored as a float
// (relative 6e-8), integrated by the trapezoid rule at 1 nm (which moves the ratio by
// 6e-7), so 1e-5 of the ratio is ample.
TEST(SensorEmissionTable, TenPercentHotterFollowsPlanck) {
  const double expected = sensor_signal(1650) / sensor_signal(1500);
  EXPECT_NEAR(expected, 2.8701, 1e-4) << "the independent integral";
  const SensorEmissionTable table;
  EXPECT_NEAR(table.monochrome(1650) / table.monochrome(1500), expected, 1e-5 * expected);
  EXPECT_NEAR(table.monochrome(1500), sensor_signal(1500) / sensor_signal(2183), 1e-5 * table.monochrome(1500));
}

// The same ratio in rendered pixels, lit by emission alone: the gain puts the 1650 K grain
// at 0.98 of full scale (pixel 250), the 1500 K grain then at 87. Each pixel is rounded to
// the nearest 8-bit level, so the ratio of the two is within expected * (0.5/87 + 0.5/250)
// = 0.022 of Planck's.
TEST(Shading, TenPercentHotterGrainFollowsPlanckInPixels) {
  const double expected = sensor_signal(1650) / sensor_signal(1500);
  CameraSpec camera = overhead_camera();
  camera.ambient = 0;
  camera.diffuse = 0;
  camera.gain = 0.98 / SensorEmissionTable().monochrome(1650);
  const int hot = centre_of_grain(camera, 1650), warm = centre_of_grain(camera, 1500);
  EXPECT_EQ(hot, 250);
  EXPECT_NEAR(warm, 255 * 0.98 / expected, 0.5 + 1e-9);
  EXPECT_NEAR(double(hot) / warm, expected, expected * (0.5 / warm + 0.5 / hot));
}

}  // namespace
}  // namespace millfire::render::testing
