#pragma once
// How far a radiosity solution is from a reference, as the accuracy benchmark reports it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"

namespace rad::bench {

struct SolutionError {
  // sqrt(sum A |B - B_ref|^2 / sum A |B_ref|^2), |.| the RGB vector's length: the measure.
  double relative_l2 = 0.0;
  // The same error against the reflected radiosity, sum A |B_ref - E|^2: a stricter measure,
  // since in B's own norm a bright light's radiosity (exact in every solver) dominates the sum
  // and hides the error in the light the scene reflects (about 10x on the Cornell box).
  double reflected_l2 = 0.0;
  // max |B - B_ref| / |B_ref| over the elements with |B_ref| above 1e-6 of the largest.
  double max_relative = 0.0;
  // Per element, |B - B_ref| / |B_ref - E|, the error of the light it reflects, over the
  // elements that reflect more than 1e-6 of the most: its 99th percentile and its largest. These
  // say how clean the picture is, where the L2 norms average the worst elements away.
  double reflected_p99 = 0.0;
  double reflected_max = 0.0;
};

// Both solutions on the same mesh.
inline SolutionError solution_error(const ElementMesh& mesh, const std::vector<glm::dvec3>& b,
                                    const std::vector<glm::dvec3>& reference) {
  double largest = 0.0, largest_reflected = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    largest = std::max(largest, glm::length(reference[e]));
    largest_reflected = std::max(largest_reflected, glm::length(reference[e] - mesh.emission[e]));
  }
  std::vector<double> reflected_errors;
  double difference = 0.0, total = 0.0, total_reflected = 0.0;
  SolutionError error;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const double d = glm::length(b[e] - reference[e]);
    const double r = glm::length(reference[e]);
    const double reflected = glm::length(reference[e] - mesh.emission[e]);
    difference += mesh.area[e] * d * d;
    total += mesh.area[e] * r * r;
    total_reflected += mesh.area[e] * reflected * reflected;
    if (r > 1e-6 * largest) error.max_relative = std::max(error.max_relative, d / r);
    if (reflected > 1e-6 * largest_reflected) reflected_errors.push_back(d / reflected);
  }
  if (!reflected_errors.empty()) {
    const auto p99 = reflected_errors.begin() +
                     static_cast<std::ptrdiff_t>(0.99 * double(reflected_errors.size() - 1));
    std::nth_element(reflected_errors.begin(), p99, reflected_errors.end());
    error.reflected_p99 = *p99;
    error.reflected_max = *std::max_element(reflected_errors.begin(), reflected_errors.end());
  }
  error.relative_l2 = total > 0.0 ? std::sqrt(difference / total) : 0.0;
  error.reflected_l2 = total_reflected > 0.0 ? std::sqrt(difference / total_reflected) : 0.0;
  return error;
}

// For every element of `fine`, the element of `coarse` that contains its centroid. Both meshes
// must come from the same scene (longest-edge bisection of the same triangles), so the search
// only looks among the coarse elements of the same scene triangle.
inline std::vector<std::uint32_t> locate_in_coarse_mesh(const ElementMesh& coarse,
                                                        const ElementMesh& fine) {
  std::vector<std::vector<std::uint32_t>> by_triangle;
  for (std::uint32_t e = 0; e < coarse.element_count(); ++e) {
    const std::uint32_t t = coarse.element_source_triangle[e];
    if (t >= by_triangle.size()) by_triangle.resize(t + 1);
    by_triangle[t].push_back(e);
  }
  std::vector<std::uint32_t> located(fine.element_count());
  for (std::size_t f = 0; f < fine.element_count(); ++f) {
    const glm::dvec3 p = fine.centroid[f];
    const std::uint32_t t = fine.element_source_triangle[f];
    // The coarse element whose worst barycentric coordinate at p is largest: inside has all >= 0.
    double best = -std::numeric_limits<double>::infinity();
    for (std::uint32_t c : by_triangle.at(t)) {
      const glm::dvec3 a = coarse.corner(c, 0), u = coarse.corner(c, 1) - a,
                       v = coarse.corner(c, 2) - a, w = p - a;
      const double uu = glm::dot(u, u), uv = glm::dot(u, v), vv = glm::dot(v, v);
      const double wu = glm::dot(w, u), wv = glm::dot(w, v), det = uu * vv - uv * uv;
      const double s = (vv * wu - uv * wv) / det, q = (uu * wv - uv * wu) / det;
      const double worst = std::min({s, q, 1.0 - s - q});
      if (worst > best) {
        best = worst;
        located[f] = c;
      }
    }
  }
  return located;
}

// A coarse solution (constant per element) against a fine reference, over the fine mesh.
inline SolutionError discretisation_error(const std::vector<glm::dvec3>& b_coarse,
                                          const ElementMesh& fine,
                                          const std::vector<glm::dvec3>& b_fine,
                                          const std::vector<std::uint32_t>& located) {
  std::vector<glm::dvec3> sampled(fine.element_count());
  for (std::size_t f = 0; f < fine.element_count(); ++f) sampled[f] = b_coarse[located[f]];
  return solution_error(fine, sampled, b_fine);
}

}  // namespace rad::bench
