#include "radiosity/mesh/bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "radiosity/mesh/box.h"

namespace rad {

namespace {

constexpr int bin_count = 16;
constexpr std::uint32_t max_leaf_size = 4;
// Shadow segments lose this fraction of their length at each end: far more than the rounding of
// a point placed on a surface, far less than any gap that matters for light.
constexpr double segment_end_margin = 1e-7;
// Barycentric slack so that a ray through the shared edge of two blockers hits at least one.
constexpr double barycentric_margin = 1e-10;
// Rays closer than this (as the sine of the angle) to a triangle's plane miss it.
constexpr double smallest_sine_to_plane = 1e-12;
// Node boxes grow by this fraction of the largest coordinate, so that rounding in the slab test
// never loses a triangle that Moeller-Trumbore would hit.
constexpr double relative_box_padding = 1e-9;

// Where to cut a node: its elements whose centroid falls in bins 0..last_left_bin go left.
struct Split {
  int axis = -1;
  int last_left_bin = 0;
  double cost = std::numeric_limits<double>::infinity();  // sum of child half areas x counts
};

class Builder {
 public:
  Builder(const std::vector<Box>& bounds, const std::vector<glm::dvec3>& centroid,
          std::vector<std::uint32_t>& order)
      : bounds_(bounds), centroid_(centroid), order_(order) {}

  int bin_of(double coordinate, double low, double scale) const {
    return std::min(bin_count - 1, static_cast<int>((coordinate - low) * scale));
  }

  Split best_split(std::uint32_t first, std::uint32_t count, const Box& centroids) const {
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const double low = centroids.low[axis];
      const double extent = centroids.high[axis] - low;
      if (!(extent > 0.0)) continue;
      const double scale = bin_count / extent;
      std::array<Box, bin_count> bin_box;
      std::array<std::uint32_t, bin_count> bin_size{};
      for (std::uint32_t k = first; k < first + count; ++k) {
        const std::uint32_t element = order_[k];
        const int bin = bin_of(centroid_[element][axis], low, scale);
        bin_box[bin].grow(bounds_[element]);
        ++bin_size[bin];
      }
      // Costs of the right side for every cut, swept from the right; then the left from the left.
      std::array<double, bin_count> right_cost{};
      Box right;
      std::uint32_t right_size = 0;
      for (int bin = bin_count - 1; bin > 0; --bin) {
        right.grow(bin_box[bin]);
        right_size += bin_size[bin];
        right_cost[bin] = right_size == 0 ? 0.0 : right.half_area() * right_size;
      }
      Box left;
      std::uint32_t left_size = 0;
      for (int bin = 0; bin < bin_count - 1; ++bin) {
        left.grow(bin_box[bin]);
        left_size += bin_size[bin];
        if (left_size == 0 || left_size == count) continue;
        const double cost = left.half_area() * left_size + right_cost[bin + 1];
        if (cost < best.cost) best = {axis, bin, cost};
      }
    }
    return best;
  }

  // Reorders order_[first, first + count) and returns where the right child starts (`first` for
  // a leaf).
  std::uint32_t partition(std::uint32_t first, std::uint32_t count, const Box& node_box,
                          const Box& centroids) {
    const auto begin = order_.begin() + first;
    const auto end = begin + count;
    const Split split = best_split(first, count, centroids);
    const double leaf_cost = node_box.half_area() * count;
    // Traversing a node costs about as much as one triangle test, hence the + half area.
    const bool split_pays = split.axis >= 0 && split.cost + node_box.half_area() < leaf_cost;
    if (split_pays || (split.axis >= 0 && count > max_leaf_size)) {
      const int axis = split.axis;
      const double low = centroids.low[axis];
      const double scale = bin_count / (centroids.high[axis] - low);
      const auto middle = std::partition(begin, end, [&](std::uint32_t element) {
        return bin_of(centroid_[element][axis], low, scale) <= split.last_left_bin;
      });
      return static_cast<std::uint32_t>(middle - order_.begin());
    }
    if (count <= max_leaf_size) return first;  // a leaf
    // All centroids coincide: any halving is as good as another.
    return first + count / 2;
  }

 private:
  const std::vector<Box>& bounds_;
  const std::vector<glm::dvec3>& centroid_;
  std::vector<std::uint32_t>& order_;
};

}  // namespace

double ray_reach(const ElementMesh& mesh) {
  if (mesh.vertex_count() == 0) return 1.0;
  Box bounds;
  for (const glm::dvec3& p : mesh.vertex_position) bounds.grow(p);
  return 2.0 * bounds.diagonal() + 1.0;
}

