#include "radiosity/mesh/vertex_clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "radiosity/mesh/box.h"

namespace rad {

namespace {

constexpr int kAxisBits = 19;  // three axes and a direction bin (7 bits) in a 64-bit key
constexpr double kAxisCells = double(std::uint64_t{1} << kAxisBits);
constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();

}  // namespace

int direction_bin(glm::dvec3 d, int bands) {
  const glm::dvec3 a = glm::abs(d);
  int axis = 0;
  if (a.y > a[axis]) axis = 1;
  if (a.z > a[axis]) axis = 2;
  if (!(a[axis] > 0.0)) return 0;
  const int face = 2 * axis + (d[axis] < 0.0 ? 1 : 0);
  // The other two coordinates over the major one, in [-1, 1], in `bands` bands each.
  const auto band = [&](double c) {
    return std::clamp(static_cast<int>((c / a[axis] + 1.0) * 0.5 * bands), 0, bands - 1);
  };
  return bands * bands * face + bands * band(d[(axis + 1) % 3]) + band(d[(axis + 2) % 3]);
}

ClusteredTriangles cluster_vertices(std::span<const glm::dvec3> positions,
                                    std::span<const std::uint32_t> indices, double cell,
                                    std::span<const glm::dvec3> normals) {
  ClusteredTriangles out;
  // The used vertices by first use (order), and each one's place in it (used).
  std::vector<std::uint32_t> used(positions.size(), kUnused);
  std::vector<std::uint32_t> order;
  for (const std::uint32_t v : indices) {
    if (used[v] == kUnused) {
      used[v] = static_cast<std::uint32_t>(order.size());
      order.push_back(v);
    }
  }
  Box bounds;
  for (const std::uint32_t v : order) bounds.grow(positions[v]);
  const glm::dvec3 low = bounds.low;
  const glm::dvec3 cells = order.empty() ? glm::dvec3(0.0) : (bounds.high - low) / cell;
  const bool cluster = cell > 0.0 && std::isfinite(cell) && cells.x < kAxisCells &&
                       cells.y < kAxisCells && cells.z < kAxisCells;
  // Each used vertex's cluster, numbered by first use: itself where nothing is merged.
  std::vector<std::uint32_t> cluster_of(order.size());
  if (!cluster) {
    for (std::uint32_t k = 0; k < order.size(); ++k) cluster_of[k] = k;
    out.positions.reserve(order.size());
    for (const std::uint32_t v : order) out.positions.push_back(positions[v]);
  } else {
    // The used vertices sorted by their cube's key; a run of one key is one cluster.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(order.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) {
      const glm::dvec3 at = glm::floor((positions[order[k]] - low) / cell);
      const auto axis = [&](double c) {
        return static_cast<std::uint64_t>(std::clamp(c, 0.0, kAxisCells - 1.0));
      };
      const std::uint64_t bin =
          normals.empty() ? 0 : static_cast<std::uint64_t>(direction_bin(normals[order[k]]));
      keyed[k] = {bin << (3 * kAxisBits) | axis(at.x) << (2 * kAxisBits) | axis(at.y) << kAxisBits |
                      axis(at.z),
                  k};
    }
    std::sort(keyed.begin(), keyed.end());
    // Clusters numbered by their first vertex's first use, so that the output does not depend
    // on the keys' order.
    std::vector<std::uint32_t> first_of_run(order.size());
    for (std::size_t i = 0; i < keyed.size();) {
      std::size_t j = i;
      std::uint32_t first = keyed[i].second;
      for (; j < keyed.size() && keyed[j].first == keyed[i].first; ++j) {
        first = std::min(first, keyed[j].second);
      }
      for (std::size_t k = i; k < j; ++k) first_of_run[keyed[k].second] = first;
      i = j;
    }
    std::vector<std::uint32_t> number(order.size(), kUnused);
    std::vector<glm::dvec3> sum;
    std::vector<std::uint32_t> count;
    for (std::uint32_t k = 0; k < order.size(); ++k) {
      std::uint32_t& n = number[first_of_run[k]];
      if (n == kUnused) {
        n = static_cast<std::uint32_t>(sum.size());
        sum.emplace_back(0.0);
        count.push_back(0);
      }
      cluster_of[k] = n;
      sum[n] += positions[order[k]];
      ++count[n];
    }
    out.positions.resize(sum.size());
    for (std::size_t n = 0; n < sum.size(); ++n) {
      out.positions[n] = sum[n] / static_cast<double>(count[n]);  // exact for a vertex alone
    }
  }
  // The triangles on their clusters: collapsed ones dropped, repeats (either winding) kept once.
  // Sorted corners, the triangle's index, and its winding: 0 where its corners run as the sorted
  // ones do (an even permutation of them), 1 the other way round.
  std::vector<std::array<std::uint32_t, 5>> kept;
  kept.reserve(indices.size() / 3);
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    std::array<std::uint32_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = cluster_of[used[indices[t + k]]];
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    std::array<std::uint32_t, 3> s = c;
    std::sort(s.begin(), s.end());
    // Turned so that the smallest comes first, the corners are sorted exactly when they run the
    // sorted way.
    const int smallest = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
    const std::uint32_t winding = c[(smallest + 1) % 3] < c[(smallest + 2) % 3] ? 0u : 1u;
    kept.push_back({s[0], s[1], s[2], static_cast<std::uint32_t>(t / 3), winding});
  }
  std::sort(kept.begin(), kept.end());
  // The first of each set of corners, and whether the set had one winding, in input order.
  std::vector<std::pair<std::uint32_t, std::uint8_t>> triangles;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (i > 0 && std::equal(kept[i].begin(), kept[i].begin() + 3, kept[i - 1].begin())) {
      if (kept[i][4] != kept[i - 1][4]) triangles.back().second = 0;
      continue;
    }
    triangles.emplace_back(kept[i][3], std::uint8_t{1});
  }
  std::sort(triangles.begin(), triangles.end());
  out.indices.reserve(3 * triangles.size());
  out.source.reserve(triangles.size());
  out.one_winding.reserve(triangles.size());
  for (const auto& [t, one_winding] : triangles) {
    for (int k = 0; k < 3; ++k) out.indices.push_back(cluster_of[used[indices[3 * t + k]]]);
    out.source.push_back(t);
    out.one_winding.push_back(one_winding);
  }
  return out;
}

}  // namespace rad
