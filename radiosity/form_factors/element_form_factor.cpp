#include "radiosity/form_factors/element_form_factor.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/closest_point.h"

namespace rad {

namespace {
constexpr double kA1 = 0.059715871789770, kB1 = 0.470142064105115, kW1 = 0.132394152788506;
constexpr double kA2 = 0.797426985353087, kB2 = 0.101286507323456, kW2 = 0.125939180544827;
}  // namespace

const std::array<TrianglePoint, 7> kGauss7 = {{
    {{1.0 / 3, 1.0 / 3, 1.0 / 3}, 0.225},
    {{kA1, kB1, kB1}, kW1},
    {{kB1, kA1, kB1}, kW1},
    {{kB1, kB1, kA1}, kW1},
    {{kA2, kB2, kB2}, kW2},
    {{kB2, kA2, kB2}, kW2},
    {{kB2, kB2, kA2}, kW2},
}};

double point_triangle_distance(glm::dvec3 p, const Triangle& t) {
  return glm::length(p - closest_point_on_triangle(p, t[0], t[1], t[2]));
}

namespace {

double triangle_area(const Triangle& t) {
  return 0.5 * glm::length(glm::cross(t[1] - t[0], t[2] - t[0]));
}

struct Integrator {
  glm::dvec3 from_normal;
  const Triangle& to;
  glm::dvec3 to_normal;
  const AreaQuadrature& quadrature;

  double point_value(glm::dvec3 x) const {
    // The receiver is one-sided: a point behind its plane sees its back only.
    if (glm::dot(to_normal, x - to[0]) <= 0.0) return 0.0;
    // Mostly the receiver lies wholly in front of the point; otherwise cut it at the point's
    // horizon (a triangle cut by one plane keeps at most four corners).
    double height[3];
    int in_front = 0;
    for (int k = 0; k < 3; ++k) {
      height[k] = glm::dot(to[k] - x, from_normal);
      in_front += height[k] >= 0.0;
    }
    if (in_front == 3) return point_to_polygon_form_factor(x, from_normal, to);
    if (in_front == 0) return 0.0;
    std::array<glm::dvec3, 4> clipped;
    std::size_t count = 0;
    for (int k = 0; k < 3; ++k) {
      const int next = (k + 1) % 3;
      if (height[k] >= 0.0) clipped[count++] = to[k];
      if ((height[k] >= 0.0) != (height[next] >= 0.0)) {
        clipped[count++] = to[k] + (height[k] / (height[k] - height[next])) * (to[next] - to[k]);
      }
    }
    return count < 3
               ? 0.0
               : point_to_polygon_form_factor(x, from_normal, std::span(clipped.data(), count));
  }

  // The mean of the point form factor over `piece`.
  double mean(const Triangle& piece, int depth) const {
    const double longest =
        std::max({glm::length(piece[1] - piece[0]), glm::length(piece[2] - piece[1]),
                  glm::length(piece[0] - piece[2])});
    const glm::dvec3 centre = (piece[0] + piece[1] + piece[2]) / 3.0;
    if (depth < quadrature.max_depth &&
        point_triangle_distance(centre, to) < quadrature.near_field_ratio * longest) {
      const glm::dvec3 ab = 0.5 * (piece[0] + piece[1]);
      const glm::dvec3 bc = 0.5 * (piece[1] + piece[2]);
      const glm::dvec3 ca = 0.5 * (piece[2] + piece[0]);
      return 0.25 * (mean({piece[0], ab, ca}, depth + 1) + mean({ab, piece[1], bc}, depth + 1) +
                     mean({ca, bc, piece[2]}, depth + 1) + mean({ab, bc, ca}, depth + 1));
    }
    double sum = 0.0;
    for (const TrianglePoint& g : kGauss7) {
      const glm::dvec3 x =
          g.barycentric.x * piece[0] + g.barycentric.y * piece[1] + g.barycentric.z * piece[2];
      sum += g.weight * point_value(x);
    }
    return sum;
  }
};

}  // namespace

double triangle_form_factor(const Triangle& from, glm::dvec3 from_normal, const Triangle& to,
                            glm::dvec3 to_normal, const AreaQuadrature& quadrature) {
  // The integrand varies on the scale of the distance to the other triangle, so a large triangle
  // next to a small one would need many pieces near it: the smaller one is integrated over, and
  // reciprocity (A_from F(from -> to) = A_to F(to -> from)) gives the factor asked for.
  const double from_area = triangle_area(from), to_area = triangle_area(to);
  if (to_area < from_area) {
    return to_area / from_area * Integrator{to_normal, from, from_normal, quadrature}.mean(to, 0);
  }
  return Integrator{from_normal, to, to_normal, quadrature}.mean(from, 0);
}

}  // namespace rad
