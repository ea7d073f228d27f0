#include "renderer/display/snapshot.h"

#include "renderer/gl/framebuffer.h"

namespace rad::gl {

Image render_snapshot(const DisplayPass& pass, const GpuMesh& mesh, const View& view,
                      const DisplaySettings& settings, int width, int height) {
  Framebuffer target(width, height, 4);
  target.bind();
  pass.draw(mesh, view, static_cast<double>(width) / height, settings);
  Image image{width, height, target.read_rgba()};
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return image;
}

}  // namespace rad::gl
