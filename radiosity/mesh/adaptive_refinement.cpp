#include "radiosity/mesh/adaptive_refinement.h"

#include <algorithm>
#include <array>
#include <bit>
#include <compare>
#include <stdexcept>
#include <unordered_map>

#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/element_builder.h"

namespace rad {

namespace {

// An edge by its end points' positions, the smaller (lexicographically) first, so that every
// element on it names it the same way whatever its material, triangle or orientation.
struct EdgeKey {
  glm::dvec3 low, high;
  bool operator==(const EdgeKey&) const = default;
};

std::weak_ordering compare_points(const glm::dvec3& p, const glm::dvec3& q) {
  for (int k = 0; k < 3; ++k) {
    if (p[k] < q[k]) return std::weak_ordering::less;
    if (p[k] > q[k]) return std::weak_ordering::greater;
  }
  return std::weak_ordering::equivalent;
}

EdgeKey edge_key(glm::dvec3 a, glm::dvec3 b) {
  a += glm::dvec3(0.0);  // -0.0 and +0.0 are the same place, as in the welder
  b += glm::dvec3(0.0);
  if (compare_points(b, a) < 0) std::swap(a, b);
  return {a, b};
}

struct EdgeKeyHash {
  std::size_t operator()(const EdgeKey& key) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const glm::dvec3* p : {&key.low, &key.high}) {
      for (int k = 0; k < 3; ++k) {
        h ^= std::bit_cast<std::uint64_t>((*p)[k]);
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 32;
      }
    }
    return static_cast<std::size_t>(h);
  }
};

// Edges in a strict total order: by length, ties broken by position. Splitting an element's
// longest edge in this order (rather than by corner index, as the uniform mesher may) makes a
// propagation chain climb strictly, so it can never come back to where it started.
bool edge_before(double squared_a, const EdgeKey& a, double squared_b, const EdgeKey& b) {
  if (squared_a != squared_b) return squared_a < squared_b;
  if (const auto order = compare_points(a.low, b.low); order != 0) return order < 0;
  return compare_points(a.high, b.high) < 0;
}

// A triangle of the mesh being refined: an input element or a piece of one.
struct Piece {
  SubTriangle shape;
  std::uint32_t triangle;
  std::uint32_t origin;           // the input element it lies in
  std::uint32_t first_child = 0;  // its halves are first_child and first_child + 1 once split
  bool alive = true;
};

class Refiner {
 public:
  explicit Refiner(const ElementMesh& mesh) {
    pieces_.reserve(2 * mesh.element_count());
    for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
      SubTriangle shape{{mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2)},
                        mesh.element_weights[e]};
      add_piece({shape, mesh.element_source_triangle[e], e});
    }
    alive_count_ = mesh.element_count();
  }

  // Splits the piece with its propagation, unless the mesh would pass `budget`; then leaves the
  // mesh as it was and returns false.
  bool split(std::uint32_t piece, std::size_t budget) {
    if (!pieces_[piece].alive) return true;  // already split by an earlier propagation
    const std::size_t first_new = pieces_.size();
    const std::size_t alive_before = alive_count_;
    killed_.clear();
    std::vector<std::uint32_t> chain{piece};
    while (!chain.empty()) {
      const std::uint32_t current = chain.back();
      if (!pieces_[current].alive) {
        chain.pop_back();
        continue;
      }
      const EdgeKey edge = longest_edge(current);
      // Everything on the edge must split it; one whose longest edge is another goes first.
      std::vector<std::uint32_t> sharing = edges_.at(edge);
      const auto blocker = std::find_if(sharing.begin(), sharing.end(), [&](std::uint32_t other) {
        return !(longest_edge(other) == edge);
      });
      if (blocker != sharing.end()) {
        chain.push_back(*blocker);
        continue;
      }
      for (std::uint32_t other : sharing) bisect(other, edge);
      chain.pop_back();
    }
    if (alive_count_ <= budget) return true;
    undo(first_new, alive_before);
    return false;
  }

  // The leaves below an input element, depth first, the first half before the second.
  template <typename Emit>
  void for_each_leaf(std::uint32_t element, Emit&& emit) const {
    std::vector<std::uint32_t> stack{element};
    while (!stack.empty()) {
      const Piece& piece = pieces_[stack.back()];
      stack.pop_back();
      if (piece.alive) {
        emit(piece);
      } else {
        stack.push_back(piece.first_child + 1);
        stack.push_back(piece.first_child);
      }
    }
  }

  std::size_t alive_count() const { return alive_count_; }

 private:
  std::array<EdgeKey, 3> edge_keys(std::uint32_t piece) const {
    const auto& p = pieces_[piece].shape.position;
    return {edge_key(p[0], p[1]), edge_key(p[1], p[2]), edge_key(p[2], p[0])};
  }

  EdgeKey longest_edge(std::uint32_t piece) const {
    const std::array<EdgeKey, 3> keys = edge_keys(piece);
    int longest = 0;
    double longest_squared = -1.0;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 d = keys[k].high - keys[k].low;
      const double squared = glm::dot(d, d);
      if (k == 0 || edge_before(longest_squared, keys[longest], squared, keys[k])) {
        longest = k;
        longest_squared = squared;
      }
    }
    return keys[longest];
  }

  void add_piece(const Piece& piece) {
    const auto index = static_cast<std::uint32_t>(pieces_.size());
    pieces_.push_back(piece);
    for (const EdgeKey& key : edge_keys(index)) edges_[key].push_back(index);
  }

  void unlink(std::uint32_t piece) {
    for (const EdgeKey& key : edge_keys(piece)) {
      const auto it = edges_.find(key);
      std::erase(it->second, piece);
      if (it->second.empty()) edges_.erase(it);
    }
  }

  void bisect(std::uint32_t index, const EdgeKey& edge) {
    const std::array<EdgeKey, 3> keys = edge_keys(index);
    const int k = static_cast<int>(std::find(keys.begin(), keys.end(), edge) - keys.begin());
    unlink(index);
    Piece& piece = pieces_[index];
    piece.alive = false;
    piece.first_child = static_cast<std::uint32_t>(pieces_.size());
    killed_.push_back(index);
    const Piece parent = piece;  // add_piece may move the vector
    for (const SubTriangle& half : split_edge(parent.shape, k)) {
      add_piece({half, parent.triangle, parent.origin});
    }
    ++alive_count_;
  }

  void undo(std::size_t first_new, std::size_t alive_before) {
    for (std::size_t p = first_new; p < pieces_.size(); ++p) {
      if (pieces_[p].alive) unlink(static_cast<std::uint32_t>(p));
    }
    pieces_.resize(first_new);
    for (std::uint32_t p : killed_) {
      if (p >= first_new) continue;
      pieces_[p].alive = true;
      for (const EdgeKey& key : edge_keys(p)) edges_[key].push_back(p);
    }
    alive_count_ = alive_before;
  }

  std::vector<Piece> pieces_;
  std::unordered_map<EdgeKey, std::vector<std::uint32_t>, EdgeKeyHash> edges_;
  std::vector<std::uint32_t> killed_;  // split during the current propagation
  std::size_t alive_count_ = 0;
};

