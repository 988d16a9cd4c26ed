// Powder grains and balls as ray-cast sphere impostors (no meshes): exact
// perspective outline, per-fragment depth and normal; brightness from the
// sensor's emission table at the grain's temperature plus Lambert ambient.
// Powder goes as point sprites (one vertex per grain, 4x less vertex work
// than quads, which is what limits llvmpipe at 500,000 grains) unless a grain
// could exceed the largest point size; then, and for balls, instanced quads.
#pragma once

#include "camera_view.hpp"
#include "planck_table.hpp"
#include "shader_program.hpp"

namespace millfire::render {

// Point sprites are dropped whole when their centre leaves the clip volume,
// so frames are rendered with this many pixels of unseen margin on each side
// and points are used only for sprites at most twice this size: a grain cut by
// the frame's edge is then still drawn.
constexpr int kGuardBandPx = 16;

// Ball temperature for shading: the steel ball does not burn (docs/model.md).
constexpr float kBallTemperatureK = 298;

class SpherePass {
 public:
  explicit SpherePass(const SensorEmissionTable& table);
  ~SpherePass();
  SpherePass(const SpherePass&) = delete;
  SpherePass& operator=(const SpherePass&) = delete;

  // Copies the snapshot's spheres to GL buffers (once per snapshot, shared by
  // all cameras). Throws std::invalid_argument when array lengths differ.
  void upload(const SceneSnapshot& snapshot);
  // Draws into the bound framebuffer (the view's viewport) with depth test and write.
  void draw(const CameraView& view, const CameraSpec& camera) const;
  // Whether draw() sends the powder as point sprites for this view.
  bool powder_as_points(const CameraView& view, const CameraSpec& camera) const;  // camera: unused today

 private:
  struct SphereBuffers {
    GLuint vertex_array = 0, position = 0, radius = 0, temperature = 0;
    std::size_t capacity = 0, count = 0;
  };
  struct ImpostorProgram {
    ImpostorProgram(const char* name, const char* vertex_source);
    ShaderProgram program;
    GLint camera_from_vial, clip_from_camera, viewport_px, table_scale, gain, ambient, diffuse, colour_camera,
        emission_table;
  };
  void create(SphereBuffers& buffers, bool with_temperature);
  void reserve(SphereBuffers& buffers, std::size_t count);
  void use(const ImpostorProgram& impostor, const CameraView& view, const CameraSpec& camera) const;

  ImpostorProgram quads_, points_;
  GLuint table_texture_ = 0;
  float table_scale_x_ = 0, table_scale_y_ = 0, largest_point_px_ = 1;
  SphereBuffers powder_, balls_;
  float largest_powder_radius_ = 0;
};

}  // namespace millfire::render
