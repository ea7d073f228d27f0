#pragma once
// Element values (constant per element) to per-vertex colours for display: each welded vertex
// takes the area-weighted mean of its adjacent elements. Vertices are welded only within one
// material and across soft edges, so colours never bleed over a hard edge or a material boundary.

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> element_values);

// Emission plus reflectance per element: the picture before any light has been solved.
std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh);

}  // namespace rad
