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

// F(from -> to) for triangles with unit front normals; 0 when `to` faces away everywhere. The
// rule runs over the smaller of the two, and reciprocity gives the factor: a wall a tenth the
// floor's size and 0.003 from it came out 1.1% off over the floor, 1e-5 over the wall
// (TriangleFormFactor.ASmallTriangleNextToALargeOne).
double triangle_form_factor(const Triangle& from, glm::dvec3 from_normal, const Triangle& to,
                            glm::dvec3 to_normal, const AreaQuadrature& quadrature = {});

// The Gauss points of the 7-point degree-5 rule on a triangle, as barycentric weights, and
// their quadrature weights (summing to 1).
struct TrianglePoint {
  glm::dvec3 barycentric;
  double weight;
};
extern const std::array<TrianglePoint, 7> kGauss7;

// The means over triangle `to` of weight(p) x visible(p) and of weight(p), for sample(p) giving
// {weight, visible} at a point p of it: by the 7-point rule, on pieces of it split in four where
// their points' visibility differs (a shadow's edge across it, or a solid standing on part of
// it), down to `depth` splits. The rule alone sees a receiver's shadowed part in sevenths; two
// splits follow its edge to a sixteenth of the receiver.
struct VisibleMean {
  double visible = 0.0;  // of weight x visible
  double all = 0.0;      // of weight
};
template <typename Sample>
VisibleMean visible_mean(const Triangle& to, Sample&& sample, int depth = 2);

// Distance from a point to a triangle.
double point_triangle_distance(glm::dvec3 point, const Triangle& triangle);

template <typename Sample>
VisibleMean visible_mean(const Triangle& to, Sample&& sample, int depth) {
  std::array<double, 7> weights, visible;
  for (std::size_t g = 0; g < kGauss7.size(); ++g) {
    const glm::dvec3& b = kGauss7[g].barycentric;
    const auto [weight, seen] = sample(b.x * to[0] + b.y * to[1] + b.z * to[2]);
    weights[g] = weight;
    visible[g] = seen;
  }
  // Points that the weight leaves out (behind the shooter's plane) tell nothing.
  bool uniform = true;
  double first = -1.0;
  for (std::size_t g = 0; g < kGauss7.size(); ++g) {
    if (!(weights[g] > 0.0)) continue;
    if (first < 0.0) first = visible[g];
    uniform = uniform && visible[g] == first;
  }
  if (uniform || depth <= 0) {
    VisibleMean mean;
    for (std::size_t g = 0; g < kGauss7.size(); ++g) {
      mean.visible += kGauss7[g].weight * weights[g] * visible[g];
      mean.all += kGauss7[g].weight * weights[g];
    }
    return mean;
  }
  const glm::dvec3 ab = 0.5 * (to[0] + to[1]), bc = 0.5 * (to[1] + to[2]),
                   ca = 0.5 * (to[2] + to[0]);
  VisibleMean mean;
  for (const Triangle& piece : {Triangle{to[0], ab, ca}, Triangle{ab, to[1], bc},
                                Triangle{ca, bc, to[2]}, Triangle{ab, bc, ca}}) {
    const VisibleMean part = visible_mean(piece, sample, depth - 1);
    mean.visible += 0.25 * part.visible;
    mean.all += 0.25 * part.all;
  }
  return mean;
}

}  // namespace rad
