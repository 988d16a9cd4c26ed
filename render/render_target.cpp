#include "render_target.hpp"

#include <stdexcept>
#include <string>

namespace millfire::render {

namespace {

GLenum internal_format(TargetFormat format) {
  switch (format) {
    case TargetFormat::grey8:
      return GL_R8;
    case TargetFormat::rgba8:
      return GL_RGBA8;
    case TargetFormat::grey32f:
      return GL_R32F;
    case TargetFormat::rgba32f:
      return GL_RGBA32F;
  }
  return GL_RGBA8;
}

}  // namespace

RenderTarget::RenderTarget(int width, int height, TargetFormat format, bool with_depth)
    : width_(width), height_(height), format_(format) {
  glGenTextures(1, &colour_);
  glBindTexture(GL_TEXTURE_2D, colour_);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal_format(format), width, height);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);

  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
  if (with_depth) {
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  }
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("millfire render: framebuffer " + std::to_string(width) + "x" + std::to_string(height) +
                             " is incomplete (status 0x" + std::to_string(status) + ")");
  }
}

RenderTarget::~RenderTarget() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &colour_);
  if (depth_ != 0) glDeleteRenderbuffers(1, &depth_);
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

}  // namespace millfire::render
