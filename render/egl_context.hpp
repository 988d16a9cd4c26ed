// GlContext through EGL with no surface: a GPU's driver where one is (the
// NVIDIA driver's EGL device platform runs headless), Mesa's surfaceless
// platform (llvmpipe) elsewhere. libEGL.so.1 is opened when the first
// context is made, so a binary that never asks for EGL does not need it.
#pragma once

#include <string>

#include "gl_context.hpp"

namespace millfire::render {

// Empty where libEGL.so.1 opens here (checked once), else why this backend cannot run.
std::string egl_missing();

class EglContext final : public GlContext {
 public:
  EglContext();
  ~EglContext() override;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() override;
  std::string description() const override;

 private:
  void* display_ = nullptr;  // EGLDisplay, EGLContext: kept opaque so egl.h stays in the .cpp
  void* context_ = nullptr;
  std::string platform_;  // which EGL platform gave the display
};

}  // namespace millfire::render
