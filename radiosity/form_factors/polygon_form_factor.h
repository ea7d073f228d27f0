#pragma once
// The form factor from a differential area to a polygon, by Lambert's contour integral:
//   F = 1/(2 pi) * sum over edges (r_k, r_k+1) of  angle(r_k, r_k+1) * n . unit(r_k x r_k+1)
// with r_k the vectors from the point to the polygon's vertices. Exact for any planar polygon
// wholly above the point's tangent plane and unoccluded; the caller clips polygons that cross
// the plane (clip_polygon_to_hemisphere).

#include <array>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace rad {

// One edge's term of that sum, angle(r_from, r_to) * n . unit(r_from x r_to), signed by the
// edge's direction. A surface of triangles wound alike, every one in front of the point and
// above its plane, has the sum of its triangles' terms: the terms of the edges two of them share
// cancel, so its outline's edges alone give F (times 2 pi, up to sign).
double contour_term(glm::dvec3 point, glm::dvec3 normal, glm::dvec3 from, glm::dvec3 to);

// F(dA at `point` with unit `normal` -> polygon); the polygon's winding does not matter.
double point_to_polygon_form_factor(glm::dvec3 point, glm::dvec3 normal,
                                    std::span<const glm::dvec3> polygon);

// The part of a convex polygon on the front side of the plane through `point` with `normal`
// (Sutherland-Hodgman against one plane). Empty when nothing is in front.
std::vector<glm::dvec3> clip_polygon_to_hemisphere(glm::dvec3 point, glm::dvec3 normal,
                                                   std::span<const glm::dvec3> polygon);

// F(dA at `point` -> the part of triangle `to` above the point's plane), unoccluded. Most
// receivers lie wholly above, and need no clipped copy: its allocation took about 7% of the gas
// station's bake (perf).
double point_to_triangle_above(glm::dvec3 point, glm::dvec3 normal,
                               const std::array<glm::dvec3, 3>& to);

}  // namespace rad
