#pragma once
// Adaptive subdivision: start from a coarse mesh, solve, and split the elements only where the
// solution changes quickly (shadow boundaries, the bright spot under a light), then solve again.
//
// Splitting is Rivara's longest-edge bisection with propagation: an element is always split at
// the midpoint of its longest edge, and every other element on that edge must split it too; one
// whose own longest edge is another is split first (recursively), which leaves a child on the
// edge. Since the edges split along a chain only get longer, the chain ends, and the mesh stays
// conforming (no T-vertex cracks in the vertex colours), across scene triangles and materials
// too: neighbours are found by their edges' positions, not by welded vertices.
//
// The patches stay as they are: every element lies inside one patch and so do its children, so
// the hemicubes (one per patch) cost the same while the elements under them refine.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"

namespace rad {

struct AdaptiveOptions {
  // An element is split where its radiosity differs from a neighbour's (an element sharing a
  // vertex, whose values blend into the same vertex colour) by more than this fraction of the
  // larger of the two (or of the scene's mean, if more; elements_to_split), in any channel.
  double threshold = 0.25;
  // Elements whose longest edge is under twice this are not split, so no element made by
  // refinement has its longest edge below it. 0: an eighth of the mesh's max_edge.
  double min_edge = 0.0;
  // Refinement stops before the mesh passes this many elements. 0: four times the first mesh.
  std::size_t element_budget = 0;
  // Solve-mark-refine rounds after the first solve.
  int passes = 2;
};

// The elements worth splitting, the largest relative differences first. Differences are taken
// relative to the brighter of the two elements, or to the scene's area-weighted mean reflected
// radiosity (B - E) where that is more: steps of little light in the dark do not show.
std::vector<std::uint32_t> elements_to_split(const ElementMesh& mesh,
                                             const std::vector<glm::dvec3>& radiosity,
                                             const AdaptiveOptions& options);

struct RefinedMesh {
  ElementMesh mesh;
  // Per element of `mesh`: the element of the input mesh it lies in (itself, when unsplit).
  std::vector<std::uint32_t> parent;
  // How many of the requested elements were split (the rest would have passed the budget).
  std::size_t split_requested = 0;
};

// Splits the listed elements of `mesh` (built by mesh_scene from `scene`, or refined from one),
// in order, with whatever else conformity needs, while the element count stays within
// `element_budget`: a split whose propagation would pass it is skipped, and later ones still
// tried. The new mesh has everything mesh_scene makes (exact areas, material values from the
// same texture means, welded vertices, adjacency), each patch's elements contiguous. A listed
// element of an element group (ElementMesh::group_first_element) is not split: its group is
// dissolved, each of its triangles (smaller than an element already) then an element of its own.
// The other groups stay, unless a split's propagation cut one of their triangles.
RefinedMesh refine(const Scene& scene, const ElementMesh& mesh,
                   std::span<const std::uint32_t> to_split, std::size_t element_budget = SIZE_MAX);

}  // namespace rad
