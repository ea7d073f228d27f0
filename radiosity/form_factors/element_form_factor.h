#pragma once
// The unoccluded form factor between two triangles, area to area: the contour integral from a
// point to the receiver, integrated over the shooter by a 7-point Gauss rule on pieces that are
// split where the receiver is close (the integrand varies on the scale of that distance, and is
// singular along an edge the two share). Light reaches only the receiver's front.

#include <array>

#include <glm/glm.hpp>

namespace rad {

using Triangle = std::array<glm::dvec3, 3>;

struct AreaQuadrature {
  // A piece of the shooter is split in four while the receiver is nearer than this many times
  // the piece's longest edge.
  double near_field_ratio = 2.0;
  // At most this many splits deep.
  int max_depth = 4;
};

// F(from -> to) for triangles with unit front normals; 0 when `to` faces away everywhere.
double triangle_form_factor(const Triangle& from, glm::dvec3 from_normal, const Triangle& to,
                            glm::dvec3 to_normal, const AreaQuadrature& quadrature = {});

// The Gauss points of the 7-point degree-5 rule on a triangle, as barycentric weights, and
// their quadrature weights (summing to 1).
struct TrianglePoint {
  glm::dvec3 barycentric;
  double weight;
};
extern const std::array<TrianglePoint, 7> kGauss7;

// Distance from a point to a triangle.
double point_triangle_distance(glm::dvec3 point, const Triangle& triangle);

}  // namespace rad
