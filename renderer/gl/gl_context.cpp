#include "renderer/gl/gl_context.h"

#include <stdexcept>

#include "renderer/gl/gl.h"

namespace rad::gl {

HeadlessBackend parse_headless_backend(std::string_view name) {
  if (name == "osmesa") return HeadlessBackend::OSMesa;
  if (name == "egl") return HeadlessBackend::Egl;
  throw std::invalid_argument("unknown GL backend '" + std::string(name) + "'; use osmesa or egl");
}

std::unique_ptr<Context> create_headless_context(HeadlessBackend backend) {
  return backend == HeadlessBackend::Egl ? create_egl_context() : create_osmesa_context();
}

std::string Context::describe_current() {
  auto text = [](GLenum name) {
    const auto* value = reinterpret_cast<const char*>(glGetString(name));
    return std::string(value ? value : "?");
  };
  return text(GL_RENDERER) + " (" + text(GL_VENDOR) + "), OpenGL " + text(GL_VERSION);
}

namespace detail {

void load_functions(ProcLoader loader, std::string_view backend) {
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(loader));
  if (version == 0) {
    throw GlError(std::string(backend) + ": could not load the OpenGL functions");
  }
  const int major = GLAD_VERSION_MAJOR(version);
  const int minor = GLAD_VERSION_MINOR(version);
  if (major * 10 + minor < 45) {
    throw GlError(std::string(backend) + ": OpenGL " + std::to_string(major) + "." +
                  std::to_string(minor) +
                  " found, 4.5 core needed; update the GL driver (Mesa "
                  ">= 20 provides it in software)");
  }
}

}  // namespace detail
}  // namespace rad::gl