Bvh::Bvh(const ElementMesh& mesh, std::uint32_t leaf_size) {
  const auto count = static_cast<std::uint32_t>(mesh.element_count());
  if (count == 0) return;
  std::vector<Box> bounds(count);
  std::vector<glm::dvec3> centroid(count);
  double largest_coordinate = 0.0;
  for (std::uint32_t e = 0; e < count; ++e) {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 corner = mesh.corner(e, k);
      bounds[e].grow(corner);
      largest_coordinate = std::max(
          {largest_coordinate, std::abs(corner.x), std::abs(corner.y), std::abs(corner.z)});
    }
    centroid[e] = 0.5 * (bounds[e].low + bounds[e].high);
  }
  const glm::dvec3 padding(relative_box_padding * largest_coordinate +
                           std::numeric_limits<double>::min());

  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  Builder builder(bounds, centroid, order);
  nodes_.reserve(2 * static_cast<std::size_t>(count));
  nodes_.push_back({{}, {}, 0, count});
  struct Task {
    std::uint32_t node;
    int depth;
  };
  std::vector<Task> tasks{{0, 0}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    const std::uint32_t first = nodes_[task.node].first;
    const std::uint32_t size = nodes_[task.node].count;
    Box box, centroids;
    for (std::uint32_t k = first; k < first + size; ++k) {
      box.grow(bounds[order[k]]);
      centroids.grow(centroid[order[k]]);
    }
    nodes_[task.node].low = box.low - padding;
    nodes_[task.node].high = box.high + padding;
    depth_ = std::max(depth_, task.depth);
    if (size <= leaf_size || task.depth >= max_depth) continue;
    const std::uint32_t middle = builder.partition(first, size, box, centroids);
    if (middle == first || middle == first + size) continue;
    const auto children = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({{}, {}, first, middle - first});
    nodes_.push_back({{}, {}, middle, first + size - middle});
    nodes_[task.node].first = children;
    nodes_[task.node].count = 0;
    tasks.push_back({children, task.depth + 1});
    tasks.push_back({children + 1, task.depth + 1});
  }

  // Every node's range in leaf order: a leaf's, or the span of its children's.
  spans_.resize(nodes_.size());
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    const Node& node = nodes_[k];
    if (node.count > 0) {
      spans_[k] = {node.first, node.count};
    } else {
      const auto& left = spans_[node.first];
      const auto& right = spans_[node.first + 1];
      spans_[k] = {left[0], right[0] + right[1] - left[0]};
    }
  }
  triangles_.reserve(count);
  elements_ = order;
  for (std::uint32_t element : order) {
    const glm::dvec3 a = mesh.corner(element, 0);
    const glm::dvec3 edge1 = mesh.corner(element, 1) - a;
    const glm::dvec3 edge2 = mesh.corner(element, 2) - a;
    triangles_.push_back({a, edge1, edge2, glm::length(glm::cross(edge1, edge2))});
  }
}

bool Bvh::intersect_triangle(std::uint32_t index, const Ray& ray, Hit& hit) const {
  const Triangle& triangle = triangles_[index];
  const glm::dvec3 p = glm::cross(ray.direction, triangle.edge2);
  const double determinant = glm::dot(triangle.edge1, p);
  // |determinant| = |direction| |edge1 x edge2| |sine of the angle to the plane|.
  const double parallel_limit =
      smallest_sine_to_plane * glm::length(ray.direction) * triangle.twice_area;
  if (!(std::abs(determinant) > parallel_limit)) return false;
  const double inverse = 1.0 / determinant;
  const glm::dvec3 s = ray.origin - triangle.origin;
  const double u = glm::dot(s, p) * inverse;
  if (u < -barycentric_margin || u > 1.0 + barycentric_margin) return false;
  const glm::dvec3 q = glm::cross(s, triangle.edge1);
  const double v = glm::dot(ray.direction, q) * inverse;
  if (v < -barycentric_margin || u + v > 1.0 + barycentric_margin) return false;
  const double t = glm::dot(triangle.edge2, q) * inverse;
  if (!(t > ray.t_min && t < ray.t_max)) return false;
  hit = {elements_[index], t, {u, v}};
  return true;
}

namespace {

// The ray's parameter where it enters the box, if it does within [t_min, t_max].
inline bool enters_box(const glm::dvec3& low, const glm::dvec3& high, const glm::dvec3& origin,
                       const glm::dvec3& inverse_direction, double t_min, double t_max,
                       double& entry) {
  const glm::dvec3 t_low = (low - origin) * inverse_direction;
  const glm::dvec3 t_high = (high - origin) * inverse_direction;
  const glm::dvec3 t_near = glm::min(t_low, t_high);
  const glm::dvec3 t_far = glm::max(t_low, t_high);
  entry = std::max(std::max(t_min, t_near.x), std::max(t_near.y, t_near.z));
  const double exit = std::min(std::min(t_max, t_far.x), std::min(t_far.y, t_far.z));
  return entry <= exit;
}

// 1 / direction with zero components replaced by a huge finite value, so that the slab test
// never multiplies zero by infinity.
glm::dvec3 safe_inverse(const glm::dvec3& direction) {
  glm::dvec3 inverse;
  for (int k = 0; k < 3; ++k) {
    const double component = direction[k];
    inverse[k] = std::abs(component) > 1e-300 ? 1.0 / component : 1e300;
  }
  return inverse;
}

}  // namespace

