// The camera's response: Planck emission through a silicon sensor, gain,
// saturation, and the faint ambient light on unreacted grains.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/planck_table.hpp"
#include "render_test_support.hpp"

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
  // Wien limit at 700 nm-ish: a 10 % hotter grain gives several times the signal.
  EXPECT_GT(table.monochrome(1650) / table.monochrome(1500), 2.0);
}

}  // namespace
}  // namespace millfire::render::testing
