// Powder grains and balls as ray-cast sphere impostors: one instanced quad per
// sphere, exact silhouette, per-fragment depth and normal; brightness from the
// sensor's emission table at the grain's temperature plus Lambert ambient.
#pragma once

#include "camera_view.hpp"
#include "planck_table.hpp"
#include "shader_program.hpp"

namespace millfire::render {

// Ball temperature for shading: the steel ball does not burn (model.md).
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
  // Draws into the bound framebuffer with depth test and depth write on.
  void draw(const CameraView& view, const CameraSpec& camera) const;

 private:
  struct SphereBuffers {
    GLuint vertex_array = 0, position = 0, radius = 0, temperature = 0;
    std::size_t capacity = 0, count = 0;
  };
  void create(SphereBuffers& buffers, bool with_temperature);
  void reserve(SphereBuffers& buffers, std::size_t count);

  ShaderProgram program_;
  GLint camera_from_vial_, clip_from_camera_, table_scale_, gain_, ambient_, colour_camera_, emission_table_;
  GLuint table_texture_ = 0;
  float table_scale_x_ = 0, table_scale_y_ = 0;
  SphereBuffers powder_, balls_;
};

}  // namespace millfire::render
