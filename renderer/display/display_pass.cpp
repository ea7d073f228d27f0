#include "renderer/display/display_pass.h"

#include <stdexcept>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "renderer/gl/framebuffer.h"

namespace rad::gl {

ToneMap parse_tone_map(std::string_view name) {
  if (name == "clamp" || name == "none") return ToneMap::Clamp;
  if (name == "reinhard") return ToneMap::Reinhard;
  if (name == "aces") return ToneMap::Aces;
  throw std::invalid_argument("unknown tone map '" + std::string(name) +
                              "'; use clamp, reinhard or aces");
}

DisplayPass::DisplayPass() : program_({"display.vert", "display.frag"}) {}

void DisplayPass::set_view(const GpuMesh& mesh, const View& view, double aspect) const {
  const glm::mat4 clip_from_mesh = view_projection(view, aspect, mesh.origin());
  glUniformMatrix4fv(program_.uniform("view_projection"), 1, GL_FALSE,
                     glm::value_ptr(clip_from_mesh));
  const glm::vec3 eye(view.position - mesh.origin());
  glUniform3fv(program_.uniform("eye"), 1, glm::value_ptr(eye));
}

void DisplayPass::begin(const GpuMesh& mesh, const View& view, double aspect,
                        const DisplaySettings& settings) const {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // The fixed-function cull would take every surface alike: the shaders cull the backs of
  // one-sided materials only (GpuMesh), and doubleSided ones show from both sides.
  glDisable(GL_CULL_FACE);
  program_.use();
  set_view(mesh, view, aspect);
  glUniform1f(program_.uniform("exposure"), settings.exposure);
  glUniform1i(program_.uniform("tone_map"), static_cast<GLint>(settings.tone_map));
  glUniform1f(program_.uniform("gamma"), settings.gamma);
  glUniform1f(program_.uniform("headlight"), settings.headlight);
  glUniform4f(program_.uniform("overlay"), 0.0f, 0.0f, 0.0f, 0.0f);
}

void DisplayPass::draw(const GpuMesh& mesh, const View& view, double aspect,
                       const DisplaySettings& settings) const {
  draw_opaque_part(mesh, view, aspect, settings, 0, mesh.opaque_count());
  draw_transmissive_part(mesh, view, aspect, settings);
}

void DisplayPass::draw_opaque_part(const GpuMesh& mesh, const View& view, double aspect,
                                   const DisplaySettings& settings, std::size_t first,
                                   std::size_t count) const {
  if (first == 0) {
    glClearColor(settings.background.r, settings.background.g, settings.background.b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  begin(mesh, view, aspect, settings);
  mesh.draw_opaque_part(first, count);
  glUseProgram(0);
}

void DisplayPass::draw_transmissive_part(const GpuMesh& mesh, const View& view, double aspect,
                                         const DisplaySettings& settings) const {
  if (!mesh.has_transmissive()) return;
  begin(mesh, view, aspect, settings);
  draw_transmissive(mesh, view.position - mesh.origin());
  glUseProgram(0);
}

void DisplayPass::draw_transmissive(const GpuMesh& mesh, glm::dvec3 eye) const {
  // Over the opaque picture, each pane adds its own light and passes its transmittance of
  // what lies behind (dual-source blending: colour + transmittance x destination), in the
  // displayed values, back to front: where panes overlap, each one's own light is then passed
  // on by those in front of it (sorted per element, by distance to the centroid).
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_SRC1_COLOR);
  glDepthMask(GL_FALSE);
  mesh.draw_transmissive(eye);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void DisplayPass::draw_wireframe(const GpuMesh& mesh, const View& view, double aspect,
                                 glm::vec4 color) const {
  program_.use();
  set_view(mesh, view, aspect);
  glUniform4fv(program_.uniform("overlay"), 1, glm::value_ptr(color));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_POLYGON_OFFSET_LINE);
  glPolygonOffset(-1.0f, -1.0f);  // lines win over the faces they lie on
  glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
  mesh.draw();
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glDisable(GL_POLYGON_OFFSET_LINE);
  glDepthFunc(GL_LESS);
  glUseProgram(0);
}

void DisplayPass::draw_elements(const GpuMesh& mesh, std::size_t first, std::size_t count,
                                const View& view, double aspect, glm::vec4 color) const {
  program_.use();
  set_view(mesh, view, aspect);
  glUniform4fv(program_.uniform("overlay"), 1, glm::value_ptr(color));
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  mesh.draw_elements(first, count);
  glDepthFunc(GL_LESS);
  glUseProgram(0);
}

void DisplayPass::warm_up() const {
  // One one-sided triangle facing the camera, meshed and uploaded as a scene's are, so that the
  // vertex layout and the state are those of a real draw.
  Scene scene;
  scene.materials.emplace_back();
  scene.corner_position = {{-1.0, -1.0, 0.0}, {1.0, -1.0, 0.0}, {0.0, 1.0, 0.0}};
  scene.triangle_material = {0};
  const ElementMesh mesh = mesh_scene(scene);
  GpuMesh gpu_mesh(mesh, glm::dvec3(0.0), scene.materials);
  gpu_mesh.set_colors(std::vector<glm::vec3>(gpu_mesh.vertex_count(), glm::vec3(0.5f)));
  View view;
  view.position = {0.0, 0.0, 3.0};
  GLint bound = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  GLint viewport[4] = {};
  glGetIntegerv(GL_VIEWPORT, viewport);
  const Framebuffer target(8, 8);
  target.bind();
  const DisplaySettings settings;
  draw_opaque_part(gpu_mesh, view, 1.0, settings, 0, gpu_mesh.opaque_count());
  draw_elements(gpu_mesh, 0, mesh.element_count(), view, 1.0, glm::vec4(1.0f));
  draw_wireframe(gpu_mesh, view, 1.0, glm::vec4(1.0f));
  glFinish();  // the compiles happen as the draws run
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(bound));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}

}  // namespace rad::gl
