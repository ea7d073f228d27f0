#pragma once
// Patches that gather small scene triangles. Bisection makes a patch out of a piece of one scene
// triangle, so a dense mesh (a game asset, a Blender export: triangles far below the patch size)
// would make one patch, and one hemicube per shot, per triangle. Here neighbouring whole
// triangles are gathered into one patch while the group stays within the patch size, in one
// material, and its faces' normals within a small angle of the first one's, so that one
// hemicube at one point shoots for all of them about as well as for a flat patch.
//
// Elements are untouched (still a piece of one triangle each, the same areas and vertices), only
// reordered so that every patch's elements stay one contiguous run. Patches that are pieces of a
// larger triangle are kept as they are, and so is everything about a mesh with nothing to gather.

#include "radiosity/mesh/element_mesh.h"

namespace rad {

// How far a gathered face's normal may turn from the normal of the face that started its patch:
// far enough to take in the facets of a finely tessellated curve (a 16-sided cylinder turns by
// 22.5 degrees a facet), close enough that the patch still shoots like a flat one.
inline constexpr double kGatherAngleDegrees = 25.0;

// Gathers the patches of `mesh` (as mesh_scene makes them, two-level) that are whole scene
// triangles into groups no larger than mesh.patch_max_edge across (their bounding box's
// diagonal). Emitting triangles are never gathered. A gathered patch's normal is its faces'
// area-weighted mean, its centroid (where its hemicube stands) the area-weighted centre moved
// onto the plane of the element nearest it, so that it lies on the surface; patch_gathered
// marks it.
void gather_patches(ElementMesh& mesh);

}  // namespace rad
