#pragma once
// A bounding volume hierarchy over the elements of an ElementMesh, for shadow rays (the exact
// form factors), closest hits (finding the faces pressed against an element:
// coincident_faces.h) and hierarchical culling (the hemicube's faces). Built
// once with binned SAH; nodes are flattened and traversed without recursion. Everything is in
// double, like the mesh.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad {

inline constexpr std::uint32_t no_element = std::numeric_limits<std::uint32_t>::max();

// A length that takes a segment along a unit direction from any point within the mesh's bounds
// out of them (a ray "to the sky" or "from a distant light"): twice the bounds' diagonal, plus
// one; 1 for a mesh without vertices.
double ray_reach(const ElementMesh& mesh);

class Bvh;
// Whether a ray straight out along the unit `normal` from `point`, started `lift` along it (clear
// of a face pressed against the surface there), first meets the back of an element other than
// `ignore`: the point lies inside a solid (a box standing on the floor).
bool inside_a_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, glm::dvec3 normal,
                    double lift, std::uint32_t ignore = no_element);

struct Hit {
  std::uint32_t element = no_element;
  double t = 0.0;             // the hit point is origin + t * direction
  glm::dvec2 barycentric{0};  // weights of the element's corners 1 and 2
};

class Bvh {
 public:
  // Nodes of at most `leaf_size` elements are leaves. Rays want small leaves; culling, which
  // pays per node and little per element, wants larger ones.
  explicit Bvh(const ElementMesh& mesh, std::uint32_t leaf_size = 2);

  // True when an element other than the two ignored ones crosses the open segment
  // origin -> target. The segment's ends are shortened by a small fraction of its length, so
  // surfaces that merely touch the end points (neighbours in the same plane, walls meeting at an
  // edge) do not count as blockers.
  bool occluded(glm::dvec3 origin, glm::dvec3 target, std::uint32_t ignore_a = no_element,
                std::uint32_t ignore_b = no_element) const;

  // What of each channel gets through the open segment origin -> target, as occluded() finds
  // what crosses it: the product of the crossing elements' `transmittance` (one per element,
  // ElementMesh::transmittance), 0 as soon as one passes nothing.
  glm::dvec3 transmittance(glm::dvec3 origin, glm::dvec3 target,
                           std::span<const glm::dvec3> transmittance,
                           std::uint32_t ignore_a = no_element,
                           std::uint32_t ignore_b = no_element) const;

  // Appends to `elements` every element that crosses the open segment origin -> target, in no
  // particular order (closed_solids.h counts them). Unlike occluded(), the segment keeps its
  // whole length: a count of crossings from a point a hair off a surface, a hemicube's eye over
  // a tiny patch, must not lose that surface to a margin of the segment's length.
  void crossings(glm::dvec3 origin, glm::dvec3 target, std::vector<std::uint32_t>& elements) const;

  // The nearest element hit by origin + t * direction with 0 < t < t_max, skipping `ignore`
  // (typically the element the ray starts on).
  std::optional<Hit> intersect(glm::dvec3 origin, glm::dvec3 direction,
                               double t_max = std::numeric_limits<double>::infinity(),
                               std::uint32_t ignore = no_element) const;

  // Whether some element whose bounding box overlaps the box [low, high] passes
  // accept(element, corner_0, corner_1, corner_2) (the corners as stored here, exact to rounding);
  // the search stops at the first that does.
  // With `accept` turning away only elements that cannot block, false means that nothing can
  // block a segment inside the box.
  template <typename Accept>
  bool any_element_in_box(glm::dvec3 low, glm::dvec3 high, Accept&& accept) const;

  // Hierarchical culling, for sets that a box test can prune (a hemicube's frusta): each node's
  // box is classified as classify(node, low, high, state) -> the state its subtree keeps,
  // starting from `state` at the root; a state of 0 drops the subtree. visit(elements, state) is
  // then called with the elements of each leaf reached (a span of ids) and that leaf's state.
  template <typename Classify, typename Visit>
  void cull(std::uint32_t state, Classify&& classify, Visit&& visit) const;