double longest_edge_length(const ElementMesh& mesh, std::size_t element) {
  double longest = 0.0;
  for (int k = 0; k < 3; ++k) {
    longest =
        std::max(longest, glm::length(mesh.corner(element, (k + 1) % 3) - mesh.corner(element, k)));
  }
  return longest;
}

double largest_channel(const glm::dvec3& v) {
  return std::max({v.x, v.y, v.z});
}

// The input's element groups in the refined mesh, but those dissolved and those a member of
// which a neighbour's split cut (conformity): each of their elements is then alone. A group's
// members are a contiguous run of one patch, and refine() lays out every input element's pieces
// in order, so a group left whole is again a contiguous run.
void keep_whole_groups(const ElementMesh& mesh, RefinedMesh& refined,
                       std::vector<char>& dissolved) {
  std::vector<std::uint32_t> pieces(mesh.element_count(), 0);
  for (const std::uint32_t parent : refined.parent) ++pieces[parent];
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (pieces[e] != 1) dissolved[mesh.element_group[e]] = 1;
  }
  ElementMesh& out = refined.mesh;
  std::vector<std::uint32_t> first;
  for (std::uint32_t e = 0; e < out.element_count(); ++e) {
    const std::uint32_t parent = refined.parent[e];
    const std::uint32_t g = mesh.element_group[parent];
    if (dissolved[g] || parent == mesh.group_first_element[g]) {
      first.push_back(e);
    }
  }
  first.push_back(static_cast<std::uint32_t>(out.element_count()));
  assign_groups(out, std::move(first));
}

}  // namespace

