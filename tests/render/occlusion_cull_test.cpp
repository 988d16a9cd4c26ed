// Under a software GL the CPU drops the impostors that cannot show
// (OcclusionCull). The frame must stay the same bit for bit, and in a bed of
// grains most of them must go.
#include "render/occlusion_cull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "render/render_test_support.hpp"

namespace millfire::render::testing {
namespace {

// 22,000 grains of 1 mm at random in a bed 11 mm deep at the vial's bottom
// (they may overlap: only the picture matters here), a fifth of them
// burning, and the ball on them.
SceneSnapshot powder_bed() {
  SceneSnapshot scene = empty_scene();
  std::mt19937 random(11);
  std::uniform_real_distribution<float> x(-0.025f, 0.025f), y(-0.015f, 0.015f), z(-0.015f, -0.004f), uniform(0, 1);
  while (scene.powder_position.size() < 22000) {
    const Eigen::Vector3f p(x(random), y(random), z(random));
    add_grain(scene, p, 0.5e-3f, uniform(random) < 0.2f ? 1200 + 1000 * uniform(random) : 298);
  }
  scene.ball_position.push_back({0.005f, 0.002f, 0.0f});
  scene.ball_radius.push_back(0.006f);
  return scene;
}

TEST(OcclusionCull, DroppingHiddenGrainsLeavesTheFrameTheSame) {
  const SceneSnapshot scene = powder_bed();
  ASSERT_GE(scene.powder_position.size(), kGrainsWorthCulling);
  shared_renderer();  // makes the tests' GL context current
  SceneRenderer assisted(CpuAssist::on), plain(CpuAssist::off);
  struct View {
    const char* name;
    CameraSpec camera;
  };
  CameraSpec overhead = test_camera({0, 0, 0.2}, {0, 0, 0}, {0, 1, 0}, 30, 512);
  overhead.ambient = 0.2;
  overhead.diffuse = 0.5;
  CameraSpec oblique = test_camera({0.05, -0.12, 0.12}, {0, 0, -0.01}, {0, 0, 1}, 25, 384);
  oblique.ambient = 0.3;
  oblique.colour = true;
  CameraSpec close = test_camera({0.01, 0, 0.03}, {0.01, 0, -0.01}, {0, 1, 0}, 40, 256);  // grains cut by the edge
  close.ambient = 0.3;
  for (const View& view : {View{"overhead", overhead}, View{"oblique", oblique}, View{"close", close}}) {
    const Image a = render_frame_with(assisted, view.camera, scene), b = render_frame_with(plain, view.camera, scene);
    ASSERT_NE(assisted.powder_style(camera_view(view.camera, scene)), SpherePass::PowderStyle::plain_points)
        << view.name;
    long differ = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) differ += a.pixels[i] != b.pixels[i];
    EXPECT_EQ(differ, 0) << view.name << ": values that differ with the hidden grains dropped";
  }
}

TEST(OcclusionCull, DropsMostOfABed) {
  const SceneSnapshot scene = powder_bed();
  CameraSpec overhead = test_camera({0, 0, 0.2}, {0, 0, 0}, {0, 1, 0}, 30, 512);
  OcclusionCull cull;
  std::vector<std::uint32_t> visible;
  cull.visible_grains(camera_view(overhead, scene), scene, visible);
  EXPECT_LT(visible.size(), scene.powder_position.size() / 2);
  EXPECT_GT(visible.size(), 1000u) << "the top of the bed shows";
  EXPECT_TRUE(std::is_sorted(visible.begin(), visible.end()));
}

}  // namespace
}  // namespace millfire::render::testing
