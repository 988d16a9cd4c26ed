// Hands a PointSplat to GL: its signal and depth go up as two textures and
// one full-screen draw writes them where a grain is, with the depth test on,
// so that balls and the vial drawn afterwards hide and are hidden as they
// would be by plain points drawn in GL.
#pragma once

#include "point_splat.hpp"
#include "shader_program.hpp"

namespace millfire::render {

class SplatPass {
 public:
  SplatPass();
  ~SplatPass();
  SplatPass(const SplatPass&) = delete;
  SplatPass& operator=(const SplatPass&) = delete;

  // Draws into the bound framebuffer, whose viewport is the splat's size.
  void draw(const PointSplat& splat);

 private:
  void reserve(int width, int height, int channels);
  ShaderProgram program_;
  GLint signal_uniform_, depth_uniform_;
  GLuint vertex_array_ = 0, signal_texture_ = 0, depth_texture_ = 0;
  int width_ = 0, height_ = 0, channels_ = 0;
};

}  // namespace millfire::render
