// Shared pieces of the render tests: one GL context and renderer for the test
// process, a one-frame render, and an independent pinhole projection.
#pragma once

#include <Eigen/Geometry>

#include "render/footage.hpp"
#include "render/image.hpp"
#include "render/scene_renderer.hpp"

namespace millfire::render::testing {

SceneRenderer& shared_renderer();

// Renders snapshot once with camera (no time stamp) and reads the frame back.
Image render_frame(const CameraSpec& camera, const SceneSnapshot& snapshot);
// The same with a renderer of the test's own (its context current).
Image render_frame_with(SceneRenderer& renderer, const CameraSpec& camera, const SceneSnapshot& snapshot);

// A lab camera at eye looking at target, 256x256, no ambient light.
CameraSpec test_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                       double fov_deg = 30, int size_px = 256);

// A vial large enough to hold the test spheres; no particles.
SceneSnapshot empty_scene();

void add_grain(SceneSnapshot& scene, const Eigen::Vector3f& position_vial, float radius_m, float temperature_k);

// Pixels at least threshold: their count, and their centroid (x right, y down,
// pixel centres at +0.5).
struct LitRegion {
  long count = 0;
  double centroid_x = 0, centroid_y = 0;
};
LitRegion lit_region(const Image& image, int threshold);

}  // namespace millfire::render::testing
