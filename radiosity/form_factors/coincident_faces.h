#pragma once
// Faces that share a plane, where a hemicube's z-buffer cannot tell them apart.
//
// Sealed elements, which no light can reach: those whose front is pressed against another surface
// (a box standing on the floor or pushed against a wall, two solids touching). The contact is
// a set of measure zero to the exact form factors, but a hemicube cannot resolve it: where the
// receiver's edges and the blocker's run along the same line with different end points, the
// two rasterise that line differently and the receiver shows through a pixel here and there
// (and the near field would turn such a glimpse into its whole unoccluded factor).
//
// An element is sealed when both hold:
// - its front is covered entirely by elements lying in its plane (to 1e-6 of its size) that
//   face it, its own triangle minus theirs leaving no area;
// - rays straight out of its front, from its Gauss points, all meet the back of a surface: the
//   space in front of it is the inside of a solid. This tells a box against a wall from a
//   zero-thickness two-sided panel made of two faces back to back, which looks the same up
//   close but whose faces both look out into the open.

#include <functional>
#include <vector>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

//
// Overlapping elements: a face lying over another, in its plane and facing the same way (a rug
// on the floor). The hemicube splits the overlap's pixels between the two, so together they
// receive the overlap's light once; an exact factor given to each would count it twice.
struct CoincidentFaces {
  // Per side (element_mesh.h: the elements' fronts, then the two-sided ones' backs).
  std::vector<bool> sealed;  // it can receive no light
  // The part of its area that it does not share with faces over or under it,
  // plus half of what it shares (two layers share an overlap equally).
  std::vector<double> own_share;
};

// The search's progress, as the fraction of elements done, now and then (every few thousand
// elements): it is the longest part of setting up form factors on a large mesh of coplanar
// triangles (seconds for a 200,000-triangle floor). The callback may throw to stop the search.
using SetupProgress = std::function<void(double done)>;

CoincidentFaces find_coincident_faces(const ElementMesh& mesh, const SetupProgress& progress = {});
// The same with the mesh's BVH at hand.
CoincidentFaces find_coincident_faces(const ElementMesh& mesh, const Bvh& bvh,
                                      const SetupProgress& progress = {});

}  // namespace rad
