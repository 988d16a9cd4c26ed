// A framebuffer object: one colour texture (8-bit or float, 1 or 4 channels)
// and optionally a 24-bit depth buffer, of the camera's own size.
#pragma once

#include "gl.hpp"

namespace millfire::render {

enum class TargetFormat {
  grey8,    // monochrome frame
  rgba8,    // colour frame
  grey32f,  // monochrome exposure accumulator
  rgba32f,  // colour exposure accumulator
};

class RenderTarget {
 public:
  RenderTarget(int width, int height, TargetFormat format, bool with_depth);
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;

  void bind() const;  // as the draw framebuffer, with a viewport of its size
  GLuint framebuffer() const { return framebuffer_; }
  GLuint colour_texture() const { return colour_; }
  int width() const { return width_; }
  int height() const { return height_; }
  TargetFormat format() const { return format_; }

 private:
  int width_, height_;
  TargetFormat format_;
  GLuint framebuffer_ = 0, colour_ = 0, depth_ = 0;
};

}  // namespace millfire::render
