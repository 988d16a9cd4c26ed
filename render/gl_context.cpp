#include "gl_context.hpp"

#include <stdexcept>

#include "egl_context.hpp"
#include "osmesa_context.hpp"

namespace millfire::render {

GlBackend gl_backend_named(const std::string& name) {
  if (name == "osmesa") return GlBackend::osmesa;
  if (name == "egl") return GlBackend::egl;
  throw std::invalid_argument("render.backend = \"" + name + "\": must be \"osmesa\" or \"egl\"");
}

std::string gl_backend_missing(GlBackend backend) {
  return backend == GlBackend::egl ? egl_missing() : osmesa_missing();
}

std::unique_ptr<GlContext> make_offscreen_gl_context(GlBackend backend) {
  if (backend == GlBackend::egl) return std::make_unique<EglContext>();
  return std::make_unique<OsmesaContext>();
}

}  // namespace millfire::render
