#include "render/render_test_support.hpp"

#include <memory>

#include "render/gl_context.hpp"

namespace millfire::render::testing {

namespace {

// Recorders under test make their own contexts current, so every use of the
// shared renderer makes its context current again first.
struct SharedGl {
  std::unique_ptr<GlContext> context = make_offscreen_gl_context();
  SceneRenderer renderer;
};

SharedGl& shared_gl() {
  static SharedGl gl;
  gl.context->make_current();
  return gl;
}

}  // namespace

SceneRenderer& shared_renderer() { return shared_gl().renderer; }

Image render_frame(const CameraSpec& camera, const SceneSnapshot& snapshot) {
  return render_frame_with(shared_renderer(), camera, snapshot);
}

Image render_frame_with(SceneRenderer& renderer, const CameraSpec& camera, const SceneSnapshot& snapshot) {
  CameraFilm film(camera);
  renderer.upload(snapshot);
  renderer.render(camera, snapshot, film);
  Image image;
  renderer.read_frame(film, image);
  return image;
}

CameraSpec test_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                       double fov_deg, int size_px) {
  CameraSpec camera;
  camera.name = "test";
  camera.position_m = eye;
  camera.target_m = target;
  camera.up = up;
  camera.fov_deg = fov_deg;
  camera.width_px = size_px;
  camera.height_px = size_px;
  camera.ambient = 0;
  camera.diffuse = 0;
  return camera;
}

SceneSnapshot empty_scene() {
  SceneSnapshot scene;
  scene.vial_radius_m = 0.019;
  scene.vial_half_length_m = 0.029;
  return scene;
}

void add_grain(SceneSnapshot& scene, const Eigen::Vector3f& position_vial, float radius_m, float temperature_k) {
  scene.powder_position.push_back(position_vial);
  scene.powder_radius.push_back(radius_m);
  scene.powder_temperature.push_back(temperature_k);
}

LitRegion lit_region(const Image& image, int threshold) {
  LitRegion region;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y) >= threshold) {
        ++region.count;
        region.centroid_x += x + 0.5;
        region.centroid_y += y + 0.5;
      }
  if (region.count > 0) {
    region.centroid_x /= region.count;
    region.centroid_y /= region.count;
  }
  return region;
}

}  // namespace millfire::render::testing
