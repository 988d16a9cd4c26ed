#include <stdexcept>
#include <string>

#include "gl.hpp"

namespace millfire::render {

#define MILLFIRE_GL_DEFINE(type, name) type name = nullptr;
MILLFIRE_GL_FUNCTIONS(MILLFIRE_GL_DEFINE)
#undef MILLFIRE_GL_DEFINE

void use_gl_functions_of(GlProcLoader load, const char* backend) {
  static GlProcLoader loaded_from = nullptr;
  if (load == loaded_from) return;
  loaded_from = nullptr;
#define MILLFIRE_GL_LOAD(type, name)                                                       \
  name = reinterpret_cast<type>(load(#name));                                              \
  if (name == nullptr) {                                                                   \
    throw std::runtime_error(std::string("millfire render: ") + backend +                  \
                             " has no OpenGL function " #name " (needs OpenGL 4.5 core)"); \
  }
  MILLFIRE_GL_FUNCTIONS(MILLFIRE_GL_LOAD)
#undef MILLFIRE_GL_LOAD
  loaded_from = load;
}

std::string gl_description() {
  auto text = [](GLenum name) {
    const GLubyte* value = glGetString(name);
    return value != nullptr ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
  };
  return text(GL_RENDERER) + " / " + text(GL_VERSION);
}

}  // namespace millfire::render
