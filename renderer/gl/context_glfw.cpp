// GLFW windows, and hidden contexts that may share a window's objects.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>

#include "renderer/gl/gl_context.h"

namespace rad::gl {

GlfwContext::GlfwContext(const char* title, int width, int height, bool visible,
                         GlfwContext* share) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title, nullptr, share ? share->window() : nullptr);
  if (!window_) {
    const char* description = nullptr;
    glfwGetError(&description);
    throw GlError(std::string("glfw: cannot open an OpenGL 4.5 core window (") +
                  (description ? description : "no reason given") +
                  "); without a display use radiosity-bake");
  }
  make_current();
  detail::load_functions(reinterpret_cast<detail::ProcLoader>(&glfwGetProcAddress), "glfw");
}

GlfwContext::~GlfwContext() {
  if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
  glfwDestroyWindow(window_);
}

void GlfwContext::make_current() {
  glfwMakeContextCurrent(window_);
}
void GlfwContext::release_current() {
  glfwMakeContextCurrent(nullptr);
}

}  // namespace rad::gl
