#include "renderer/gl/shader_program.h"

#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "renderer/gl/gl_context.h"
#include "shaders/embedded_shaders.h"

namespace rad::gl {
namespace {

GLenum stage_of(std::string_view file) {
  auto ends_with = [&](std::string_view suffix) {
    return file.size() >= suffix.size() && file.substr(file.size() - suffix.size()) == suffix;
  };
  if (ends_with(".vert")) return GL_VERTEX_SHADER;
  if (ends_with(".frag")) return GL_FRAGMENT_SHADER;
  if (ends_with(".geom")) return GL_GEOMETRY_SHADER;
  if (ends_with(".comp")) return GL_COMPUTE_SHADER;
  throw GlError("shaders/" + std::string(file) +
                ": unknown shader stage (use .vert, .frag, "
                ".geom or .comp)");
}

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

GLuint compile(std::string_view file) {
  const std::optional<std::string_view> source = embedded_shader(file);
  if (!source) throw GlError("shaders/" + std::string(file) + ": no such embedded shader");
  const GLuint shader = glCreateShader(stage_of(file));
  const char* text = source->data();
  const GLint length = static_cast<GLint>(source->size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = info_log(shader, false);
    glDeleteShader(shader);
    throw GlError(format_shader_log(file, log));
  }
  return shader;
}

}  // namespace

std::string format_shader_log(std::string_view file, std::string_view log) {
  // Mesa writes "0:LINE(COLUMN): error: ...", NVIDIA "0(LINE) : error C1234: ...".
  static const std::regex mesa(R"(^\s*\d+:(\d+)\((\d+)\):\s*(.*)$)");
  static const std::regex nvidia(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");
  const std::string prefix = "shaders/" + std::string(file) + ":";
  std::istringstream lines{std::string(log)};
  std::string line;
  std::string out;
  std::smatch match;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (!out.empty()) out += '\n';
    if (std::regex_match(line, match, mesa)) {
      out += prefix + match[1].str() + ":" + match[2].str() + ": " + match[3].str();
    } else if (std::regex_match(line, match, nvidia)) {
      out += prefix + match[1].str() + ": " + match[2].str();
    } else {
      out += prefix + " " + line;
    }
  }
  return out.empty() ? prefix + " failed to compile (the driver gave no log)" : out;
}

ShaderProgram::ShaderProgram(std::initializer_list<std::string_view> files) {
  std::vector<GLuint> shaders;
  try {
    for (std::string_view file : files) shaders.push_back(compile(file));
  } catch (...) {
    for (GLuint shader : shaders) glDeleteShader(shader);
    throw;
  }
  program_ = glCreateProgram();
  for (GLuint shader : shaders) glAttachShader(program_, shader);
  glLinkProgram(program_);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string names;
    for (std::string_view file : files) names += (names.empty() ? "" : " + ") + std::string(file);
    const std::string log = info_log(program_, true);
    glDeleteProgram(program_);
    throw GlError("shaders/" + names + ": link failed: " + log);
  }
}

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : program_(std::exchange(other.program_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (program_) glDeleteProgram(program_);
    program_ = std::exchange(other.program_, 0);
  }
  return *this;
}

}  // namespace rad::gl
