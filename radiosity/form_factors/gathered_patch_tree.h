#pragma once
// The elements of a gathered patch (patch_gathering.h) as a tree of clusters, for the integral
// A_P F(P -> j) = sum over its elements e of A_e F(e -> j) that the near field needs for each
// receiver j close to the patch. Summed element by element it costs the patch's element count
// per receiver, and a dense export gathers thousands of triangles into one patch with
// thousands of near receivers: that product was most of a 250k-triangle bake (perf,
// BENCHMARKS.md). A cluster far from the receiver for its size counts as one point, its area at
// its centroid, as a far element already did; only the clusters near the receiver open up, so a
// receiver costs about the logarithm of the patch's elements plus its own neighbours.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

class GatheredPatchTree {
 public:
  // The tree over the elements of `patch`.
  GatheredPatchTree(const ElementMesh& mesh, std::uint32_t patch);

  // Calls far(area, centroid, normal) for each cluster that lies, whole, farther than
  // reach x (its extent + receiver_edge) from `receiver_centroid`, and element(e) for every
  // element of the clusters that do not. Together they cover each element of the patch once.
  template <class Far, class Element>
  void visit(glm::dvec3 receiver_centroid, double receiver_edge, double reach, Far&& far,
             Element&& element) const {
    std::uint32_t stack[64];
    int depth = 0;
    stack[depth++] = 0;
    while (depth > 0) {
      const Node& node = nodes_[stack[--depth]];
      const glm::dvec3 offset = receiver_centroid - node.centroid;
      const double near = reach * (node.extent + receiver_edge);
      if (glm::dot(offset, offset) >= near * near) {
        far(node.area, node.centroid, node.normal);
      } else if (node.right == 0) {
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) element(elements_[k]);
      } else {
        stack[depth++] = node.right;
        stack[depth++] = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;  // left
      }
    }
  }

  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    glm::dvec3 centroid{0.0};  // area-weighted
    glm::dvec3 normal{0.0};    // area-weighted mean, unit
    double area = 0.0;
    double extent = 0.0;      // the diagonal of its elements' bounding box
    std::uint32_t first = 0;  // its elements: elements_[first, first + count)
    std::uint32_t count = 0;
    std::uint32_t right = 0;  // its second child; 0 for a leaf (the first child follows it)
  };
  std::uint32_t build(const ElementMesh& mesh, std::uint32_t first, std::uint32_t count, int depth);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> elements_;  // the patch's elements, in the tree's order
};

}  // namespace rad
