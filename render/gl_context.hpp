// An off-screen OpenGL 4.5 core context. Rendering goes to framebuffer
// objects owned by the passes, so a context needs no window-system surface of
// any useful size. Two backends: OSMesa (Mesa's llvmpipe, linked) and EGL
// with no surface (a GPU's driver, or Mesa's llvmpipe; libEGL opened at run
// time). GL entry points come from the backend (gl.hpp).
#pragma once

#include <memory>
#include <string>

namespace millfire::render {

enum class GlBackend { osmesa, egl };

// "osmesa" or "egl" (render.backend); throws std::invalid_argument otherwise.
GlBackend gl_backend_named(const std::string& name);

// Empty where the backend's library opens here (libOSMesa, libEGL), else one
// line on why the backend cannot run and what to choose instead. Making a
// context may still fail (EGL without a display).
std::string gl_backend_missing(GlBackend backend);

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current on the calling thread.
  virtual void make_current() = 0;
  // "GL_RENDERER / GL_VERSION", for logs and benchmark tables.
  virtual std::string description() const = 0;
};

// Throws std::runtime_error with a one-line message when the backend cannot
// make a GL 4.5 core context.
std::unique_ptr<GlContext> make_offscreen_gl_context(GlBackend backend = GlBackend::osmesa);

}  // namespace millfire::render