  std::size_t node_count() const { return nodes_.size(); }
  // The elements of node `node`'s subtree (node 0 is the root), which lie together in leaf
  // order: for what a caller keeps per node (the hemicube's cones of closed solids' normals).
  std::span<const std::uint32_t> subtree_elements(std::uint32_t node) const {
    return {elements_.data() + spans_[node][0], spans_[node][1]};
  }
  int depth() const { return depth_; }

 private:
  // The traversal stacks grow by at most one entry per level, so bounding the depth bounds them.
  static constexpr int max_depth = 100;
  static constexpr int stack_size = max_depth + 2;

  // A leaf holds triangles [first, first + count); an inner node (count == 0) has its children
  // at nodes first and first + 1.
  struct Node {
    glm::dvec3 low;
    glm::dvec3 high;
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };
  // Corner 0 and the edges to corners 1 and 2, the form Moeller-Trumbore wants.
  struct Triangle {
    glm::dvec3 origin;
    glm::dvec3 edge1;
    glm::dvec3 edge2;
    double twice_area;
  };
  struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction;
    glm::dvec3 inverse_direction;
    double t_min;
    double t_max;  // lowered by closest-hit queries as hits are found
  };

  // Calls on_triangle(index into triangles_, ray) for every leaf triangle whose node the ray
  // reaches, nearer nodes first; stops when it returns true.
  template <typename OnTriangle>
  void traverse(Ray& ray, OnTriangle&& on_triangle) const;
  bool intersect_triangle(std::uint32_t triangle, const Ray& ray, Hit& hit) const;

  std::vector<Node> nodes_;
  std::vector<Triangle> triangles_;                  // in leaf order
  std::vector<std::uint32_t> elements_;              // element id of each triangle in leaf order
  std::vector<std::array<std::uint32_t, 2>> spans_;  // per node: its subtree's first, count
  int depth_ = 0;
};

template <typename Accept>
bool Bvh::any_element_in_box(glm::dvec3 low, glm::dvec3 high, Accept&& accept) const {
  auto overlaps = [&](const glm::dvec3& other_low, const glm::dvec3& other_high) {
    return glm::all(glm::lessThanEqual(other_low, high)) &&
           glm::all(glm::lessThanEqual(low, other_high));
  };
  if (nodes_.empty()) return false;
  std::array<std::uint32_t, stack_size> stack;
  int pending = 0;
  stack[pending++] = 0;
  while (pending > 0) {
    const Node& node = nodes_[stack[--pending]];
    if (!overlaps(node.low, node.high)) continue;
    if (node.count == 0) {
      stack[pending++] = node.first;
      stack[pending++] = node.first + 1;
      continue;
    }
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const Triangle& triangle = triangles_[k];
      const glm::dvec3 b = triangle.origin + triangle.edge1;
      const glm::dvec3 c = triangle.origin + triangle.edge2;
      if (overlaps(glm::min(triangle.origin, glm::min(b, c)),
                   glm::max(triangle.origin, glm::max(b, c))) &&
          accept(elements_[k], triangle.origin, b, c)) {
        return true;
      }
    }
  }
  return false;
}

template <typename Classify, typename Visit>
void Bvh::cull(std::uint32_t state, Classify&& classify, Visit&& visit) const {
  if (nodes_.empty()) return;
  struct Pending {
    std::uint32_t node;
    std::uint32_t state;  // the parent's
  };
  std::array<Pending, stack_size> stack;
  int pending = 0;
  stack[pending++] = {0, state};
  while (pending > 0) {
    const Pending next = stack[--pending];
    const Node& node = nodes_[next.node];
    const std::uint32_t kept = classify(next.node, node.low, node.high, next.state);
    if (kept == 0) continue;
    if (node.count == 0) {
      stack[pending++] = {node.first + 1, kept};
      stack[pending++] = {node.first, kept};
      continue;
    }
    visit(std::span<const std::uint32_t>(elements_.data() + node.first, node.count), kept);
  }
}

}  // namespace rad
