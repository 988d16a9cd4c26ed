#include "osmesa_context.hpp"

// gl.hpp (glcorearb.h) must come before osmesa.h, whose gl.h would hide
// glcorearb.h's GL 1.x function types.
// clang-format off
#include "gl.hpp"
#include "shared_library.hpp"
#include <GL/osmesa.h>
// clang-format on
#include <dlfcn.h>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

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

// libOSMesa, opened when the first context is made: a binary that renders
// only through EGL (a GPU machine) does not need it.
struct OsmesaLibrary {
  decltype(&OSMesaCreateContextAttribs) create_context = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address = nullptr;
};

const std::initializer_list<const char*> kOsmesaNames = {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};

const OsmesaLibrary& osmesa_library() {
  static const OsmesaLibrary library = [] {
    void* handle = open_first_library(kOsmesaNames);
    if (handle == nullptr) throw std::runtime_error("millfire render: " + osmesa_missing());
    OsmesaLibrary l;
    const auto symbol = [&](auto& function, const char* name) { take_symbol(handle, function, name, "libOSMesa"); };
    symbol(l.create_context, "OSMesaCreateContextAttribs");
    symbol(l.destroy_context, "OSMesaDestroyContext");
    symbol(l.make_current, "OSMesaMakeCurrent");
    symbol(l.get_proc_address, "OSMesaGetProcAddress");
    return l;
  }();
  return library;
}

}  // namespace

std::string osmesa_missing() {
  static const bool present = library_opens(kOsmesaNames);
  return present ? ""
                 : "render.backend = \"osmesa\" needs libOSMesa.so.8 (Debian package libosmesa6), which this "
                   "machine lacks; render.backend = \"egl\" renders through a GPU's driver or Mesa's EGL";
}

OsmesaContext::OsmesaContext() : placeholder_buffer_(kPlaceholderSize * kPlaceholderSize * 4, 0) {
  const OsmesaLibrary& osmesa = osmesa_library();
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
  OSMesaContext context = osmesa.create_context(attributes, nullptr);
  if (context == nullptr) {
    throw std::runtime_error(
        "millfire render: OSMesa could not create an OpenGL 4.5 core context "
        "(needs Mesa with llvmpipe, Debian package libosmesa6; try LIBGL_ALWAYS_SOFTWARE=1)");
  }
  context_ = context;
  make_current();
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) osmesa_library().destroy_context(static_cast<OSMesaContext>(context_));
}

void OsmesaContext::make_current() {
  const OsmesaLibrary& osmesa = osmesa_library();
  if (!osmesa.make_current(static_cast<OSMesaContext>(context_), placeholder_buffer_.data(), GL_UNSIGNED_BYTE,
                           kPlaceholderSize, kPlaceholderSize)) {
    throw std::runtime_error("millfire render: OSMesaMakeCurrent failed");
  }
  use_gl_functions_of(osmesa.get_proc_address, "OSMesa");
}

std::string OsmesaContext::description() const { return gl_description(); }

}  // namespace millfire::render
