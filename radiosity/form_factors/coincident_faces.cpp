#include "radiosity/form_factors/coincident_faces.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/mesh/bvh.h"

namespace rad {

namespace {

using Polygon = std::vector<glm::dvec2>;

double cross(glm::dvec2 a, glm::dvec2 b) {
  return a.x * b.y - a.y * b.x;
}

double area(const Polygon& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    twice += cross(polygon[k], polygon[(k + 1) % polygon.size()]);
  }
  return 0.5 * std::abs(twice);
}

// The part of a convex polygon where side * cross(b - a, p - a) >= 0 (Sutherland-Hodgman).
Polygon clip(const Polygon& polygon, glm::dvec2 a, glm::dvec2 b, double side) {
  Polygon kept;
  auto distance = [&](glm::dvec2 p) { return side * cross(b - a, p - a); };
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const glm::dvec2 p = polygon[k], q = polygon[(k + 1) % polygon.size()];
    const double dp = distance(p), dq = distance(q);
    if (dp >= 0.0) kept.push_back(p);
    if ((dp < 0.0) != (dq < 0.0)) kept.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return kept;
}

// Convex pieces of `piece` outside the counter-clockwise triangle `cut`: for each edge of the
// cut in turn, what lies outside it and inside the edges before it.
void subtract(const Polygon& piece, const std::array<glm::dvec2, 3>& cut,
              std::vector<Polygon>& out) {
  Polygon inside = piece;
  for (int k = 0; k < 3 && inside.size() >= 3; ++k) {
    const glm::dvec2 a = cut[k], b = cut[(k + 1) % 3];
    Polygon outside = clip(inside, a, b, -1.0);
    if (outside.size() >= 3) out.push_back(std::move(outside));
    inside = clip(inside, a, b, 1.0);
  }
}

// Whether element sides in the plane of `side` and facing it cover it wholly (`covered`), and
// how much of its area sides in its plane facing its way overlap (`overlapped`). A two-sided
// element in the plane does both: one side faces it, the other its way.
struct PlaneContacts {
  bool covered = false;
  double overlapped = 0.0;  // a fraction of its area
};

PlaneContacts contacts_in_plane(const ElementMesh& mesh, const Bvh& bvh, std::uint32_t side) {
  const std::uint32_t element = mesh.side_element(side);
  const Triangle own = mesh.side_corners(side);
  const glm::dvec3 normal = mesh.side_normal(side);
  const double size = std::max(
      {glm::length(own[1] - own[0]), glm::length(own[2] - own[1]), glm::length(own[0] - own[2])});
  // Pressed against: a gap this small lets through light of that order, far below the
  // hemicube's own error, and it is well above the round-off of positions in double.
  const double tolerance = 1e-6 * size;
  // 2D coordinates in the element's plane, counter-clockwise seen from its front.
  const glm::dvec3 u = glm::normalize(own[1] - own[0]), v = glm::cross(normal, u);
  auto flat = [&](glm::dvec3 p) {
    return glm::dvec2(glm::dot(p - own[0], u), glm::dot(p - own[0], v));
  };
  const Polygon own_flat{flat(own[0]), flat(own[1]), flat(own[2])};
  const double own_area = area(own_flat);

  std::vector<Polygon> uncovered{own_flat}, next;
  double overlapped = 0.0;
  const glm::dvec3 margin(tolerance);
  const glm::dvec3 low = glm::min(own[0], glm::min(own[1], own[2])) - margin;
  const glm::dvec3 high = glm::max(own[0], glm::max(own[1], own[2])) + margin;
  bvh.any_element_in_box(
      low, high, [&](std::uint32_t other, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
        if (other == element) return false;
        for (glm::dvec3 p : {a, b, c}) {
          if (std::abs(glm::dot(p - own[0], normal)) > tolerance) return false;
        }
        // A one-sided face in the plane either faces the element's way (over it) or faces it
        // (against it); a two-sided one does both where it overlaps it.
        const bool same_way = glm::dot(mesh.normal[other], normal) > 0.0;
        const bool two_sided = mesh.side_of(other, true) != ElementMesh::kNoBack;
        // The other's corners counter-clockwise in the element's coordinates.
        const std::array<glm::dvec2, 3> corners =
            same_way ? std::array<glm::dvec2, 3>{flat(a), flat(b), flat(c)}
                     : std::array<glm::dvec2, 3>{flat(a), flat(c), flat(b)};
        double common_area = 0.0;
        if (same_way || two_sided) {
          // Neighbours in the plane touch along edges (no area); faces over it
          // overlap.
          Polygon common = own_flat;
          for (int k = 0; k < 3 && common.size() >= 3; ++k) {
            common = clip(common, corners[k], corners[(k + 1) % 3], 1.0);
          }
          if (common.size() >= 3) common_area = area(common);
          overlapped += common_area;
        }
        // A two-sided face's neighbours in its own surface touch it along edges only: cutting
        // them out would only splinter the pieces.
        const bool against = two_sided ? common_area > 1e-9 * own_area : !same_way;
        if (against && !uncovered.empty() && uncovered.size() <= 256) {
          next.clear();
          for (const Polygon& piece : uncovered) subtract(piece, corners, next);
          uncovered.swap(next);
        }
        return false;
      });
  double left = 0.0;
  for (const Polygon& piece : uncovered) left += area(piece);
  // Past 256 pieces the subtraction gave up: count the element as not covered.
  return {uncovered.size() <= 256 && left <= 1e-9 * own_area, std::min(1.0, overlapped / own_area)};
}

// Whether rays straight out of the side all meet the back of some element: the inside of a
// closed surface, one-sided or two-sided (a two-sided box on the floor seals the floor under it
// as a one-sided one does; no light reaches its inside but through the contact's cracks).
bool side_inside_a_solid(const ElementMesh& mesh, const Bvh& bvh, std::uint32_t side) {
  const std::uint32_t element = mesh.side_element(side);
  const glm::dvec3 normal = mesh.side_normal(side);
  const double lift = 1e-5 * std::sqrt(mesh.area[element]);  // clear of the covering faces
  for (const TrianglePoint& point : kGauss7) {
    const glm::dvec3 at = point.barycentric.x * mesh.corner(element, 0) +
                          point.barycentric.y * mesh.corner(element, 1) +
                          point.barycentric.z * mesh.corner(element, 2);
    if (!rad::inside_a_solid(bvh, mesh, at, normal, lift, element)) return false;
  }
  return true;
}

}  // namespace

CoincidentFaces find_coincident_faces(const ElementMesh& mesh, const SetupProgress& progress) {
  return find_coincident_faces(mesh, Bvh(mesh), progress);
}

CoincidentFaces find_coincident_faces(const ElementMesh& mesh, const Bvh& bvh,
                                      const SetupProgress& progress) {
  CoincidentFaces faces;
  const std::size_t count = mesh.side_count();
  faces.sealed.assign(count, false);
  faces.own_share.assign(count, 1.0);
  if (count == 0) return faces;
  constexpr std::uint32_t kProgressEvery = 4096;
  for (std::uint32_t s = 0; s < count; ++s) {
    if (progress && s % kProgressEvery == 0) progress(double(s) / count);
    const PlaneContacts contacts = contacts_in_plane(mesh, bvh, s);
    faces.sealed[s] = contacts.covered && side_inside_a_solid(mesh, bvh, s);
    faces.own_share[s] = 1.0 - 0.5 * contacts.overlapped;
  }
  return faces;
}

}  // namespace rad
