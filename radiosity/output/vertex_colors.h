#pragma once
// Element values (constant per element) to per-vertex colours for display: each welded vertex
// takes the area-weighted mean of its adjacent elements. Vertices are welded only within one
// material and across soft edges, so colours never bleed over a hard edge or a material boundary.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

//
// `values` are per element, or per side (element_mesh.h): then a mesh with two-sided elements
// gets two colours per vertex, all the fronts' and then all the backs' (a vertex of a one-sided
// material repeats its front there), and the display shows each side its own. An element group
// is shown with a slope across it (vertex_colors.cpp), so that it is not a flat blot.
std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> values);

// The same for one mesh again and again (the viewer's worker, several times a second): what
// depends on the geometry alone, the element groups' neighbours and slope systems, is found
// once, so that a call costs about a pass over the elements and the vertices. The values may
// come from another mesh of the same geometry (one with edited materials).
class VertexColors {
 public:
  explicit VertexColors(const ElementMesh& mesh);  // the mesh must outlive this
  std::vector<glm::vec3> operator()(std::span<const glm::dvec3> values) const;

 private:
  void add_group_slopes(std::span<const glm::dvec3> values, bool back,
                        std::vector<glm::dvec3>& out) const;

  struct GroupShape {
    double area = 0.0;
    glm::dvec3 centre{0.0};
    glm::dmat3 inverse{0.0};  // of the least-squares system, where `sloped`
    bool sloped = false;      // of two elements or more, with neighbours around it
  };
  const ElementMesh& mesh_;
  std::vector<GroupShape> groups_;  // empty when the mesh has no groups
  // Per group, its neighbours groups_[neighbours_[k]] for k in [neighbour_offset_[g],
  // neighbour_offset_[g + 1]), each with w d, its centre's offset d weighted by the vertices
  // they share over |d|^2.
  std::vector<std::uint32_t> neighbour_offset_;
  std::vector<std::uint32_t> neighbours_;
  std::vector<glm::dvec3> neighbour_rise_;
};

// How many colours element_to_vertex_colors() gives for values per side.
inline std::size_t vertex_color_count(const ElementMesh& mesh) {
  return mesh.two_sided() ? 2 * mesh.vertex_count() : mesh.vertex_count();
}

// Emission plus reflectance per side: the picture before any light has been solved.
std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh);

}  // namespace rad
