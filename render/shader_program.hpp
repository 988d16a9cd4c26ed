// A linked GLSL program; compile and link errors throw with the GL log.
#pragma once

#include <string>

#include "gl.hpp"

namespace millfire::render {

class ShaderProgram {
 public:
  ShaderProgram(const char* name, const char* vertex_source, const char* fragment_source);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { glUseProgram(program_); }
  // Location of a uniform the program must have (throws when it is missing).
  GLint uniform(const char* name) const;

 private:
  std::string name_;
  GLuint program_ = 0;
};

}  // namespace millfire::render
