#include "radiosity/scene/view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

namespace rad {
namespace {

constexpr int kEnclosureRays = 64;

// The first surface a ray from the point meets in one direction.
struct FirstHit {
  double t = std::numeric_limits<double>::infinity();  // none
  bool seen_from_inside = false;  // the front of a surface, or a double-sided one
};

// One pass over the scene's triangles for all the rays at once: these queries run once per scene
// opened, where building a BVH would cost more than it saves. As every ray starts at `origin`, a
// ray can only cross a triangle inside the cone about the origin that holds its corners, which
// turns most rays away after one dot product; the others cross it when they lie on the same side
// of the three planes through the origin and each edge (signed volumes).
std::vector<FirstHit> first_hits(const Scene& scene, glm::dvec3 origin,
                                 const std::vector<glm::dvec3>& directions) {
  std::vector<FirstHit> hits(directions.size());
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const glm::dvec3 a = scene.corner_position[3 * t] - origin;
    const glm::dvec3 b = scene.corner_position[3 * t + 1] - origin;
    const glm::dvec3 c = scene.corner_position[3 * t + 2] - origin;
    const glm::dvec3 normal = glm::cross(b - a, c - a);  // the front side's
    const double plane = glm::dot(a, normal);            // 0: the origin is in its plane
    if (plane == 0.0) continue;
    const glm::dvec3 edge_ab = glm::cross(a, b), edge_bc = glm::cross(b, c),
                     edge_ca = glm::cross(c, a);
    const bool double_sided = scene.materials[scene.triangle_material[t]].double_sided;
    // The cone: about the mean of the corners' directions, out to the farthest corner. Where
    // that is a hemisphere or more it is no longer convex, and every ray is tested.
    const glm::dvec3 unit_a = glm::normalize(a), unit_b = glm::normalize(b),
                     unit_c = glm::normalize(c);
    const glm::dvec3 axis = unit_a + unit_b + unit_c;
    const double axis_length = glm::length(axis);
    glm::dvec3 unit_axis(0.0);
    double cone_cosine = -2.0;  // every ray
    if (axis_length > 0.0) {
      unit_axis = axis / axis_length;
      const double narrowest = std::min(
          {glm::dot(unit_axis, unit_a), glm::dot(unit_axis, unit_b), glm::dot(unit_axis, unit_c)});
      // A little wider than exact, so that rounding never loses a ray through a corner.
      if (narrowest > 0.0) cone_cosine = narrowest - 1e-9;
    }
    for (std::size_t r = 0; r < directions.size(); ++r) {
      const glm::dvec3& d = directions[r];
      if (glm::dot(d, unit_axis) < cone_cosine) continue;
      const double ab = glm::dot(d, edge_ab);
      const double bc = glm::dot(d, edge_bc);
      if ((ab < 0.0) != (bc < 0.0) && ab != 0.0 && bc != 0.0) continue;
      const double ca = glm::dot(d, edge_ca);
      const bool all_positive = ab >= 0.0 && bc >= 0.0 && ca >= 0.0;
      const bool all_negative = ab <= 0.0 && bc <= 0.0 && ca <= 0.0;
      if (!all_positive && !all_negative) continue;
      const double towards = glm::dot(d, normal);
      const double distance = towards != 0.0 ? plane / towards : -1.0;
      if (distance <= 0.0 || distance >= hits[r].t) continue;  // behind, or farther than a hit
      hits[r].t = distance;
      hits[r].seen_from_inside = double_sided || towards < 0.0;
    }
  }
  return hits;
}

// Directions spread evenly over the sphere (a Fibonacci lattice): deterministic, so the same
// scene always opens with the same view.
std::vector<glm::dvec3> sphere_directions(int count) {
  std::vector<glm::dvec3> directions;
  const double golden_angle = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double y = 1.0 - (2.0 * k + 1.0) / count;
    const double radius = std::sqrt(std::max(0.0, 1.0 - y * y));
    const double angle = golden_angle * k;
    directions.emplace_back(radius * std::cos(angle), y, radius * std::sin(angle));
  }
  return directions;
}

}  // namespace

