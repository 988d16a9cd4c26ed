#include "egl_context.hpp"

#include <stdexcept>
#include <string>

#if __has_include(<EGL/egl.h>)
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <vector>

#include "gl.hpp"
#include "shared_library.hpp"

namespace millfire::render {

namespace {

constexpr int kMostDevices = 16;

// libEGL.so.1 (GLVND's or a driver's), opened once and kept.
struct EglLibrary {
  PFNEGLGETPROCADDRESSPROC get_proc_address = nullptr;
  PFNEGLGETERRORPROC get_error = nullptr;
  PFNEGLQUERYSTRINGPROC query_string = nullptr;
  PFNEGLGETDISPLAYPROC get_display = nullptr;
  PFNEGLINITIALIZEPROC initialize = nullptr;
  PFNEGLBINDAPIPROC bind_api = nullptr;
  PFNEGLCHOOSECONFIGPROC choose_config = nullptr;
  PFNEGLCREATECONTEXTPROC create_context = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context = nullptr;
  PFNEGLMAKECURRENTPROC make_current = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;  // EGL_EXT_platform_base
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;               // EGL_EXT_device_enumeration
};

const EglLibrary& egl_library() {
  static const EglLibrary library = [] {
    void* handle = open_first_library({"libEGL.so.1"});
    if (handle == nullptr) throw std::runtime_error("millfire render: " + egl_missing());
    EglLibrary l;
    const auto symbol = [&](auto& function, const char* name) { take_symbol(handle, function, name, "libEGL.so.1"); };
    symbol(l.get_proc_address, "eglGetProcAddress");
    symbol(l.get_error, "eglGetError");
    symbol(l.query_string, "eglQueryString");
    symbol(l.get_display, "eglGetDisplay");
    symbol(l.initialize, "eglInitialize");
    symbol(l.bind_api, "eglBindAPI");
    symbol(l.choose_config, "eglChooseConfig");
    symbol(l.create_context, "eglCreateContext");
    symbol(l.destroy_context, "eglDestroyContext");
    symbol(l.make_current, "eglMakeCurrent");
    l.get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(l.get_proc_address("eglGetPlatformDisplayEXT"));
    l.query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(l.get_proc_address("eglQueryDevicesEXT"));
    return l;
  }();
  return library;
}

bool has_extension(const char* extensions, const std::string& name) {
  if (extensions == nullptr) return false;
  const std::string list = std::string(" ") + extensions + " ";
  return list.find(" " + name + " ") != std::string::npos;
}

// The displays to try, best first: each EGL device (a GPU's driver lists its
// GPUs here and runs headless), Mesa's surfaceless platform, the default.
std::vector<std::pair<EGLDisplay, std::string>> candidate_displays(const EglLibrary& egl) {
  std::vector<std::pair<EGLDisplay, std::string>> displays;
  const char* client_extensions = egl.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (egl.get_platform_display != nullptr) {
    if (egl.query_devices != nullptr && has_extension(client_extensions, "EGL_EXT_platform_device")) {
      EGLDeviceEXT devices[kMostDevices];
      EGLint count = 0;
      if (egl.query_devices(kMostDevices, devices, &count)) {
        for (EGLint i = 0; i < count; ++i) {
          EGLDisplay display = egl.get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (display != EGL_NO_DISPLAY) displays.emplace_back(display, "EGL device " + std::to_string(i));
        }
      }
    }
    if (has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay display = egl.get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (display != EGL_NO_DISPLAY) displays.emplace_back(display, "EGL surfaceless");
    }
  }
  EGLDisplay display = egl.get_display(EGL_DEFAULT_DISPLAY);
  if (display != EGL_NO_DISPLAY) displays.emplace_back(display, "EGL default display");
  return displays;
}

}  // namespace

std::string egl_missing() {
  static const bool present = library_opens({"libEGL.so.1"});
  return present ? ""
                 : "render.backend = \"egl\" needs libEGL.so.1 (a GPU driver's, or Debian's libegl1 with "
                   "libegl-mesa0), which this machine lacks; render.backend = \"osmesa\" renders without it";
}

EglContext::EglContext() {
  const EglLibrary& egl = egl_library();
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  const EGLint context_attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  std::string tried;
  for (const auto& [display, name] : candidate_displays(egl)) {
    EGLint major = 0, minor = 0;
    if (!egl.initialize(display, &major, &minor)) {
      tried += " " + name + ": eglInitialize failed;";
      continue;
    }
    const char* extensions = egl.query_string(display, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
      tried += " " + name + ": no EGL_KHR_surfaceless_context;";
      continue;
    }
    if (!egl.bind_api(EGL_OPENGL_API)) {
      tried += " " + name + ": no desktop OpenGL;";
      continue;
    }
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!egl.choose_config(display, config_attributes, &config, 1, &configs) || configs == 0) {
      if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
        tried += " " + name + ": no OpenGL config;";
        continue;
      }
      config = EGL_NO_CONFIG_KHR;
    }
    EGLContext context = egl.create_context(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) {
      tried += " " + name + ": no OpenGL 4.5 core context;";
      continue;
    }
    if (!egl.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      egl.destroy_context(display, context);
      tried += " " + name + ": eglMakeCurrent failed;";
      continue;
    }
    display_ = display;
    context_ = context;
    platform_ = name;
    make_current();
    return;
  }
  if (tried.empty()) tried = " no EGL display;";
  tried.pop_back();
  throw std::runtime_error("millfire render: EGL could not make an OpenGL 4.5 core context (" + tried.substr(1) +
                           "); render.backend = \"osmesa\" renders without a GPU");
}

EglContext::~EglContext() {
  // The display stays initialised: another context may share it.
  const EglLibrary& egl = egl_library();
  if (egl.make_current != nullptr) egl.make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  egl.destroy_context(display_, static_cast<EGLContext>(context_));
}

void EglContext::make_current() {
  const EglLibrary& egl = egl_library();
  if (!egl.make_current(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_)))
    throw std::runtime_error("millfire render: eglMakeCurrent failed (EGL error " + std::to_string(egl.get_error()) +
                             ")");
  use_gl_functions_of(egl.get_proc_address, "EGL");
}

std::string EglContext::description() const { return gl_description() + " (" + platform_ + ")"; }

}  // namespace millfire::render

#else  // built without EGL's headers

namespace millfire::render {

std::string egl_missing() {
  return "render.backend = \"egl\": this millfire was built without EGL's headers (Debian package libegl-dev; "
         "then build again); render.backend = \"osmesa\" renders without them";
}

EglContext::EglContext() { throw std::runtime_error("millfire render: " + egl_missing()); }
EglContext::~EglContext() = default;
void EglContext::make_current() {}
std::string EglContext::description() const { return "EGL (not built)"; }

}  // namespace millfire::render

#endif
