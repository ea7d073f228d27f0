// EGL without a surface: on a real GPU through EGL_EXT_platform_device, elsewhere through Mesa's
// surfaceless platform (llvmpipe). The renderer draws only into framebuffer objects.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "renderer/gl/gl_context.h"

namespace rad::gl {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t length = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + length, name)) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[length] == '\0' || p[length] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

// Prefers a hardware device (RADIOSITY_EGL_DEVICE=k picks the k-th), then Mesa's surfaceless
// platform, then the default display.
EGLDisplay open_display() {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));

  if (get_platform_display && query_devices && query_device_string &&
      has_extension(client_extensions, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (query_devices(16, devices, &count) && count > 0) {
      int chosen = -1;
      if (const char* wanted = std::getenv("RADIOSITY_EGL_DEVICE")) {
        const int index = std::atoi(wanted);
        if (index >= 0 && index < count) chosen = index;
      }
      for (int i = 0; chosen < 0 && i < count; ++i) {
        const char* device_extensions = query_device_string(devices[i], EGL_EXTENSIONS);
        if (!has_extension(device_extensions, "EGL_MESA_device_software")) chosen = i;
      }
      if (chosen >= 0) {
        EGLDisplay display =
            get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[chosen], nullptr);
        if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) {
          return display;
        }
      }
    }
  }
  if (get_platform_display && has_extension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) return display;
  }
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) return display;
  throw GlError(
      "egl: no usable EGL display (no GPU device and no Mesa surfaceless platform); "
      "install libegl-mesa0 or use --gl osmesa");
}

class EglContextImpl final : public Context {
 public:
  EglContextImpl() {
    display_ = open_display();
    if (!eglBindAPI(EGL_OPENGL_API)) fail("the display does not offer desktop OpenGL");
    // Without a surface no config is needed where the driver allows it; otherwise any
    // OpenGL config will do (asking for pbuffers, since the default asks for windows).
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                          EGL_PBUFFER_BIT, EGL_NONE};
      EGLint config_count = 0;
      if (!eglChooseConfig(display_, config_attributes, &config, 1, &config_count) ||
          config_count == 0) {
        fail("no OpenGL-capable config");
      }
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         4,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         5,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) fail("cannot create an OpenGL 4.5 core context");
    make_current();
    detail::load_functions(reinterpret_cast<detail::ProcLoader>(&eglGetProcAddress), "egl");
  }
  ~EglContextImpl() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      fail("cannot make the context current without a surface");
    }
  }
  void release_current() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  std::string_view backend() const override { return "egl"; }

 private:
  [[noreturn]] void fail(const char* what) {
    const EGLint code = eglGetError();
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%04x", code);
    throw GlError(std::string("egl: ") + what + " (EGL error " + hex + "); try --gl osmesa");
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<Context> create_egl_context() {
  return std::make_unique<EglContextImpl>();
}

}  // namespace rad::gl
