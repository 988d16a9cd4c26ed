#include "splat_pass.hpp"

#include "shaders.hpp"

namespace millfire::render {

namespace {

constexpr GLint kSignalTextureUnit = 0, kDepthTextureUnit = 1;

void make_texture(GLuint& texture) {
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace

SplatPass::SplatPass()
    : program_("point splat", shaders::fullscreen_vertex, shaders::splat_fragment),
      signal_uniform_(program_.uniform("splat_signal")), depth_uniform_(program_.uniform("splat_depth")) {
  glGenVertexArrays(1, &vertex_array_);  // the full-screen triangle needs no attributes
  make_texture(signal_texture_);
  make_texture(depth_texture_);
}

SplatPass::~SplatPass() {
  const GLuint textures[] = {signal_texture_, depth_texture_};
  glDeleteTextures(2, textures);
  glDeleteVertexArrays(1, &vertex_array_);
}

void SplatPass::reserve(int width, int height, int channels) {
  if (width == width_ && height == height_ && channels == channels_) return;
  glBindTexture(GL_TEXTURE_2D, signal_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, channels == 1 ? GL_R8 : GL_RGBA8, width, height, 0, channels == 1 ? GL_RED : GL_RGBA,
               GL_UNSIGNED_BYTE, nullptr);
  glBindTexture(GL_TEXTURE_2D, depth_texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
  glBindTexture(GL_TEXTURE_2D, 0);
  width_ = width;
  height_ = height;
  channels_ = channels;
}

void SplatPass::draw(const PointSplat& splat) {
  reserve(splat.width(), splat.height(), splat.channels());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glActiveTexture(GL_TEXTURE0 + kSignalTextureUnit);
  glBindTexture(GL_TEXTURE_2D, signal_texture_);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, channels_ == 1 ? GL_RED : GL_RGBA, GL_UNSIGNED_BYTE,
                  splat.signal().data());
  glActiveTexture(GL_TEXTURE0 + kDepthTextureUnit);
  glBindTexture(GL_TEXTURE_2D, depth_texture_);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RED, GL_FLOAT, splat.depth().data());

  program_.use();
  glUniform1i(signal_uniform_, kSignalTextureUnit);
  glUniform1i(depth_uniform_, kDepthTextureUnit);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0 + kSignalTextureUnit);
  glBindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace millfire::render
