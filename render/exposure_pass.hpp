// Motion blur: sub-frames rendered over the exposure are summed in a float
// target and their mean written back into the 8-bit frame, as a sensor
// integrates light while its shutter is open.
#pragma once

#include "render_target.hpp"
#include "shader_program.hpp"

namespace millfire::render {

class ExposurePass {
 public:
  ExposurePass();
  ~ExposurePass();
  ExposurePass(const ExposurePass&) = delete;
  ExposurePass& operator=(const ExposurePass&) = delete;

  // exposure += subframe (exposure = subframe when first).
  void accumulate(const RenderTarget& subframe, const RenderTarget& exposure, bool first) const;
  // frame = exposure / subframes.
  void resolve(const RenderTarget& exposure, const RenderTarget& frame, int subframes) const;

 private:
  void draw_weighted(const RenderTarget& source, float weight) const;
  ShaderProgram program_;
  GLint source_, weight_;
  GLuint vertex_array_ = 0;
};

}  // namespace millfire::render
