#pragma once
// Checks on a mesh's shape shared by the meshing and refinement tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad::test {

// Vertices on an element edge that are not bit-identical to one of its ends: a T-vertex, or two
// copies of a point that differ in the last bits. Either is a crack in the mesh.
inline std::size_t count_cracks(const ElementMesh& mesh) {
  const double cell = mesh.max_edge;
  const auto cell_of = [&](const glm::dvec3& p) {
    return std::tuple<long, long, long>(std::floor(p.x / cell), std::floor(p.y / cell),
                                        std::floor(p.z / cell));
  };
  std::map<std::tuple<long, long, long>, std::vector<std::uint32_t>> grid;
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    grid[cell_of(mesh.vertex_position[v])].push_back(v);
  }
  std::size_t found = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a = mesh.corner(e, k), b = mesh.corner(e, (k + 1) % 3);
      const double tolerance = 1e-9 * glm::length(b - a);
      const auto [x0, y0, z0] = cell_of(glm::min(a, b) - tolerance);
      const auto [x1, y1, z1] = cell_of(glm::max(a, b) + tolerance);
      for (long x = x0; x <= x1; ++x) {
        for (long y = y0; y <= y1; ++y) {
          for (long z = z0; z <= z1; ++z) {
            const auto it = grid.find({x, y, z});
            if (it == grid.end()) continue;
            for (std::uint32_t v : it->second) {
              const glm::dvec3 p = mesh.vertex_position[v];
              if (p == a || p == b) continue;
              const double along =
                  glm::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
              if (glm::length(p - (a + along * (b - a))) < tolerance) ++found;
            }
          }
        }
      }
    }
  }
  return found;
}

inline double longest_element_edge_of(const ElementMesh& mesh, std::size_t element) {
  double longest = 0.0;
  for (int k = 0; k < 3; ++k) {
    longest =
        std::max(longest, glm::length(mesh.corner(element, (k + 1) % 3) - mesh.corner(element, k)));
  }
  return longest;
}

inline double longest_element_edge(const ElementMesh& mesh) {
  double longest = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    longest = std::max(longest, longest_element_edge_of(mesh, e));
  }
  return longest;
}

// The smallest element, measured by its longest edge.
inline double shortest_longest_edge(const ElementMesh& mesh) {
  double shortest = INFINITY;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    shortest = std::min(shortest, longest_element_edge_of(mesh, e));
  }
  return shortest;
}

}  // namespace rad::test
