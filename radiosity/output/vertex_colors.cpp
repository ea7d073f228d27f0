#include "radiosity/output/vertex_colors.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace rad {

namespace {

// The values of one side (front, or back where there is one) of every element.
struct SideValues {
  const ElementMesh& mesh;
  std::span<const glm::dvec3> values;
  bool back;
  std::size_t index(std::uint32_t element) const {
    const std::uint32_t side = back ? mesh.side_of(element, true) : ElementMesh::kNoBack;
    return side != ElementMesh::kNoBack ? side : element;
  }
};

// Each grouped element's value plus its group's slope across it. A group is one element to the
// solver, so its triangles' values differ only by their own reflectance and direct light; shown
// as they are, a group would be a flat blot with a step at its edge. The slope is the least-
// squares gradient of the groups' means over the neighbouring groups' centres (those sharing a
// vertex), in the group's plane, limited so that no triangle passes the neighbours' range. It
// sums to zero over the group's area, so every group's mean, and the picture's light, stay.
void add_group_slopes(const SideValues& side, std::vector<glm::dvec3>& out) {
  const ElementMesh& mesh = side.mesh;
  const std::size_t groups = mesh.group_count();
  struct Group {
    double area = 0.0;
    glm::dvec3 centre{0.0}, normal{0.0}, mean{0.0};
    glm::dvec3 low{0.0}, high{0.0};
    glm::dmat3 moments{0.0};
    std::array<glm::dvec3, 3> rise{};  // per channel: sum of w d (mean_k - mean_g)
  };
  std::vector<Group> group(groups);
  for (std::uint32_t g = 0; g < groups; ++g) {
    Group& G = group[g];
    for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1]; ++e) {
      G.area += mesh.area[e];
      G.centre += mesh.area[e] * mesh.centroid[e];
      G.normal += mesh.area[e] * mesh.normal[e];
      G.mean += mesh.area[e] * side.values[side.index(e)];
    }
    if (G.area > 0.0) {
      G.centre /= G.area;
      G.mean /= G.area;
    }
    G.low = G.high = G.mean;
  }
  std::vector<std::uint32_t> around;  // the distinct groups at one vertex
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    around.clear();
    for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
         ++k) {
      const std::uint32_t g = mesh.element_group[mesh.vertex_elements[k]];
      if (std::find(around.begin(), around.end(), g) == around.end()) around.push_back(g);
    }
    for (const std::uint32_t g : around) {
      for (const std::uint32_t n : around) {
        if (n == g) continue;
        Group& G = group[g];
        const glm::dvec3 d = group[n].centre - G.centre;
        const double length2 = glm::dot(d, d);
        if (!(length2 > 0.0)) continue;
        const double w = 1.0 / length2;
        G.moments += w * glm::outerProduct(d, d);
        for (int c = 0; c < 3; ++c) G.rise[c] += w * d * (group[n].mean[c] - G.mean[c]);
        G.low = glm::min(G.low, group[n].mean);
        G.high = glm::max(G.high, group[n].mean);
      }
    }
  }
  for (std::uint32_t g = 0; g < groups; ++g) {
    const std::uint32_t first = mesh.group_first_element[g], last = mesh.group_first_element[g + 1];
    const Group& G = group[g];
    const double trace = G.moments[0][0] + G.moments[1][1] + G.moments[2][2];
    if (last - first < 2 || !(trace > 0.0) || !(glm::length(G.normal) > 0.0)) continue;
    // A group with no backs shows its fronts on both passes: sloped once.
    if (side.back && mesh.side_of(first, true) == ElementMesh::kNoBack) continue;
    // The centres lie about a surface: pinning the slope along the normal keeps the system
    // regular. With neighbours on one line only it stays singular across it; no slope then.
    const glm::dvec3 n = glm::normalize(G.normal);
    const glm::dmat3 system = G.moments + trace * glm::outerProduct(n, n);
    if (!(std::abs(glm::determinant(system)) > 1e-12 * trace * trace * trace)) continue;
    const glm::dmat3 inverse = glm::inverse(system);
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 slope = inverse * G.rise[c];
      double limit = 1.0;
      for (std::uint32_t e = first; e < last; ++e) {
        const double ramp = glm::dot(slope, mesh.centroid[e] - G.centre);
        if (ramp > 0.0) limit = std::min(limit, (G.high[c] - G.mean[c]) / ramp);
        if (ramp < 0.0) limit = std::min(limit, (G.low[c] - G.mean[c]) / ramp);
      }
      for (std::uint32_t e = first; e < last; ++e) {
        // Never below zero where the value was not (a dark triangle beside a bright group).
        double& value = out[side.index(e)][c];
        value = std::max(std::min(value, 0.0),
                         value + limit * glm::dot(slope, mesh.centroid[e] - G.centre));
      }
    }
  }
}

}  // namespace

std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> input) {
  assert(input.size() == mesh.element_count() || input.size() == mesh.side_count());
  const bool backs = mesh.two_sided() && input.size() == mesh.side_count();
  std::vector<glm::dvec3> sloped;
  if (mesh.grouped()) {
    sloped.assign(input.begin(), input.end());
    for (int back = 0; back <= int(backs); ++back) {
      add_group_slopes(SideValues{mesh, input, back != 0}, sloped);
    }
  }
  const std::span<const glm::dvec3> values = mesh.grouped() ? sloped : input;
  const std::size_t vertices = mesh.vertex_count();
  std::vector<glm::vec3> colors(backs ? 2 * vertices : vertices);
  for (int back = 0; back <= int(backs); ++back) {
    const SideValues side{mesh, values, back != 0};
    for (std::size_t v = 0; v < vertices; ++v) {
      glm::dvec3 weighted_sum{0.0};
      double total_area = 0.0;
      for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
           ++k) {
        const std::uint32_t element = mesh.vertex_elements[k];
        weighted_sum += mesh.area[element] * values[side.index(element)];
        total_area += mesh.area[element];
      }
      colors[back * vertices + v] =
          total_area > 0.0 ? glm::vec3(weighted_sum / total_area) : glm::vec3(0.0f);
    }
  }
  return colors;
}

std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh) {
  std::vector<glm::dvec3> values(mesh.side_count());
  for (std::size_t s = 0; s < values.size(); ++s) {
    const std::uint32_t e = mesh.side_element(s);
    values[s] = mesh.emission[e] + mesh.reflectance[e];
  }
  return values;
}

}  // namespace rad
