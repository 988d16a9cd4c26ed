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

bool gl_backend_present(GlBackend backend) {
  return backend == GlBackend::egl ? egl_library_present() : osmesa_library_present();
}

std::unique_ptr<GlContext> make_offscreen_gl_context(GlBackend backend) {
  if (backend == GlBackend::egl) return std::make_unique<EglContext>();
  return std::make_unique<OsmesaContext>();
}

}  // namespace millfire::render
