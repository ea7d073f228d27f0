// The hemicube's culling: which of the elements each face of a shot may show, by a test of
// every element or through the element hierarchy, both in the same float arithmetic so that
// their rows agree bit for bit. On llvmpipe a hemicube costs what its triangles cost.
#include <algorithm>
#include <bit>
#include <numbers>

#include <time.h>

#include "renderer/hemicube/hemicube.h"

namespace rad::gl {

namespace {

// Each face's frustum as four planes in the shooter's frame (x, y, z) = (t, b, n), eye at the
// origin: a point is outside a plane when dot(plane, point) > 0. Faces in the layout's order:
// top, +t, -t, +b, -b; the side faces' fourth plane is the horizon (z < 0).
constexpr float kFacePlanes[5][4][3] = {
    {{1, 0, -1}, {-1, 0, -1}, {0, 1, -1}, {0, -1, -1}},
    {{-1, 1, 0}, {-1, -1, 0}, {-1, 0, 1}, {0, 0, -1}},
    {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {0, 0, -1}},
    {{1, -1, 0}, {-1, -1, 0}, {0, -1, 1}, {0, 0, -1}},
    {{1, 1, 0}, {-1, 1, 0}, {0, 1, 1}, {0, 0, -1}},
};

// Outcode bits: 4f + k, outside plane k of face f; kBelowHorizon, below the shooter's plane.
constexpr std::uint32_t kBelowHorizon = 1u << 20;

// The bits that keep a triangle out of face f when all its corners have one: the face's four
// planes, and for the hierarchy's culling the top face also the horizon (the side faces have it
// as their fourth). What lies wholly below the horizon draws nothing (the vertex shader clips it
// away), so the top face skips it too.
constexpr std::uint32_t face_mask(int f) {
  return 0xfu << (4 * f);
}
constexpr std::uint32_t hierarchy_face_mask(int f) {
  return face_mask(f) | (f == 0 ? kBelowHorizon : 0u);
}

std::uint32_t outcode(glm::vec3 v) {
  std::uint32_t code = v.z < 0.0f ? kBelowHorizon : 0u;
  for (int f = 0; f < 5; ++f) {
    for (int k = 0; k < 4; ++k) {
      const float* plane = kFacePlanes[f][k];
      if (plane[0] * v.x + plane[1] * v.y + plane[2] * v.z > 0.0f) code |= 1u << (4 * f + k);
    }
  }
  return code;
}

// This thread's processor time: the culling's cost, not the machine's load.
double thread_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Both ways of culling compute a vertex's outcode with this, in the same float arithmetic.
std::uint32_t vertex_outcode(glm::vec3 position, glm::vec3 eye, glm::vec3 t, glm::vec3 b,
                             glm::vec3 n) {
  const glm::vec3 d = position - eye;
  return outcode({glm::dot(d, t), glm::dot(d, b), glm::dot(d, n)});
}

}  // namespace

void Hemicube::cull(const glm::dmat3& frame, glm::dvec3 eye, int slot) {
  // On llvmpipe a hemicube costs what its triangles cost: each goes only to the faces whose
  // frustum it may touch, and those wholly below the shooter's horizon go nowhere.
  const double start = thread_seconds();
  if (hierarchy_) {
    cull_hierarchy(frame, eye, slot);
  } else {
    cull_every_element(frame, eye, slot);
  }
  drawn_triangles_ = drawn_elements_[slot].size();
  cull_seconds_ += thread_seconds() - start;
}

void Hemicube::make_normal_cones() {
  normal_cones_.assign(hierarchy_->node_count(), NormalCone{});
  for (std::uint32_t node = 0; node < normal_cones_.size(); ++node) {
    const std::span<const std::uint32_t> elements = hierarchy_->subtree_elements(node);
    if (!std::all_of(elements.begin(), elements.end(),
                     [&](std::uint32_t e) { return mesh_.in_solid(e); })) {
      continue;
    }
    normal_cones_[node] =
        normal_cone(elements.size(), [&](std::size_t k) { return mesh_.normal[elements[k]]; });
  }
}

bool Hemicube::turned_away(std::uint32_t node, glm::dvec3 low, glm::dvec3 high,
                           glm::dvec3 eye) const {
  // Each element's normal lies within `spread` of the axis and each of its points within the
  // box's sphere, seen from the eye within `alpha` of the direction to its centre: the eye is
  // behind every element's plane when the direction from the centre to the eye lies within
  // pi / 2 - spread - alpha of -axis. By an angle to spare, so that each element is behind its
  // plane by more than the per-element test's margin.
  constexpr double kSpareAngle = 0.01;
  const NormalCone& cone = normal_cones_[node];
  if (!(cone.spread < 0.5 * std::numbers::pi)) return false;
  const glm::dvec3 centre = 0.5 * (low + high);
  const double radius = 0.5 * glm::length(high - low);
  const glm::dvec3 to_eye = eye - centre;
  const double distance = glm::length(to_eye);
  if (!((distance - radius) * kSpareAngle > 4.0 * back_margin_)) return false;  // too near
  const double alpha = std::asin(radius / distance);
  return cone.within_quarter_turn_of(-to_eye / distance, alpha + kSpareAngle);
}

void Hemicube::cull_every_element(const glm::dmat3& frame, glm::dvec3 eye, int slot) {
  const glm::vec3 t(frame[0]), b(frame[1]), n(frame[2]), e(eye);
  for (std::size_t v = 0; v < vertex_positions_.size(); ++v) {
    vertex_outside_[v] = vertex_outcode(vertex_positions_[v], e, t, b, n);
  }
  std::vector<std::uint32_t>& elements = drawn_elements_[slot];
  elements.clear();
  const std::size_t count = mesh_.element_count();
  for (int f = 0; f < 5; ++f) {
    for (std::uint32_t element = 0; element < count; ++element) {
      if (hidden_back(element, e)) continue;
      const auto& corners = mesh_.element_vertices[element];
      const std::uint32_t outside =
          vertex_outside_[corners[0]] & vertex_outside_[corners[1]] & vertex_outside_[corners[2]];
      if ((outside & face_mask(f)) == 0) elements.push_back(static_cast<std::uint32_t>(element));
    }
    face_ends_[slot][f] = elements.size();
  }
}

void Hemicube::cull_hierarchy(const glm::dmat3& frame, glm::dvec3 eye, int slot) {
  // The planes of kFacePlanes in mesh coordinates (a point p is outside plane i when
  // dot(normal[i], p - eye) > 0), and the horizon last, numbered as in an outcode.
  constexpr int kHorizon = 20;
  std::array<glm::dvec3, 21> normal;
  for (int f = 0; f < 5; ++f) {
    for (int k = 0; k < 4; ++k) {
      const float* plane = kFacePlanes[f][k];
      normal[4 * f + k] = frame * glm::dvec3(plane[0], plane[1], plane[2]);
    }
  }
  normal[kHorizon] = -frame[2];
  std::array<glm::dvec3, 21> abs_normal;
  for (int i = 0; i < 21; ++i) abs_normal[i] = glm::abs(normal[i]);
  const glm::dvec3 eye_in_mesh = eye + origin_;  // the hierarchy's boxes are not origin-relative

  // A box's state: bits 0..20 (as in an outcode), the planes it lies inside for certain, which
  // its subtree need not test again; bit kFaceShift + f, face f may show some of its triangles.
  // A face whose planes the box lies inside shows all of them, and they need no test.
  constexpr int kFaceShift = 24;
  constexpr std::uint32_t kPlanes = (1u << 21) - 1;
  auto certain_faces = [&](std::uint32_t state) {
    std::uint32_t certain = 0;
    for (int f = 0; f < 5; ++f) {
      if ((state & hierarchy_face_mask(f)) == hierarchy_face_mask(f)) certain |= 1u << f;
    }
    return certain;
  };
  const bool cones = culling_backs_ && !normal_cones_.empty();
  auto classify = [&](std::uint32_t node, const glm::dvec3& low, const glm::dvec3& high,
                      std::uint32_t state) {
    if (cones && turned_away(node, low, high, eye_in_mesh)) return 0u;
    std::uint32_t faces = state >> kFaceShift;
    const std::uint32_t undecided = faces & ~certain_faces(state);
    if (undecided == 0) return state;
    std::uint32_t untested = 0;
    for (int f = 0; f < 5; ++f) {
      if (undecided & (1u << f)) untested |= hierarchy_face_mask(f);
    }
    untested &= ~state;
    const glm::dvec3 centre = 0.5 * (low + high) - eye_in_mesh;
    const glm::dvec3 half = 0.5 * (high - low);
    std::uint32_t inside = state & kPlanes, outside = 0;
    for (std::uint32_t bits = untested; bits != 0; bits &= bits - 1) {
      const int i = std::countr_zero(bits);
      const double middle = glm::dot(normal[i], centre);
      const double spread = glm::dot(abs_normal[i], half);
      if (middle - spread > box_margin_) outside |= 1u << i;
      if (middle + spread < -box_margin_) inside |= 1u << i;
    }
    for (int f = 0; f < 5; ++f) {
      if ((undecided & (1u << f)) && (outside & hierarchy_face_mask(f))) faces &= ~(1u << f);
    }
    return faces == 0 ? 0u : inside | faces << kFaceShift;
  };

  if (++stamp_ == 0) {  // wrapped: forget every outcode
    std::fill(vertex_stamp_.begin(), vertex_stamp_.end(), 0u);
    stamp_ = 1;
  }
  const glm::vec3 t(frame[0]), b(frame[1]), n(frame[2]), e(eye);
  auto code = [&](std::uint32_t v) {
    if (vertex_stamp_[v] != stamp_) {
      vertex_stamp_[v] = stamp_;
      vertex_outside_[v] = vertex_outcode(vertex_positions_[v], e, t, b, n);
    }
    return vertex_outside_[v];
  };
  auto visit = [&](std::span<const std::uint32_t> leaf, std::uint32_t state) {
    const std::uint32_t faces = state >> kFaceShift;
    const std::uint32_t undecided = faces & ~certain_faces(state);
    for (std::uint32_t element : leaf) {
      if (hidden_back(element, e)) continue;
      for (int f = 0; f < 5; ++f) {
        if ((faces & (1u << f)) == 0) continue;
        if (undecided & (1u << f)) {
          const auto& corners = mesh_.element_vertices[element];
          const std::uint32_t outside = code(corners[0]) & code(corners[1]) & code(corners[2]);
          if (outside & hierarchy_face_mask(f)) continue;
        }
        face_bits_[f][element / 64] |= std::uint64_t{1} << (element % 64);
      }
    }
  };
  hierarchy_->cull(0x1fu << kFaceShift, classify, visit);

  // Each face's elements in index order, as the per-element test lists them: the z-buffer keeps
  // the first of two fragments at equal depth, so the order decides coplanar overlaps.
  std::vector<std::uint32_t>& elements = drawn_elements_[slot];
  elements.clear();
  for (int f = 0; f < 5; ++f) {
    std::vector<std::uint64_t>& bits = face_bits_[f];
    for (std::size_t word = 0; word < bits.size(); ++word) {
      for (std::uint64_t w = bits[word]; w != 0; w &= w - 1) {
        elements.push_back(static_cast<std::uint32_t>(64 * word + std::countr_zero(w)));
      }
      bits[word] = 0;
    }
    face_ends_[slot][f] = elements.size();
  }
}

void Hemicube::merge_faces(int slot) {
  std::vector<std::uint32_t>& elements = drawn_elements_[slot];
  std::size_t first = 0;
  for (int f = 0; f < 5; ++f) {
    for (std::size_t k = first; k < face_ends_[slot][f]; ++k) {
      face_mask_scratch_[elements[k]] |= static_cast<std::uint8_t>(1u << f);
    }
    first = face_ends_[slot][f];
  }
  // Each face's list is in element order, so the merged list is too, and so is every face's
  // share of it: the z-buffer breaks ties between the same triangles in the same order.
  std::sort(elements.begin(), elements.end());
  elements.erase(std::unique(elements.begin(), elements.end()), elements.end());
  std::vector<std::uint32_t>& masks = face_masks_lists_[slot];
  masks.clear();
  for (std::uint32_t element : elements) {
    masks.push_back(face_mask_scratch_[element]);
    face_mask_scratch_[element] = 0;
  }
}

void Hemicube::list_item_corners(std::span<const std::uint32_t> elements,
                                 std::vector<std::uint32_t>& indices) const {
  indices.clear();
  for (const std::uint32_t element : elements) {
    const auto& corners = item_corners_[element];
    indices.insert(indices.end(), corners.begin(), corners.end());
  }
}

}  // namespace rad::gl
