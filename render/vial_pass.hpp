// The transparent quartz vial as a faint outline: a line loop at each end
// (and one at the middle) and lines along the side, blended over the spheres
// and hidden where a sphere is in front of them.
#pragma once

#include "camera_view.hpp"
#include "shader_program.hpp"

namespace millfire::render {

// The outline is lit by the same ambient light as the powder: this many
// times the camera's ambient level, blended at kVialOpacity.
constexpr float kVialOutlineToAmbient = 3.0f;
constexpr float kVialOpacity = 0.35f;

class VialPass {
 public:
  VialPass();
  ~VialPass();
  VialPass(const VialPass&) = delete;
  VialPass& operator=(const VialPass&) = delete;

  // Draws into the bound framebuffer after the spheres (depth test, no depth write).
  void draw(const CameraView& view, const CameraSpec& camera, const SceneSnapshot& snapshot) const;

 private:
  ShaderProgram program_;
  GLint clip_from_vial_, cylinder_scale_, outline_, opacity_;
  GLuint vertex_array_ = 0, vertices_ = 0;
  GLsizei vertex_count_ = 0;
};

}  // namespace millfire::render