template <typename OnTriangle>
void Bvh::traverse(Ray& ray, OnTriangle&& on_triangle) const {
  if (nodes_.empty()) return;
  struct Pending {
    std::uint32_t node;
    double entry;
  };
  std::array<Pending, stack_size> stack;
  int pending = 0;
  double entry = 0.0;
  if (!enters_box(nodes_[0].low, nodes_[0].high, ray.origin, ray.inverse_direction, ray.t_min,
                  ray.t_max, entry)) {
    return;
  }
  std::uint32_t current = 0;
  for (;;) {
    const Node& node = nodes_[current];
    bool descended = false;
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        if (on_triangle(k, ray)) return;
      }
    } else {
      double entry_a = 0.0, entry_b = 0.0;
      const Node& a = nodes_[node.first];
      const Node& b = nodes_[node.first + 1];
      const bool hits_a = enters_box(a.low, a.high, ray.origin, ray.inverse_direction, ray.t_min,
                                     ray.t_max, entry_a);
      const bool hits_b = enters_box(b.low, b.high, ray.origin, ray.inverse_direction, ray.t_min,
                                     ray.t_max, entry_b);
      if (hits_a && hits_b) {
        const bool a_first = entry_a <= entry_b;
        stack[pending++] =
            a_first ? Pending{node.first + 1, entry_b} : Pending{node.first, entry_a};
        current = a_first ? node.first : node.first + 1;
        descended = true;
      } else if (hits_a || hits_b) {
        current = hits_a ? node.first : node.first + 1;
        descended = true;
      }
    }
    if (descended) continue;
    // Pop the next pending node the ray still reaches before its (possibly lowered) t_max.
    for (;;) {
      if (pending == 0) return;
      const Pending next = stack[--pending];
      if (next.entry <= ray.t_max) {
        current = next.node;
        break;
      }
    }
  }
}

bool inside_a_solid(const Bvh& bvh, const ElementMesh& mesh, glm::dvec3 point, glm::dvec3 normal,
                    double lift, std::uint32_t ignore) {
  const std::optional<Hit> hit = bvh.intersect(point + lift * normal, normal, INFINITY, ignore);
  return hit && glm::dot(mesh.normal[hit->element], normal) > 0.0;
}

bool Bvh::occluded(glm::dvec3 origin, glm::dvec3 target, std::uint32_t ignore_a,
                   std::uint32_t ignore_b) const {
  const glm::dvec3 direction = target - origin;
  Ray ray{origin, direction, safe_inverse(direction), segment_end_margin, 1.0 - segment_end_margin};
  bool blocked = false;
  Hit hit;
  traverse(ray, [&](std::uint32_t k, const Ray& query) {
    if (elements_[k] == ignore_a || elements_[k] == ignore_b) return false;
    blocked = intersect_triangle(k, query, hit);
    return blocked;
  });
  return blocked;
}

glm::dvec3 Bvh::transmittance(glm::dvec3 origin, glm::dvec3 target,
                              std::span<const glm::dvec3> transmittance, std::uint32_t ignore_a,
                              std::uint32_t ignore_b) const {
  const glm::dvec3 direction = target - origin;
  Ray ray{origin, direction, safe_inverse(direction), segment_end_margin, 1.0 - segment_end_margin};
  glm::dvec3 passed(1.0);
  // A ray through the edge two elements of a pane share hits both: a crossing at the distance
  // of one already counted is the same surface.
  constexpr std::size_t kCrossings = 32;
  std::array<double, kCrossings> crossed;
  std::size_t crossings = 0;
  const double same = 1e-9;
  Hit hit;
  traverse(ray, [&](std::uint32_t k, const Ray& query) {
    const std::uint32_t element = elements_[k];
    if (element == ignore_a || element == ignore_b || !intersect_triangle(k, query, hit)) {
      return false;
    }
    const glm::dvec3& pane = transmittance[element];
    if (pane == glm::dvec3(0.0)) {
      passed = pane;
      return true;
    }
    const auto first = crossed.begin(), last = first + crossings;
    if (std::any_of(first, last, [&](double t) { return std::abs(t - hit.t) < same; })) {
      return false;
    }
    if (crossings < kCrossings) crossed[crossings++] = hit.t;
    passed *= pane;
    return false;
  });
  return passed;
}

void Bvh::crossings(glm::dvec3 origin, glm::dvec3 target,
                    std::vector<std::uint32_t>& elements) const {
  const glm::dvec3 direction = target - origin;
  Ray ray{origin, direction, safe_inverse(direction), 0.0, 1.0};
  Hit hit;
  traverse(ray, [&](std::uint32_t k, const Ray& query) {
    if (intersect_triangle(k, query, hit)) elements.push_back(elements_[k]);
    return false;
  });
}

std::optional<Hit> Bvh::intersect(glm::dvec3 origin, glm::dvec3 direction, double t_max,
                                  std::uint32_t ignore) const {
  Ray ray{origin, direction, safe_inverse(direction), 0.0, t_max};
  std::optional<Hit> nearest;
  Hit hit;
  traverse(ray, [&](std::uint32_t k, Ray& query) {
    if (elements_[k] != ignore && intersect_triangle(k, query, hit)) {
      nearest = hit;
      query.t_max = hit.t;
    }
    return false;
  });
  return nearest;
}

}  // namespace rad
