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

#include <cstdint>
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
// any ray finds an odd count for some solid. `bvh` is over `mesh`.
bool inside_closed_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point);

}  // namespace rad
