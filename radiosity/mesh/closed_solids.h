#pragma once
// Closed solids: connected parts of a mesh that enclose a volume on their own, every edge shared
// by exactly two of their elements running it opposite ways, their fronts facing out (a positive
// signed volume). A sculpt, a statue, a chair's legs, a box with all six faces.
//
// Seen from outside every such solid, the back of any of its elements lies behind its front
// faces, so an item buffer that drops the backs shows the same pixels: a view whose eye lies
// outside them all (a hemicube on any patch outside them, a depth map from the sky) need neither
// shade nor bin those triangles, half of a solid's. An eye inside one (a patch enclosed in a box,
// a lamp inside its shade) sees the backs, and must draw them (inside_closed_solid()).
//
// Vertices count as one where their positions are equal to the last bit, whatever their welding
// (ElementMesh welds per material and crease angle): an export that splits its vertices along
// hard edges still closes. Glass (ElementMesh::transmissive), whose backs show through it, and
// elements of no area bound no solid.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

// Per element, the closed solid it bounds (numbered from 0), or ElementMesh::kNoSolid; empty
// when no element bounds one.
std::vector<std::uint32_t> find_closed_solids(const ElementMesh& mesh);

// Fills mesh.element_solid with find_closed_solids(mesh). mesh_scene and refinement call it.
void assign_closed_solids(ElementMesh& mesh);

// Whether `point` lies inside one of the mesh's closed solids (ElementMesh::element_solid), by
// the parity of the crossings of each solid's elements along three rays from it: inside where
// any ray finds an odd count for some solid. `bvh` is over `mesh`, and `reach` is
// ray_reach(mesh), which a caller asking for many points keeps.
bool inside_closed_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, double reach);

// Whether an element of one of the mesh's closed solids, other than patch `own`'s (the surface
// the point stands on), faces `point` and has a part above its horizon (the plane through it of
// unit normal `normal`) within `radius` of it. A hemicube's eye that close to a solid's front
// has that part cut away by a near plane of about that distance, and would see into the solid,
// and through it where its backs are left out: such an eye draws them.
bool near_closed_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, glm::dvec3 normal,
                       double radius, std::uint32_t own);

// A cone of directions about the unit `axis`, `spread` radians wide each way, holding the
// normals of a set of solids' triangles: whether all of them turn away from a view is one test
// (the hemicube's nodes, the sky's bins of direction). A spread past pi / 2 holds no turn.
struct NormalCone {
  glm::dvec3 axis{0.0, 0.0, 1.0};
  double spread = 4.0;
  // Whether every direction in the cone, widened by `widen` radians, lies less than pi / 2
  // from the unit `direction`.
  bool within_quarter_turn_of(glm::dvec3 direction, double widen) const {
    const double angle = std::acos(std::clamp(glm::dot(axis, direction), -1.0, 1.0));
    return angle + spread + widen < 0.5 * std::numbers::pi;
  }
};

// The cone about the mean of the unit normals normal(0) .. normal(count - 1), just wide enough
// for all of them; no cone (spread past pi / 2) where they cancel out.
template <typename Normal>
NormalCone normal_cone(std::size_t count, Normal&& normal) {
  glm::dvec3 sum(0.0);
  for (std::size_t k = 0; k < count; ++k) sum += normal(k);
  const double length = glm::length(sum);
  NormalCone cone;
  if (!(length > 0.0)) return cone;
  cone.axis = sum / length;
  double least = 1.0;
  for (std::size_t k = 0; k < count; ++k) least = std::min(least, glm::dot(cone.axis, normal(k)));
  cone.spread = std::acos(std::clamp(least, -1.0, 1.0));
  return cone;
}

}  // namespace rad
