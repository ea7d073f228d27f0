#pragma once
// A linked GLSL program built from the shader files embedded from shaders/. Compile and link
// errors are reported as "shaders/FILE:LINE:COLUMN: message", like a compiler would.

#include <initializer_list>
#include <string>
#include <string_view>

#include "renderer/gl/gl.h"

namespace rad::gl {

class ShaderProgram {
 public:
  // Files are named by their name in shaders/; the extension (.vert, .frag, .geom, .comp) gives
  // the stage. Throws GlError on a missing file or a compile or link error.
  ShaderProgram(std::initializer_list<std::string_view> files);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  GLuint id() const { return program_; }
  void use() const { glUseProgram(program_); }
  // The location of a uniform; -1 (ignored by glUniform*) if the linker removed it.
  GLint uniform(const char* name) const { return glGetUniformLocation(program_, name); }

 private:
  GLuint program_ = 0;
};

// Rewrites a driver's info log so that each line points at shaders/FILE:LINE:COLUMN.
std::string format_shader_log(std::string_view file, std::string_view log);

}  // namespace rad::gl
