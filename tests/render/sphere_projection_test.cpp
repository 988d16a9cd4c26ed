// Geometry of the sphere impostors: where a grain lands in the image, how big
// it is, and which of two overlapping grains is seen.
#include <gtest/gtest.h>

#include <cmath>

#include "render/render_test_support.hpp"

namespace millfire::render::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The paper's SPEX pose at rest: vial centre at lab (0.10, 0, 0), axis along lab y.
Eigen::Isometry3d spex_rest_pose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(0.10, 0, 0));
  pose.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  return pose;
}

TEST(SphereProjection, GrainLandsOnItsPinholeDisc) {
  SceneSnapshot scene = empty_scene();
  scene.vial_pose = spex_rest_pose();
  const Eigen::Vector3f grain_vial(0.012f, -0.02f, 0.004f);
  const float radius = 0.003f;
  add_grain(scene, grain_vial, radius, 2183);
  // Looking straight down at the vial centre, lab +x to the right, lab +y up.
  const int size = 512;
  const double fov_deg = 30;
  const CameraSpec camera = test_camera({0.10, 0, 0.25}, {0.10, 0, 0}, {0, 1, 0}, fov_deg, size);
  const Image image = render_frame(camera, scene);

  // The pinhole model, by hand: lab position, then camera coordinates.
  const Eigen::Vector3d lab = scene.vial_pose * grain_vial.cast<double>();
  const double right = lab.x() - 0.10, up = lab.y(), depth = 0.25 - lab.z();
  const double focal_px = 0.5 * size / std::tan(0.5 * fov_deg * kPi / 180);
  const double expected_x = 0.5 * size + focal_px * right / depth;
  const double expected_y = 0.5 * size - focal_px * up / depth;
  const double distance = std::sqrt(right * right + up * up + depth * depth);
  const double expected_radius_px = focal_px * radius / std::sqrt(distance * distance - radius * radius);

  const LitRegion disc = lit_region(image, 128);
  ASSERT_GT(disc.count, 0) << "the grain is not in the frame";
  EXPECT_NEAR(disc.centroid_x, expected_x, 0.5);
  EXPECT_NEAR(disc.centroid_y, expected_y, 0.5);
  EXPECT_NEAR(std::sqrt(disc.count / kPi), expected_radius_px, 1.0);
  EXPECT_GT(expected_radius_px, 8) << "test needs a disc of several pixels";
}

TEST(SphereProjection, RidingCameraDoesNotSeeTheVialMove) {
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {0.01f, 0.002f, 0.0f}, 0.002f, 2183);
  CameraSpec riding = test_camera({0, 0, 0.15}, {0, 0, 0}, {0, 1, 0});
  riding.frame = CameraFrame::vial;
  CameraSpec fixed = riding;
  fixed.frame = CameraFrame::lab;

  const Image riding_at_rest = render_frame(riding, scene);
  const Image fixed_at_rest = render_frame(fixed, scene);
  scene.vial_pose.translate(Eigen::Vector3d(0.02, 0.0, 0.003));
  const Image riding_moved = render_frame(riding, scene);
  const Image fixed_moved = render_frame(fixed, scene);

  EXPECT_EQ(riding_at_rest.pixels, riding_moved.pixels);
  EXPECT_NE(fixed_at_rest.pixels, fixed_moved.pixels);
  EXPECT_GT(lit_region(fixed_moved, 128).centroid_x, lit_region(fixed_at_rest, 128).centroid_x + 10)
      << "moving the vial along lab +x moves the grain right in a lab camera";
}

