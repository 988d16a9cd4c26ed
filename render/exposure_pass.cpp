#include "exposure_pass.hpp"

#include "shaders.hpp"

namespace millfire::render {

ExposurePass::ExposurePass()
    : program_("exposure", shaders::fullscreen_vertex, shaders::weighted_copy_fragment),
      source_(program_.uniform("source")), weight_(program_.uniform("weight")) {
  glGenVertexArrays(1, &vertex_array_);  // the full-screen triangle needs no attributes
}

ExposurePass::~ExposurePass() { glDeleteVertexArrays(1, &vertex_array_); }

void ExposurePass::draw_weighted(const RenderTarget& source, float weight) const {
  program_.use();
  glUniform1i(source_, 0);
  glUniform1f(weight_, weight);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, source.colour_texture());
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
}

void ExposurePass::accumulate(const RenderTarget& subframe, const RenderTarget& exposure, bool first) const {
  exposure.bind();
  if (first) {
    glDisable(GL_BLEND);
  } else {
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
  }
  draw_weighted(subframe, 1.0f);
  glDisable(GL_BLEND);
}

void ExposurePass::resolve(const RenderTarget& exposure, const RenderTarget& frame, int subframes) const {
  frame.bind();
  glDisable(GL_BLEND);
  draw_weighted(exposure, 1.0f / static_cast<float>(subframes));
}

}  // namespace millfire::render
