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

}  // namespace

// Each grouped element's value plus its group's slope across it. A group is one element to the
// solver, so its triangles' values differ only by their own reflectance and direct light; shown
// as they are, a group would be a flat blot with a step at its edge. The slope is the least-
// squares gradient of the groups' means over the neighbouring groups' centres (those sharing a
// vertex, weighted by 1 / distance^2 at each vertex they share), in the group's plane, limited
// so that no triangle passes the neighbours' range. It sums to zero over the group's area, so
// every group's mean, and the picture's light, stay. The construction finds what depends on the
// geometry alone: the groups' centres, their neighbours and the least-squares systems' inverses.
VertexColors::VertexColors(const ElementMesh& mesh) : mesh_(mesh) {
  if (!mesh.grouped()) return;
  const std::size_t groups = mesh.group_count();
  groups_.resize(groups);
  std::vector<glm::dvec3> normal(groups, glm::dvec3(0.0));
  for (std::uint32_t g = 0; g < groups; ++g) {
    GroupShape& G = groups_[g];
    for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1]; ++e) {
      G.area += mesh.area[e];
      G.centre += mesh.area[e] * mesh.centroid[e];
      normal[g] += mesh.area[e] * mesh.normal[e];
    }
    if (G.area > 0.0) G.centre /= G.area;
  }
  // Every ordered pair of distinct groups at each vertex, once per vertex they share.
  std::vector<std::uint64_t> pairs;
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
        if (n != g) pairs.push_back(std::uint64_t(g) << 32 | n);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<glm::dmat3> moments(groups, glm::dmat3(0.0));
  neighbour_offset_.assign(groups + 1, 0);
  for (std::size_t k = 0; k < pairs.size();) {
    std::size_t shared = k;
    while (shared < pairs.size() && pairs[shared] == pairs[k]) ++shared;
    const auto g = static_cast<std::uint32_t>(pairs[k] >> 32);
    const auto n = static_cast<std::uint32_t>(pairs[k] & 0xffffffffu);
    const glm::dvec3 d = groups_[n].centre - groups_[g].centre;
    const double length2 = glm::dot(d, d);
    if (length2 > 0.0) {
      const double w = double(shared - k) / length2;
      moments[g] += w * glm::outerProduct(d, d);
      neighbours_.push_back(n);
      neighbour_rise_.push_back(w * d);
      ++neighbour_offset_[g + 1];
    }
    k = shared;
  }
  for (std::size_t g = 0; g < groups; ++g) neighbour_offset_[g + 1] += neighbour_offset_[g];
  for (std::uint32_t g = 0; g < groups; ++g) {
    const double trace = moments[g][0][0] + moments[g][1][1] + moments[g][2][2];
    if (mesh.group_size(g) < 2 || !(trace > 0.0) || !(glm::length(normal[g]) > 0.0)) continue;
    // The centres lie about a surface: pinning the slope along the normal keeps the system
    // regular. With neighbours on one line only it stays singular across it; no slope then.
    const glm::dvec3 n = glm::normalize(normal[g]);
    const glm::dmat3 system = moments[g] + trace * glm::outerProduct(n, n);
    if (!(std::abs(glm::determinant(system)) > 1e-12 * trace * trace * trace)) continue;
    groups_[g].inverse = glm::inverse(system);
    groups_[g].sloped = true;
  }
}

void VertexColors::add_group_slopes(std::span<const glm::dvec3> values, bool back,
                                    std::vector<glm::dvec3>& out) const {
  const ElementMesh& mesh = mesh_;
  const SideValues side{mesh, values, back};
  const std::size_t groups = mesh.group_count();
  std::vector<glm::dvec3> mean(groups, glm::dvec3(0.0));
  for (std::uint32_t g = 0; g < groups; ++g) {
    for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1]; ++e) {
      mean[g] += mesh.area[e] * values[side.index(e)];
    }
    if (groups_[g].area > 0.0) mean[g] /= groups_[g].area;
  }
  for (std::uint32_t g = 0; g < groups; ++g) {
    const GroupShape& G = groups_[g];
    if (!G.sloped) continue;
    const std::uint32_t first = mesh.group_first_element[g], last = mesh.group_first_element[g + 1];
    // A group with no backs shows its fronts on both passes: sloped once.
    if (back && mesh.side_of(first, true) == ElementMesh::kNoBack) continue;
    std::array<glm::dvec3, 3> rise{};  // per channel: sum of w d (mean_n - mean_g)
    glm::dvec3 low = mean[g], high = mean[g];
    for (std::uint32_t k = neighbour_offset_[g]; k < neighbour_offset_[g + 1]; ++k) {
      const glm::dvec3& neighbour = mean[neighbours_[k]];
      for (int c = 0; c < 3; ++c) rise[c] += neighbour_rise_[k] * (neighbour[c] - mean[g][c]);
      low = glm::min(low, neighbour);
      high = glm::max(high, neighbour);
    }
    for (int c = 0; c < 3; ++c) {
      const glm::dvec3 slope = G.inverse * rise[c];
      double limit = 1.0;
      for (std::uint32_t e = first; e < last; ++e) {
        const double ramp = glm::dot(slope, mesh.centroid[e] - G.centre);
        if (ramp > 0.0) limit = std::min(limit, (high[c] - mean[g][c]) / ramp);
        if (ramp < 0.0) limit = std::min(limit, (low[c] - mean[g][c]) / ramp);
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

std::vector<glm::vec3> VertexColors::operator()(std::span<const glm::dvec3> input) const {
  const ElementMesh& mesh = mesh_;
  assert(input.size() == mesh.element_count() || input.size() == mesh.side_count());
  const bool backs = mesh.two_sided() && input.size() == mesh.side_count();
  std::vector<glm::dvec3> sloped;
  if (mesh.grouped()) {
    sloped.assign(input.begin(), input.end());
    for (int back = 0; back <= int(backs); ++back) add_group_slopes(input, back != 0, sloped);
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

std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> values) {
  return VertexColors(mesh)(values);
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
