// OSMesa: Mesa's off-screen software rasteriser (llvmpipe), for headless rendering anywhere.
// This file must not see glad's header: GL/osmesa.h includes the system GL/gl.h.
#include <GL/osmesa.h>

#include <vector>

#include "renderer/gl/gl_context.h"

namespace rad::gl {
namespace {

class OSMesaContextImpl final : public Context {
 public:
  OSMesaContextImpl() {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              4,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              5,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) {
      throw GlError(
          "osmesa: cannot create an OpenGL 4.5 core context; install libosmesa6 "
          "(Mesa >= 20) or try --gl egl");
    }
    make_current();
    detail::load_functions(reinterpret_cast<detail::ProcLoader>(&OSMesaGetProcAddress), "osmesa");
  }
  ~OSMesaContextImpl() override { OSMesaDestroyContext(context_); }

  void make_current() override {
    // The renderer draws into framebuffer objects; the default buffer only has to exist.
    if (!OSMesaMakeCurrent(context_, backing_.data(), GL_UNSIGNED_BYTE, kSize, kSize)) {
      throw GlError("osmesa: cannot make the context current");
    }
  }
  void release_current() override { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  std::string_view backend() const override { return "osmesa"; }

 private:
  static constexpr int kSize = 4;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> backing_ = std::vector<unsigned char>(kSize * kSize * 4);
};

}  // namespace

std::unique_ptr<Context> create_osmesa_context() {
  return std::make_unique<OSMesaContextImpl>();
}

}  // namespace rad::gl