double enclosure(const Scene& scene, glm::dvec3 point) {
  const std::vector<FirstHit> hits = first_hits(scene, point, sphere_directions(kEnclosureRays));
  const auto inside = std::count_if(hits.begin(), hits.end(), [](const FirstHit& hit) {
    return std::isfinite(hit.t) && hit.seen_from_inside;
  });
  return static_cast<double>(inside) / kEnclosureRays;
}

View camera_view(const Scene& scene, const Camera& camera) {
  const Bounds bounds = scene.bounds();
  View view;
  view.position = camera.position;
  view.forward = camera.forward;
  view.up = camera.up;
  view.yfov = camera.yfov;
  view.orthographic = camera.orthographic;
  view.ymag = camera.orthographic ? camera.ymag : 1.0;
  // The far plane must hold the whole scene seen from the camera; the near plane is as far
  // out as the camera allows, for depth precision.
  const double reach = glm::length(camera.position - bounds.center()) + bounds.diagonal();
  view.zfar = camera.zfar > 0.0 ? camera.zfar : reach;
  view.znear = camera.znear > 0.0 ? camera.znear : std::max(1e-6, reach * 1e-4);
  return view;
}

namespace {

// glTF's cameras look down -Z; along the longest horizontal axis, that way.
glm::dvec3 along_longest_horizontal(const Bounds& bounds) {
  const glm::dvec3 extent = bounds.max - bounds.min;
  return extent.x > extent.z ? glm::dvec3(-1.0, 0.0, 0.0) : glm::dvec3(0.0, 0.0, -1.0);
}

}  // namespace

std::optional<glm::dvec3> enclosed_point(const Scene& scene) {
  const Bounds bounds = scene.bounds();
  const glm::dvec3 quarter =
      0.25 * glm::dot(bounds.max - bounds.min, glm::abs(along_longest_horizontal(bounds))) *
      glm::abs(along_longest_horizontal(bounds));
  for (const glm::dvec3 point :
       {bounds.center(), bounds.center() + quarter, bounds.center() - quarter}) {
    if (enclosure(scene, point) >= kEnclosedFraction) return point;
  }
  return std::nullopt;
}

Camera interior_camera(const Scene& scene, glm::dvec3 inside) {
  const Bounds bounds = scene.bounds();
  Camera camera;
  camera.name = "inside";
  // Wider than the outside framing's: the room is all around, and the eye is close to it.
  camera.yfov = 1.0;
  camera.forward = along_longest_horizontal(bounds);
  camera.up = glm::dvec3(0.0, 1.0, 0.0);
  // Stepping back three quarters of the way keeps a clearance from what is behind.
  const double behind = first_hits(scene, inside, {-camera.forward}).front().t;
  const double to_bounds = glm::dot(bounds.max - inside, glm::abs(camera.forward));
  camera.position = inside - 0.75 * std::min(behind, to_bounds) * camera.forward;
  camera.znear = std::max(1e-6, 1e-4 * bounds.diagonal());
  return camera;
}

View initial_view(const Scene& scene, double aspect, std::size_t camera) {
  if (scene.cameras.empty()) {
    if (const std::optional<glm::dvec3> inside = enclosed_point(scene)) {
      return camera_view(scene, interior_camera(scene, *inside));
    }
    return camera_view(scene, frame_scene(scene.bounds(), aspect));
  }
  return camera_view(scene, scene.cameras.at(camera));
}

glm::mat4 view_projection(const View& view, double aspect, glm::dvec3 origin) {
  const glm::dvec3 eye = view.position - origin;
  const glm::dmat4 look = glm::lookAt(eye, eye + view.forward, view.up);
  const glm::dmat4 projection = view.orthographic
                                    ? glm::ortho(-view.ymag * aspect, view.ymag * aspect,
                                                 -view.ymag, view.ymag, view.znear, view.zfar)
                                    : glm::perspective(view.yfov, aspect, view.znear, view.zfar);
  return glm::mat4(projection * look);
}

}  // namespace rad
