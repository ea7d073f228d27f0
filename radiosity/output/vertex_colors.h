#pragma once
// Element values (constant per element) to per-vertex colours for display: each welded vertex
// takes the area-weighted mean of its adjacent elements. Vertices are welded only within one
// material and across soft edges, so colours never bleed over a hard edge or a material boundary.

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

//
// `values` are per element, or per side (element_mesh.h): then a mesh with two-sided elements
// gets two colours per vertex, all the fronts' and then all the backs' (a vertex of a one-sided
// material repeats its front there), and the display shows each side its own.
std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> values);

// How many colours element_to_vertex_colors() gives for values per side.
inline std::size_t vertex_color_count(const ElementMesh& mesh) {
  return mesh.two_sided() ? 2 * mesh.vertex_count() : mesh.vertex_count();
}

// Emission plus reflectance per side: the picture before any light has been solved.
std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh);

}  // namespace rad
