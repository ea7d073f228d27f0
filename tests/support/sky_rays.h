#pragma once
// The sky's parallel passes' estimate (renderer/lights/sky.h) with exact visibility, for tests and
// bench_sky to hold the passes against: for each element asked for, the same K directions and the
// same three sample points as sky.cpp's, each point's ray towards the sky cast through the BVH
// (a pane passes its transmittance, as the passes let it). Front sides only.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/lights/sky.h"

namespace rad::test {

inline std::vector<double> ray_sky_fractions(const ElementMesh& mesh,
                                             const std::vector<std::uint32_t>& elements,
                                             int directions, std::uint64_t seed = 1) {
  const Bvh bvh(mesh);
  const double reach = ray_reach(mesh);
  const std::vector<glm::dvec3> w = gl::sky_directions(directions, seed);
  std::vector<glm::dvec3> filter;  // panes pass their transmittance, everything else nothing
  if (!mesh.transmittance.empty()) {
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      filter.push_back(mesh.transmissive(e) ? mesh.transmittance[e] : glm::dvec3(0.0));
    }
  }
  const std::array<glm::dvec3, 3> points = {
      {{2.0 / 3, 1.0 / 6, 1.0 / 6}, {1.0 / 6, 2.0 / 3, 1.0 / 6}, {1.0 / 6, 1.0 / 6, 2.0 / 3}}};
  std::vector<double> fraction;
  for (const std::uint32_t e : elements) {
    double seen = 0.0, weight = 0.0;
    for (const glm::dvec3& d : w) {
      const double cosine = glm::dot(mesh.normal[e], d);
      if (!(cosine > 0.0)) continue;
      weight += cosine;
      double visible = 0.0;
      for (const glm::dvec3& b : points) {
        const glm::dvec3 p =
            b.x * mesh.corner(e, 0) + b.y * mesh.corner(e, 1) + b.z * mesh.corner(e, 2);
        visible += filter.empty() ? !bvh.occluded(p, p + reach * d, e)
                                  : bvh.transmittance(p, p + reach * d, filter, e).x;
      }
      seen += cosine * visible / 3.0;
    }
    fraction.push_back(weight > 0.0 ? seen / weight : 0.0);
  }
  return fraction;
}

}  // namespace rad::test
