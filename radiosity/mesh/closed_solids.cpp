#include "radiosity/mesh/closed_solids.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <tuple>

#include "radiosity/mesh/box.h"
#include "radiosity/mesh/closest_point.h"

namespace rad {

namespace {

// A solid thinner than this fraction of its size in volume (size cubed) is a sheet lying on
// itself (two faces back to back on the same corners), which encloses nothing.
constexpr double kLeastVolume = 1e-9;

// Vertices this close, as a fraction of the mesh's size, count as one: a sphere's seam or pole
// computed twice (sin 2 pi is not 0) still closes. Far below any pixel of any view.
constexpr double kWeldFraction = 1e-7;

// Each vertex's position number: vertices in one cube of kWeldFraction of the mesh's size share
// one.
std::vector<std::uint32_t> position_numbers(const ElementMesh& mesh) {
  Box bounds;
  for (const glm::dvec3& p : mesh.vertex_position) bounds.grow(p);
  const double cell = kWeldFraction * bounds.diagonal();
  const auto key = [&](std::uint32_t v) {
    const glm::dvec3 at =
        cell > 0.0 ? glm::floor((mesh.vertex_position[v] - bounds.low) / cell) : glm::dvec3(0.0);
    return std::tuple(static_cast<std::int64_t>(at.x), static_cast<std::int64_t>(at.y),
                      static_cast<std::int64_t>(at.z));
  };
  std::vector<std::pair<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::uint32_t>> keyed(
      mesh.vertex_count());
  for (std::uint32_t v = 0; v < keyed.size(); ++v) keyed[v] = {key(v), v};
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> number(mesh.vertex_count());
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k > 0 && keyed[k].first != keyed[k - 1].first) ++next;
    number[keyed[k].second] = next;
  }
  return number;
}

struct Components {
  std::vector<std::uint32_t> parent;
  explicit Components(std::size_t count) : parent(count) {
    std::iota(parent.begin(), parent.end(), 0u);
  }
  std::uint32_t root(std::uint32_t e) {
    while (parent[e] != e) e = parent[e] = parent[parent[e]];
    return e;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = root(a);
    b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

std::vector<std::uint32_t> find_closed_solids(const ElementMesh& mesh) {
  const std::size_t count = mesh.element_count();
  if (count == 0) return {};
  const std::vector<std::uint32_t> number = position_numbers(mesh);
  // Every element's edges by their ends' position numbers (lower first), with the element and
  // whether it runs the edge from the lower end.
  struct Edge {
    std::uint64_t ends;
    std::uint32_t element;
    bool upwards;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * count);
  std::vector<std::uint8_t> open(count, 0);  // bounds no solid
  for (std::uint32_t e = 0; e < count; ++e) {
    if (mesh.transmissive(e) || !(mesh.area[e] > 0.0)) open[e] = 1;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = number[mesh.element_vertices[e][k]];
      const std::uint32_t b = number[mesh.element_vertices[e][(k + 1) % 3]];
      if (a == b) open[e] = 1;
      edges.push_back({std::uint64_t{std::min(a, b)} << 32 | std::max(a, b), e, a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.ends, x.element) < std::tie(y.ends, y.element);
  });
  // An edge closes where exactly two elements run it, opposite ways; those two are one part.
  Components parts(count);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].ends == edges[i].ends) ++j;
    if (j - i == 2 && edges[i].upwards != edges[i + 1].upwards) {
      parts.join(edges[i].element, edges[i + 1].element);
    } else {
      for (std::size_t k = i; k < j; ++k) open[edges[k].element] = 1;
    }
    i = j;
  }
  // A part closes where none of its elements is open, and is a solid where its signed volume
  // (from a corner of its own, against rounding) is positive: fronts facing out.
  std::vector<std::uint8_t> part_open(count, 0);
  std::vector<glm::dvec3> reference(count);
  std::vector<double> volume(count, 0.0);
  std::vector<Box> bounds(count);
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t r = parts.root(e);
    part_open[r] |= open[e];
    if (r == e) reference[r] = mesh.corner(e, 0);
  }
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t r = parts.root(e);
    if (part_open[r]) continue;
    const glm::dvec3 a = mesh.corner(e, 0) - reference[r], b = mesh.corner(e, 1) - reference[r],
                     c = mesh.corner(e, 2) - reference[r];
    volume[r] += glm::dot(a, glm::cross(b, c)) / 6.0;
    for (int k = 0; k < 3; ++k) bounds[r].grow(mesh.corner(e, k));
  }
  std::vector<std::uint32_t> solid_of(count, ElementMesh::kNoSolid);
  std::uint32_t solids = 0;
  std::vector<std::uint32_t> solid(count, ElementMesh::kNoSolid);
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t r = parts.root(e);
    if (part_open[r]) continue;
    const double size = bounds[r].diagonal();
    if (!(volume[r] > kLeastVolume * size * size * size)) continue;
    if (solid_of[r] == ElementMesh::kNoSolid) solid_of[r] = solids++;
    solid[e] = solid_of[r];
  }
  if (solids == 0) return {};
  return solid;
}

