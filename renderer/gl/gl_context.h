#pragma once
// OpenGL contexts behind one interface: OSMesa and EGL surfaceless for headless work (and for
// the viewer's worker thread), a GLFW window for the viewer, and hidden GLFW contexts, which may
// share a window's objects. Each backend loads the glad function pointers through its own
// GetProcAddress, so no binary links libGL directly.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

struct GLFWwindow;

namespace rad::gl {

// A GL context could not be created or lacks what the renderer needs.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Context {
 public:
  virtual ~Context() = default;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  virtual void make_current() = 0;
  virtual void release_current() = 0;
  virtual std::string_view backend() const = 0;

  // GL_VENDOR, GL_RENDERER and GL_VERSION in one line; the context must be current.
  static std::string describe_current();

 protected:
  Context() = default;
};

enum class HeadlessBackend { OSMesa, Egl };

// Parses "osmesa" or "egl"; throws std::invalid_argument otherwise.
HeadlessBackend parse_headless_backend(std::string_view name);

// A current OpenGL 4.5 core context with no window; render into framebuffer objects.
std::unique_ptr<Context> create_headless_context(HeadlessBackend backend);
std::unique_ptr<Context> create_osmesa_context();
std::unique_ptr<Context> create_egl_context();

// A GLFW window (or, with visible = false, a hidden one used only for its context). Contexts
// created with `share` share buffers and textures with it. GLFW must have been initialised.
class GlfwContext : public Context {
 public:
  GlfwContext(const char* title, int width, int height, bool visible, GlfwContext* share = nullptr);
  ~GlfwContext() override;
  void make_current() override;
  void release_current() override;
  std::string_view backend() const override { return "glfw"; }
  GLFWwindow* window() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

namespace detail {
// Loads the glad function pointers with a backend's GetProcAddress and checks the version.
using ProcAddress = void (*)();
using ProcLoader = ProcAddress (*)(const char* name);
void load_functions(ProcLoader loader, std::string_view backend);
}  // namespace detail

}  // namespace rad::gl
