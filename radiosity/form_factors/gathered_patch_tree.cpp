#include "radiosity/form_factors/gathered_patch_tree.h"

#include <algorithm>
#include <numeric>

#include "radiosity/mesh/box.h"

namespace rad {

namespace {

// A leaf's elements are summed one by one when near; four keep the leaves' own extent, and so
// the reach below which they open, close to an element's.
constexpr std::uint32_t kLeafElements = 4;
// The stack of GatheredPatchTree::visit holds one pending right child per level.
constexpr int kMaxDepth = 60;

}  // namespace

GatheredPatchTree::GatheredPatchTree(const ElementMesh& mesh, std::uint32_t patch) {
  const std::uint32_t first = mesh.patch_first_element[patch];
  const std::uint32_t count = mesh.patch_first_element[patch + 1] - first;
  elements_.resize(count);
  std::iota(elements_.begin(), elements_.end(), first);
  nodes_.reserve(2 * (count / kLeafElements + 1));
  build(mesh, 0, count, 0);
}

std::uint32_t GatheredPatchTree::build(const ElementMesh& mesh, std::uint32_t first,
                                       std::uint32_t count, int depth) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.first = first;
  node.count = count;
  Box corners, centroids;
  glm::dvec3 weighted_normal(0.0);
  for (std::uint32_t k = first; k < first + count; ++k) {
    const std::uint32_t e = elements_[k];
    for (int c = 0; c < 3; ++c) corners.grow(mesh.corner(e, c));
    centroids.grow(mesh.centroid[e]);
    node.area += mesh.area[e];
    node.centroid += mesh.area[e] * mesh.centroid[e];
    weighted_normal += mesh.area[e] * mesh.normal[e];
  }
  if (node.area > 0.0) node.centroid /= node.area;
  const double length = glm::length(weighted_normal);
  node.normal = length > 0.0 ? weighted_normal / length : mesh.normal[elements_[first]];
  node.extent = corners.diagonal();
  if (count > kLeafElements && depth < kMaxDepth) {
    // Halve at the median centroid along the widest axis.
    const glm::dvec3 size = centroids.high - centroids.low;
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    std::nth_element(elements_.begin() + first, elements_.begin() + first + half,
                     elements_.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
                       return mesh.centroid[a][axis] < mesh.centroid[b][axis];
                     });
    build(mesh, first, half, depth + 1);
    node.right = build(mesh, first + half, count - half, depth + 1);
  }
  nodes_[index] = node;
  return index;
}

}  // namespace rad
