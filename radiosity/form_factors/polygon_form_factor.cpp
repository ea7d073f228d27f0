#include "radiosity/form_factors/polygon_form_factor.h"

#include <cmath>
#include <numbers>

namespace rad {

double contour_term(glm::dvec3 point, glm::dvec3 normal, glm::dvec3 from, glm::dvec3 to) {
  const glm::dvec3 a = from - point;
  const glm::dvec3 b = to - point;
  const glm::dvec3 a_cross_b = glm::cross(a, b);
  const double cross_length = glm::length(a_cross_b);
  if (cross_length == 0.0) return 0.0;  // an edge pointing at the point subtends no angle
  // atan2 of |a x b| and a.b is accurate for tiny and for nearly straight angles alike.
  return std::atan2(cross_length, glm::dot(a, b)) * glm::dot(normal, a_cross_b) / cross_length;
}

double point_to_polygon_form_factor(glm::dvec3 point, glm::dvec3 normal,
                                    std::span<const glm::dvec3> polygon) {
  const std::size_t count = polygon.size();
  double sum = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    sum += contour_term(point, normal, polygon[k], polygon[(k + 1) % count]);
  }
  return std::abs(sum) / (2.0 * std::numbers::pi);
}

std::vector<glm::dvec3> clip_polygon_to_hemisphere(glm::dvec3 point, glm::dvec3 normal,
                                                   std::span<const glm::dvec3> polygon) {
  std::vector<glm::dvec3> clipped;
  const std::size_t count = polygon.size();
  clipped.reserve(count + 1);
  for (std::size_t k = 0; k < count; ++k) {
    const glm::dvec3 current = polygon[k];
    const glm::dvec3 next = polygon[(k + 1) % count];
    const double current_height = glm::dot(current - point, normal);
    const double next_height = glm::dot(next - point, normal);
    if (current_height >= 0.0) clipped.push_back(current);
    if ((current_height >= 0.0) != (next_height >= 0.0)) {
      const double t = current_height / (current_height - next_height);
      clipped.push_back(current + t * (next - current));
    }
  }
  if (clipped.size() < 3) clipped.clear();
  return clipped;
}

double point_to_triangle_above(glm::dvec3 point, glm::dvec3 normal,
                               const std::array<glm::dvec3, 3>& to) {
  const bool above = glm::dot(to[0] - point, normal) >= 0.0 &&
                     glm::dot(to[1] - point, normal) >= 0.0 &&
                     glm::dot(to[2] - point, normal) >= 0.0;
  if (above) return point_to_polygon_form_factor(point, normal, to);
  const std::vector<glm::dvec3> clipped = clip_polygon_to_hemisphere(point, normal, to);
  return clipped.size() >= 3 ? point_to_polygon_form_factor(point, normal, clipped) : 0.0;
}

}  // namespace rad
