#include "osmesa_context.hpp"

#include <GL/osmesa.h>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "gl.hpp"

namespace millfire::render {

namespace {

constexpr int kPlaceholderSize = 4;  // pixels per side of the unused default buffer
constexpr int kHeapSlackBytes = 256 << 20;

// llvmpipe reads LP_NUM_THREADS when its screen is created. Its default is the
// core count, which is right here, but say so explicitly unless the user chose.
void choose_llvmpipe_threads() {
  if (std::getenv("LP_NUM_THREADS") != nullptr) return;
  unsigned cores = std::thread::hardware_concurrency();
  if (cores == 0) cores = 2;
  setenv("LP_NUM_THREADS", std::to_string(cores).c_str(), 0);
}

// llvmpipe allocates its binned scene afresh for every frame (tens of MB at
// 500,000 spheres); glibc gives that memory back to the kernel on free and
// page-faults it in again next frame, which cost about a third of the frame
// time in the benchmark. Keeping 256 MiB of slack at the heap top avoids it.
// Process-wide, and left alone when the user set MALLOC_TOP_PAD_.
void keep_heap_slack_for_llvmpipe() {
#ifdef __GLIBC__
  static bool done = false;
  if (done || std::getenv("MALLOC_TOP_PAD_") != nullptr) return;
  mallopt(M_TOP_PAD, kHeapSlackBytes);
  done = true;
#endif
}

}  // namespace

OsmesaContext::OsmesaContext() : placeholder_buffer_(kPlaceholderSize * kPlaceholderSize * 4, 0) {
  choose_llvmpipe_threads();
  keep_heap_slack_for_llvmpipe();
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) {
    throw std::runtime_error(
        "millfire render: OSMesa could not create an OpenGL 4.5 core context "
        "(needs Mesa with llvmpipe, Debian package libosmesa6; try LIBGL_ALWAYS_SOFTWARE=1)");
  }
  context_ = context;
  make_current();
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), placeholder_buffer_.data(), GL_UNSIGNED_BYTE,
                         kPlaceholderSize, kPlaceholderSize)) {
    throw std::runtime_error("millfire render: OSMesaMakeCurrent failed");
  }
}

std::string OsmesaContext::description() const {
  auto text = [](GLenum name) {
    const GLubyte* value = glGetString(name);
    return value != nullptr ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
  };
  return text(GL_RENDERER) + " / " + text(GL_VERSION);
}

std::unique_ptr<GlContext> make_offscreen_gl_context() { return std::make_unique<OsmesaContext>(); }

}  // namespace millfire::render
