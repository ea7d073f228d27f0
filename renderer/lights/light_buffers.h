#pragma once
// The lights' item buffers: radiosity/solve/lights.h's LightTransport on the GPU. The elements are
// drawn with a z-buffer as an item buffer of element ids, with the hemicube's shaders:
//   - around a point or spot light, into the six full faces of a cube centred on it; each pixel
//     hands intensity(direction, distance) x its exact solid angle to the element it shows;
//   - for a directional light, orthographically along its direction across the scene's bounds;
//     each pixel hands illuminance x its area to the element it shows.
// Only the front of an element receives (the back of a surface blocks but shows no id), as in
// the hemicube. The caller owns the context and any lock around its use.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/lights.h"
#include "renderer/gl/gl.h"
#include "renderer/gl/shader_program.h"
#include "renderer/hemicube/item_buffer.h"
#include "renderer/lights/sky.h"

namespace rad::gl {

struct LightBufferOptions {
  int cube_resolution = 512;       // N: each face of a point light's cube is N x N pixels
  int parallel_resolution = 1024;  // M: a directional light sees the scene in M x M pixels
};

// An orthographic view along a direction, square, a little wider than the mesh's bounds across
// the beam and as deep as they are along it. Coordinates are relative to LightBuffers::origin().
// Pixel (x, y) of an M x M view covers right . p in centre.x - half + [x, x + 1] 2 half / M, and
// up . p likewise; its depth d in [0, 1] (reversed: 1 nearest the light) is at forward . p =
// depth_low + (1 - d) depth_span.
struct ParallelView {
  glm::dvec3 right{0.0}, up{0.0}, forward{0.0};  // forward: the way the light travels
  glm::dvec2 centre{0.0};
  double half = 0.0;
  double depth_low = 0.0, depth_span = 0.0;
};

class LightBuffers final : public LightTransport {
 public:
  // Throws InputError when a resolution is outside 16..4096.
  LightBuffers(const ElementMesh& mesh, const LightBufferOptions& options = {});
  ~LightBuffers() override;
  LightBuffers(const LightBuffers&) = delete;
  LightBuffers& operator=(const LightBuffers&) = delete;

  void add_point_flux(glm::dvec3 position, const Intensity& intensity,
                      std::vector<glm::dvec3>& flux) override;
  void add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                         std::vector<glm::dvec3>& flux) override;

  // Renders the elements orthographically along unit `direction` into M x M pixels and reads back
  // their items (items()) or their depths (depths()), row-major from the bottom left. One pass:
  // parallel_passes() counts them.
  ParallelView render_parallel(glm::dvec3 direction, bool items, bool depths);
  std::span<const std::uint32_t> items() const { return items_; }
  std::span<const float> depths() const { return depths_; }
  glm::dvec3 origin() const { return origin_; }
  int parallel_resolution() const { return options_.parallel_resolution; }
  std::uint64_t parallel_passes() const { return parallel_passes_; }

 private:
  void clear();
  // Draws every element into the pixels (x, y, size, size) of the atlas.
  void draw(const glm::mat4& clip_from_mesh, int x, int y, int size);
  void read_back(int width, int height, bool with_items, bool with_depth);

  const ElementMesh& mesh_;
  LightBufferOptions options_;
  ShaderProgram program_;
  glm::dvec3 origin_{0.0};
  glm::dvec3 low_{0.0}, high_{0.0};        // the mesh's bounds, relative to origin_
  std::vector<double> pixel_solid_angle_;  // one cube face, N x N, row-major
  std::vector<std::uint32_t> items_;       // read back: element id + 1, or 0
  std::vector<float> depths_;
  int atlas_width_ = 0, atlas_height_ = 0;
  std::uint64_t parallel_passes_ = 0;

  std::unique_ptr<ItemGeometry> geometry_;  // element e is triangle e: item e + 1
  std::unique_ptr<ItemBuffer> target_;
  GLint view_projection_location_ = -1;
  GLint horizon_location_ = -1;
  GLint first_triangle_location_ = -1;
};

// The irradiance (program units, radiosity/solve/lights.h) every element receives directly from
// `lights` and, if given, a uniform sky of that radiosity: from the patches' rows, computed by
// `rows`, on a mesh of few patches, else by parallel passes (sky.h). Builds LightBuffers only
// when there are lights. GL context current.
std::vector<glm::dvec3> direct_irradiance(const ElementMesh& mesh,
                                          const std::vector<PunctualLight>& lights,
                                          std::optional<glm::dvec3> sky, FormFactorSource& rows,
                                          const LightBufferOptions& options = {},
                                          const SkyOptions& sky_options = {});

}  // namespace rad::gl