std::vector<std::uint32_t> elements_to_split(const ElementMesh& mesh,
                                             const std::vector<glm::dvec3>& radiosity,
                                             const AdaptiveOptions& options) {
  if (radiosity.size() != mesh.element_count() && radiosity.size() != mesh.side_count()) {
    throw std::invalid_argument("elements_to_split: one radiosity per element or side expected");
  }
  // Each side is compared with the same side of its neighbours: the backs of two-sided
  // elements (element_mesh.h) with the backs, where the radiosity has them.
  const bool backs = mesh.two_sided() && radiosity.size() == mesh.side_count();
  auto value = [&](std::uint32_t element, bool back) -> const glm::dvec3& {
    const std::uint32_t side = back ? mesh.side_of(element, true) : element;
    return radiosity[side == ElementMesh::kNoBack ? element : side];
  };
  // The level differences are measured against: the larger of the two elements, but never
  // less than the scene's mean reflected radiosity, so that the smooth fall-off of a dim region
  // far from the lights (large relative steps of little light) is not chased.
  double reflected_power = 0.0, total_area = 0.0;
  for (std::size_t s = 0; s < radiosity.size(); ++s) {
    const std::uint32_t e = mesh.side_element(s);
    reflected_power +=
        mesh.area[e] * std::max(0.0, largest_channel(radiosity[s] - mesh.emission[e]));
    total_area += mesh.area[e];
  }
  if (!(reflected_power > 0.0)) return {};
  const double floor = reflected_power / total_area;
  // Neighbours are the elements around a welded vertex: exactly those whose values blend into
  // one vertex colour, where a jump shows as a smear (across a material or a crease nothing
  // blends, so a jump there is no artefact).
  std::vector<double> difference(mesh.element_count(), 0.0);
  for (int back = 0; back <= int(backs); ++back) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const std::uint32_t first = mesh.vertex_element_offset[v];
      const std::uint32_t last = mesh.vertex_element_offset[v + 1];
      for (std::uint32_t a = first; a < last; ++a) {
        for (std::uint32_t b = a + 1; b < last; ++b) {
          const std::uint32_t i = mesh.vertex_elements[a], j = mesh.vertex_elements[b];
          const glm::dvec3& bi = value(i, back);
          const glm::dvec3& bj = value(j, back);
          const double scale = std::max({largest_channel(bi), largest_channel(bj), floor});
          const double relative = largest_channel(glm::abs(bi - bj)) / scale;
          difference[i] = std::max(difference[i], relative);
          difference[j] = std::max(difference[j], relative);
        }
      }
    }
  }
  const double min_edge = options.min_edge > 0.0 ? options.min_edge : mesh.max_edge / 8.0;
  std::vector<std::uint32_t> marked;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (difference[e] > options.threshold && longest_edge_length(mesh, e) >= 2.0 * min_edge) {
      marked.push_back(e);
    }
  }
  std::stable_sort(marked.begin(), marked.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return difference[a] > difference[b]; });
  // Every split adds at least one element, so no more than this many can fit.
  const std::size_t budget =
      options.element_budget > 0 ? options.element_budget : 4 * mesh.element_count();
  const std::size_t room = budget > mesh.element_count() ? budget - mesh.element_count() : 0;
  if (marked.size() > room) marked.resize(room);
  return marked;
}

RefinedMesh refine(const Scene& scene, const ElementMesh& mesh,
                   std::span<const std::uint32_t> to_split, std::size_t element_budget) {
  if (mesh.element_weights.size() != mesh.element_count() ||
      mesh.element_patch.size() != mesh.element_count()) {
    throw std::invalid_argument(
        "refine: the mesh lacks its elements' source weights or patches (mesh_scene makes them)");
  }
  Refiner refiner(mesh);
  RefinedMesh refined;
  // An element group asked to be finer has its triangles, each smaller than an element already,
  // become elements of their own: the group is dissolved, not its triangles split.
  std::vector<char> dissolved(mesh.grouped() ? mesh.group_count() : 0, 0);
  for (std::uint32_t element : to_split) {
    if (mesh.grouped() && mesh.group_size(mesh.element_group[element]) > 1) {
      dissolved[mesh.element_group[element]] = 1;
      ++refined.split_requested;
    } else if (refiner.split(element, element_budget)) {
      ++refined.split_requested;
    }
  }

  ElementMesh& out = refined.mesh;
  out.max_edge = mesh.max_edge;
  out.patch_max_edge = mesh.patch_max_edge;
  out.patch_area = mesh.patch_area;
  out.patch_normal = mesh.patch_normal;
  out.patch_centroid = mesh.patch_centroid;
  out.patch_corners = mesh.patch_corners;
  out.patch_gathered = mesh.patch_gathered;
  ElementAppender appender(scene, out, mesh.crease_angle_degrees, refiner.alive_count());
  refined.parent.reserve(refiner.alive_count());
  // An input element's pieces stay in its patch, and the input's patches are contiguous runs,
  // so visiting the input elements in order keeps every patch's elements contiguous.
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    out.patch_first_element.push_back(static_cast<std::uint32_t>(out.area.size()));
    for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1]; ++e) {
      refiner.for_each_leaf(e, [&](const Piece& piece) {
        appender.add(piece.triangle, piece.shape, p);
        refined.parent.push_back(piece.origin);
      });
    }
  }
  out.patch_first_element.push_back(static_cast<std::uint32_t>(out.area.size()));
  appender.finish();
  if (mesh.grouped()) keep_whole_groups(mesh, refined, dissolved);
  assign_sides(out, scene.materials);
  assign_closed_solids(out);
  return refined;
}

}  // namespace rad
