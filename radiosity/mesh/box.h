#pragma once
// An axis-aligned bounding box in double, empty until a point is added: the BVH's nodes and the
// gathered patches' extent.

#include <limits>

#include <glm/glm.hpp>

namespace rad {

struct Box {
  glm::dvec3 low{std::numeric_limits<double>::infinity()};
  glm::dvec3 high{-std::numeric_limits<double>::infinity()};

  void grow(const glm::dvec3& point) {
    low = glm::min(low, point);
    high = glm::max(high, point);
  }
  void grow(const Box& box) {
    low = glm::min(low, box.low);
    high = glm::max(high, box.high);
  }
  double diagonal() const { return glm::length(high - low); }
  // Half the surface area: the SAH's cost of a node.
  double half_area() const {
    const glm::dvec3 size = high - low;
    return size.x * size.y + size.y * size.z + size.z * size.x;
  }
};

}  // namespace rad
