// An off-screen OpenGL 4.5 core context. Rendering goes to framebuffer
// objects owned by the passes, so a context needs no window-system surface of
// any useful size. OSMesa is the only backend today; an EGL (surfaceless)
// backend is the planned replacement since Mesa 25.1 removed OSMesa.
#pragma once

#include <memory>
#include <string>

namespace millfire::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread.
  virtual void make_current() = 0;
  // "GL_RENDERER / GL_VERSION", for logs and benchmark tables.
  virtual std::string description() const = 0;
};

// The default backend (OSMesa). Throws std::runtime_error with a one-line
// message when no GL 4.5 core context can be made.
std::unique_ptr<GlContext> make_offscreen_gl_context();

}  // namespace millfire::render