void assign_closed_solids(ElementMesh& mesh) {
  mesh.element_solid = find_closed_solids(mesh);
}

bool inside_closed_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, double reach) {
  if (mesh.element_solid.empty()) return false;
  // Directions turned away from the axes and from one another, so that a ray rarely runs along
  // an edge of an axis-aligned or regular mesh.
  constexpr std::array<glm::dvec3, 3> kDirections = {{
      {0.5773, 0.6154, 0.5367},
      {-0.7071, 0.3012, -0.6398},
      {0.2113, -0.9129, 0.3492},
  }};
  std::vector<std::uint32_t> crossed, solids;
  for (const glm::dvec3& d : kDirections) {
    crossed.clear();
    bvh.crossings(point, point + reach * glm::normalize(d), crossed);
    solids.clear();
    for (const std::uint32_t e : crossed) {
      if (mesh.element_solid[e] != ElementMesh::kNoSolid) solids.push_back(mesh.element_solid[e]);
    }
    std::sort(solids.begin(), solids.end());
    for (std::size_t i = 0; i < solids.size();) {
      std::size_t j = i + 1;
      while (j < solids.size() && solids[j] == solids[i]) ++j;
      if ((j - i) % 2 == 1) return true;
      i = j;
    }
  }
  return false;
}

bool near_closed_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, glm::dvec3 normal,
                       double radius, std::uint32_t own) {
  if (mesh.element_solid.empty()) return false;
  const glm::dvec3 half(radius);
  return bvh.any_element_in_box(
      point - half, point + half,
      [&](std::uint32_t e, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
        if (mesh.element_solid[e] == ElementMesh::kNoSolid || mesh.element_patch[e] == own) {
          return false;
        }
        // Facing the point: a back is left out anyway.
        if (!(glm::dot(glm::cross(b - a, c - a), point - a) > 0.0)) return false;
        // Its part above the horizon (at most four corners), and whether that comes within the
        // radius.
        const std::array<glm::dvec3, 3> corners{a, b, c};
        std::array<glm::dvec3, 4> above;
        int count = 0;
        for (int k = 0; k < 3; ++k) {
          const glm::dvec3& from = corners[k];
          const glm::dvec3& to = corners[(k + 1) % 3];
          const double h_from = glm::dot(normal, from - point);
          const double h_to = glm::dot(normal, to - point);
          if (h_from >= 0.0) above[count++] = from;
          if ((h_from >= 0.0) != (h_to >= 0.0)) {
            above[count++] = from + (h_from / (h_from - h_to)) * (to - from);
          }
        }
        for (int k = 1; k + 1 < count; ++k) {
          const glm::dvec3 nearest =
              closest_point_on_triangle(point, above[0], above[k], above[k + 1]);
          if (glm::length(nearest - point) <= radius) return true;
        }
        return false;
      });
}

}  // namespace rad
