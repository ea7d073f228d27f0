#pragma once
// Patches that gather small scene triangles. Bisection makes a patch out of a piece of one scene
// triangle, so a dense mesh (a game asset, a Blender export: triangles far below the patch size)
// would make one patch, and one hemicube per shot, per triangle. Here neighbouring whole
// triangles are gathered into one patch while the group stays within the patch size, in one
// material, and its faces' normals within a small angle of the first one's, so that one
// hemicube at one point shoots for all of them about as well as for a flat patch.
//
// Elements are untouched (still a piece of one triangle each, the same areas and vertices), only
// reordered so that every patch's elements stay one contiguous run. Where a gathered patch's
// triangles are smaller than an element too, neighbouring ones are grouped the same way within
// the element bound (ElementMesh::group_first_element): a group receives as one element.
// Patches that are pieces of a larger triangle are kept as they are, and so is everything about
// a mesh with nothing to gather.

#include "radiosity/mesh/element_mesh.h"

namespace rad {

// How far a gathered face's normal may turn from the normal of the face that started its patch:
// far enough to take in the facets of a finely tessellated curve (a 16-sided cylinder turns by
// 22.5 degrees a facet), close enough that the patch still shoots like a flat one.
inline constexpr double kGatherAngleDegrees = 25.0;

// How far an element group's face may turn from its first face's: closer than a patch's, since
// a group has one irradiance where a patch only shoots from one point, and on a curve the light
// a face receives follows its normal (the sky's above all).
inline constexpr double kGroupAngleDegrees = 10.0;

// Gathers the patches of `mesh` (as mesh_scene makes them, two-level) that are whole scene
// triangles into groups no larger than mesh.patch_max_edge across (their bounding box's
// diagonal). Emitting triangles are never gathered. A gathered patch's normal is its faces'
// area-weighted mean, its centroid (where its hemicube stands) the area-weighted centre moved
// onto the plane of the element nearest it, so that it lies on the surface; patch_gathered
// marks it. With `group_elements`, the elements of each gathered patch that are whole scene
// triangles (emitting and transmissive ones excepted) are grouped within mesh.max_edge across
// and the same angle, each group a contiguous run of the patch's elements.
//
// A single-level mesh (mesh.patch_max_edge not above mesh.max_edge: each patch one element) keeps
// that without `group_elements`. With it, its whole triangles (neither emitting nor transmissive)
// gather within mesh.max_edge and the groups' angle instead, and each gathered patch is one
// element group: the patch that shoots is the element that receives, as single-level asks, and
// the element count follows the surface's area, not the file's triangles.
void gather_patches(ElementMesh& mesh, bool group_elements = true);

}  // namespace rad
