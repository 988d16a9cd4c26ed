// Grains a few pixels across go as plain points: one flat square per grain,
// rasterized on the CPU (PointSplat) under a software GL or by GL itself.
// Both give the same frame, and either gives the frame the light that the
// ray-cast impostors give.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/render_test_support.hpp"

namespace millfire::render::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSizePx = 512;
constexpr double kFovDeg = 30, kEyeHeight = 0.2;
constexpr double kSideOverDiameter = 0.8862269;  // a square of the disc's area: sqrt(pi) / 2

double focal_px() { return 0.5 * kSizePx / std::tan(0.5 * kFovDeg * kPi / 180); }

CameraSpec overhead_camera(double ambient, double diffuse, bool colour = false) {
  CameraSpec camera = test_camera({0, 0, kEyeHeight}, {0, 0, 0}, {0, 1, 0}, kFovDeg, kSizePx);
  camera.ambient = ambient;
  camera.diffuse = diffuse;
  camera.colour = colour;
  return camera;
}

// 30,000 grains of 0.1-0.2 mm at random in the vial, a third of them hot, and the ball.
SceneSnapshot fine_powder() {
  SceneSnapshot scene = empty_scene();
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(-1, 1), uniform(0, 1);
  while (scene.powder_position.size() < 30000) {
    const Eigen::Vector3f p(0.028f * unit(random), 0.018f * unit(random), 0.018f * unit(random));
    if (p.y() * p.y() + p.z() * p.z() > 0.018f * 0.018f) continue;
    add_grain(scene, p, 1e-4f * (1 + uniform(random)), uniform(random) < 0.33f ? 900 + 1400 * uniform(random) : 298);
  }
  scene.ball_position.push_back({0.01f, 0, -0.005f});
  scene.ball_radius.push_back(0.006f);
  return scene;
}

double total_signal(const Image& image) {
  double sum = 0;
  for (std::uint8_t value : image.pixels) sum += value;
  return sum;
}

TEST(PlainPoints, CpuAndGlGiveTheSameFrame) {
  const SceneSnapshot scene = fine_powder();
  shared_renderer();  // makes the tests' GL context current
  SceneRenderer cpu(CpuAssist::on), in_gl(CpuAssist::off);
  for (bool colour : {false, true}) {
    const CameraSpec camera = overhead_camera(0.3, 0.5, colour);
    const Image a = render_frame_with(cpu, camera, scene), b = render_frame_with(in_gl, camera, scene);
    ASSERT_EQ(cpu.powder_style(camera_view(camera, scene)), SpherePass::PowderStyle::plain_points);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    long differ = 0, lit = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      lit += a.pixels[i] > 0 || b.pixels[i] > 0;
      differ += std::abs(int(a.pixels[i]) - int(b.pixels[i])) > 1;
    }
    EXPECT_GT(lit, 20000) << "colour " << colour;
    EXPECT_LT(differ, lit / 1000) << "colour " << colour << ": " << differ << " of " << lit << " lit values differ";
  }
}

// The light a grain gives the frame: its disc's area times the mean of the
// impostor's shading over the disc, which one large impostor gives here.
// Totals are over the frame less the empty vial's outline.
TEST(PlainPoints, GrainsGiveTheLightOfTheirDiscs) {
  for (const auto& [ambient, diffuse] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{0.4, 0.5}}) {
    const CameraSpec camera = overhead_camera(ambient, diffuse);
    const double outline = total_signal(render_frame(camera, empty_scene()));
    SceneSnapshot large = empty_scene();
    const double large_radius = 0.008;  // 40 px across: impostor quads or sprites
    add_grain(large, {0, 0, 0}, static_cast<float>(large_radius), 298);
    const double large_disc_px = kPi * std::pow(focal_px() * large_radius / kEyeHeight, 2);
    const double mean_over_disc = (total_signal(render_frame(camera, large)) - outline) / large_disc_px;
    ASSERT_NE(shared_renderer().powder_style(camera_view(camera, large)), SpherePass::PowderStyle::plain_points);

    // Squares of 0.8 and 1 px (a whole pixel gives its disc's light exactly), 3 mm apart, clear
    // of the vial's outline.
    SceneSnapshot small = empty_scene();
    double small_discs_px = 0;
    for (int i = 0; i < 90; ++i) {
      const double side_px = i < 45 ? 0.8 : 1.0;
      const double radius = side_px / (2 * kSideOverDiameter * focal_px() / kEyeHeight);
      add_grain(small, {0.003f * (i % 10 - 4.5f), 0.003f * (i / 10 - 4), 0}, static_cast<float>(radius), 298);
      small_discs_px += kPi * std::pow(focal_px() * radius / kEyeHeight, 2);
    }
    for (CpuAssist where : {CpuAssist::on, CpuAssist::off}) {
      SceneRenderer renderer(where);
      const double mean = (total_signal(render_frame_with(renderer, camera, small)) - outline) / small_discs_px;
      ASSERT_EQ(renderer.powder_style(camera_view(camera, small)), SpherePass::PowderStyle::plain_points);
      EXPECT_NEAR(mean / mean_over_disc, 1, 0.03)
          << "ambient " << ambient << ", diffuse " << diffuse << (where == CpuAssist::on ? ", cpu" : ", gl");
    }
  }
}

}  // namespace
}  // namespace millfire::render::testing
