#pragma once
// The element mesh on the GPU for display: welded vertex positions (relative to an origin), one
// colour per vertex that the solver's results stream into (two on a mesh with two-sided
// elements: the front's and the back's, vertex_colors.h), and the element triangles; with the
// scene's materials, also which vertices belong to one-sided ones (glTF's doubleSided false),
// whose backs the display pass culls.

#include <array>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl.h"

namespace rad::gl {

class GpuMesh {
 public:
  // Without `materials` every surface shows from both sides. Vertices are welded only within one
  // material, so a flag per vertex is one per material.
  GpuMesh(const ElementMesh& mesh, glm::dvec3 origin, std::span<const Material> materials = {});
  ~GpuMesh();
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;

  // One colour per welded vertex, in linear radiosity units; a single buffer update. On a
  // two-sided mesh also all the fronts' then all the backs' (2 x vertex_count()).
  void set_colors(std::span<const glm::vec3> colors);
  void draw() const;
  // Only elements [first, first + count), in the mesh's element order.
  void draw_elements(std::size_t first, std::size_t count) const;
  // Surfaces that let light through (ElementMesh::transmittance) carry it per vertex, for the
  // display pass's blending, and draw apart: draw_opaque() everything else, then
  // draw_transmissive() them. Without any, draw() is all there is.
  bool has_transmissive() const { return transmissive_count_ > 0; }
  void draw_opaque() const;
  // The opaque elements (all of them without transmissive ones), and draw_opaque() in parts:
  // [first, first + count) of them in the same order.
  std::size_t opaque_count() const {
    return static_cast<std::size_t>(index_count_) / 3 - transmissive_count_;
  }
  void draw_opaque_part(std::size_t first, std::size_t count) const;
  // Farthest from `eye` (relative to origin()) first, so that where panes overlap each one
  // blends over those behind it; sorted again only when the eye moves.
  void draw_transmissive(glm::dvec3 eye) const;

  glm::dvec3 origin() const { return origin_; }
  std::size_t vertex_count() const { return vertex_count_; }

 private:
  glm::dvec3 origin_;
  std::size_t vertex_count_ = 0;
  bool two_sided_ = false;
  GLsizei index_count_ = 0;
  GLuint vao_ = 0;
  GLuint positions_ = 0;
  GLuint colors_ = 0;
  GLuint one_sided_ = 0;  // 0 where no materials were given
  GLuint indices_ = 0;
  // With transmissive surfaces: each vertex's transmittance, and the elements' indices with
  // the opaque ones first and the transmissive ones (transmissive_count_ of them) last.
  GLuint transmittance_ = 0;
  GLuint ordered_indices_ = 0;
  std::size_t transmissive_count_ = 0;
  // The transmissive elements' corners and centroids (relative to origin_), and the eye of
  // the order they were last uploaded in: a cache of draw_transmissive(), hence mutable.
  std::vector<std::array<GLuint, 3>> pane_corners_;
  std::vector<glm::vec3> pane_centroids_;
  mutable std::vector<std::uint32_t> pane_order_;
  mutable std::vector<GLuint> pane_indices_;
  mutable std::optional<glm::dvec3> sorted_for_;
  void add_transmittance(const ElementMesh& mesh);
  void draw_ordered(std::size_t first, std::size_t count) const;
};

}  // namespace rad::gl
