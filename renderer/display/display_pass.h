#pragma once
// Draws a GpuMesh with its per-vertex radiosity: exposure, tone mapping, sRGB encoding.

#include <string_view>

#include <glm/glm.hpp>

#include "radiosity/scene/view.h"
#include "renderer/display/gpu_mesh.h"
#include "renderer/gl/shader_program.h"

namespace rad::gl {

enum class ToneMap { Clamp, Reinhard, Aces };
// Parses "clamp" (or "none"), "reinhard" or "aces"; throws std::invalid_argument otherwise.
ToneMap parse_tone_map(std::string_view name);

struct DisplaySettings {
  float exposure = 1.0f;
  ToneMap tone_map = ToneMap::Clamp;
  float gamma = 0.0f;      // 0: the exact sRGB curve; otherwise 1/gamma power
  float headlight = 0.0f;  // 0..1: shade by the view angle (for unlit views of the geometry)
  glm::vec3 background{0.0f};
};

class DisplayPass {
 public:
  DisplayPass();
  // Clears the bound framebuffer and draws the mesh seen from `view`.
  void draw(const GpuMesh& mesh, const View& view, double aspect,
            const DisplaySettings& settings) const;
  // draw() in parts, for a caller that spreads one redraw over several frames:
  // draw_opaque_part() draws the opaque elements [first, first + count) of
  // GpuMesh::opaque_count() (clearing the framebuffer where first is 0), then
  // draw_transmissive_part() the rest. With the same arguments, the parts in order make exactly
  // draw()'s picture.
  void draw_opaque_part(const GpuMesh& mesh, const View& view, double aspect,
                        const DisplaySettings& settings, std::size_t first,
                        std::size_t count) const;
  void draw_transmissive_part(const GpuMesh& mesh, const View& view, double aspect,
                              const DisplaySettings& settings) const;
  // Over what draw() left: the element edges as lines, in one colour.
  void draw_wireframe(const GpuMesh& mesh, const View& view, double aspect, glm::vec4 color) const;
  // Over what draw() left: the elements first .. first + count - 1 (a patch) in one colour.
  void draw_elements(const GpuMesh& mesh, std::size_t first, std::size_t count, const View& view,
                     double aspect, glm::vec4 color) const;
  // Draws a triangle off screen each way a window draws a scene with this pass (its faces in
  // parts, a patch over them, its edges), the framebuffer bound on entry bound again on return.
  // A driver that compiles its shaders for the state at their first draw (llvmpipe: about 15 ms
  // for this pass on a 2-core machine) then does so here, before a window shows, rather than in
  // the frame that first shows a scene or the shooting patch.
  void warm_up() const;

 private:
  void set_view(const GpuMesh& mesh, const View& view, double aspect) const;
  // The program, its uniforms and the depth state every part of draw() draws with.
  void begin(const GpuMesh& mesh, const View& view, double aspect,
             const DisplaySettings& settings) const;
  void draw_transmissive(const GpuMesh& mesh, glm::dvec3 eye) const;  // eye: mesh-relative

  ShaderProgram program_;
};

}  // namespace rad::gl