// Two grains on one line of sight: the nearer one must be seen where they
// overlap, whichever is hotter and whichever comes first in the arrays.
TEST(SphereProjection, NearerGrainHidesFartherOne) {
  const Eigen::Vector3f near_grain(0, 0, 0.010f), far_grain(0.004f, 0, -0.005f);
  const float near_radius = 0.003f, far_radius = 0.005f;
  const CameraSpec camera = test_camera({0, 0, 0.2}, {0, 0, 0}, {0, 1, 0});
  const int warm_value = static_cast<int>(std::lround(255 * shared_renderer().emission_table().monochrome(1700)));
  ASSERT_GT(warm_value, 20);
  ASSERT_LT(warm_value, 200);

  struct Case {
    float near_temperature, far_temperature;
    bool near_first;
  };
  for (const Case& c :
       {Case{1700, 2183, true}, Case{1700, 2183, false}, Case{2183, 1700, true}, Case{2183, 1700, false}}) {
    SceneSnapshot scene = empty_scene();
    if (c.near_first) add_grain(scene, near_grain, near_radius, c.near_temperature);
    add_grain(scene, far_grain, far_radius, c.far_temperature);
    if (!c.near_first) add_grain(scene, near_grain, near_radius, c.near_temperature);
    const Image image = render_frame(camera, scene);
    const int near_value = c.near_temperature > 2000 ? 255 : warm_value;
    const int far_value = c.far_temperature > 2000 ? 255 : warm_value;
    SCOPED_TRACE(::testing::Message() << "near " << c.near_temperature << " K, far " << c.far_temperature
                                      << " K, near first: " << c.near_first);
    // Image centre: inside both discs. The far grain's right edge: only it.
    EXPECT_NEAR(image.at(128, 128), near_value, 2);
    // Near disc: radius 7.5 px about 128; far disc: radius 11.7 px about 137.3.
    const int far_only_x = 128 + 15;
    EXPECT_NEAR(image.at(far_only_x, 128), far_value, 2);
  }
}

}  // namespace
}  // namespace millfire::render::testing

namespace millfire::render::testing {
namespace {

// A grain whose centre lies just outside the frame must still show its
// inner part (point sprites are clipped by their centre in plain GL).
TEST(SphereProjection, GrainCutByTheFrameEdgeIsStillDrawn) {
  const CameraSpec camera = test_camera({0, 0, 0.2}, {0, 0, 0}, {0, 1, 0});
  // Frame half-width at depth 0.2 m: 0.2 tan 15 deg = 53.6 mm; centre 1 mm outside it.
  SceneSnapshot scene = empty_scene();
  add_grain(scene, {-0.0546f, 0, 0}, 0.003f, 2183);
  const Image image = render_frame(camera, scene);
  ASSERT_EQ(shared_renderer().powder_style(camera_view(camera, scene)), SpherePass::PowderStyle::impostor_points);
  EXPECT_EQ(image.at(0, 128), 255);
  EXPECT_EQ(image.at(4, 128), 255);
}

// Close up, grains can be larger than the largest point sprite; the quad path
// must then give the same disc.
TEST(SphereProjection, CloseUpGrainUsesQuadsAndKeepsItsSize) {
  const CameraSpec camera = test_camera({0, 0, 0.012}, {0, 0, 0}, {0, 1, 0}, 30, 512);
  SceneSnapshot scene = empty_scene();
  scene.vial_radius_m = scene.vial_half_length_m = 0.004;  // near plane close to the camera
  add_grain(scene, {0, 0, 0}, 0.003f, 2183);
  const Image image = render_frame(camera, scene);
  ASSERT_EQ(shared_renderer().powder_style(camera_view(camera, scene)), SpherePass::PowderStyle::impostor_quads);
  const double focal_px = 256 / std::tan(15 * kPi / 180);
  const double expected_radius_px = focal_px * 0.003 / std::sqrt(0.012 * 0.012 - 0.003 * 0.003);
  const LitRegion disc = lit_region(image, 128);
  EXPECT_NEAR(std::sqrt(disc.count / kPi), expected_radius_px, 1.5);
  EXPECT_GT(expected_radius_px, 128) << "wider than a 255 px point sprite";
}

}  // namespace
}  // namespace millfire::render::testing
