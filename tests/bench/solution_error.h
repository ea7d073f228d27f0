#pragma once
// How far a radiosity solution is from a reference, as the accuracy benchmark reports it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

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

// The smallest barycentric coordinate of p (in the element's plane) in element e: all are at
// least 0 inside it.
inline double worst_barycentric(const ElementMesh& mesh, std::uint32_t e, const glm::dvec3& p) {
  const glm::dvec3 a = mesh.corner(e, 0), u = mesh.corner(e, 1) - a, v = mesh.corner(e, 2) - a,
                   w = p - a;
  const double uu = glm::dot(u, u), uv = glm::dot(u, v), vv = glm::dot(v, v);
  const double wu = glm::dot(w, u), wv = glm::dot(w, v), det = uu * vv - uv * uv;
  const double s = (vv * wu - uv * wv) / det, q = (uu * wv - uv * wu) / det;
  return std::min({s, q, 1.0 - s - q});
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
      const double worst = worst_barycentric(coarse, c, p);
      if (worst > best) {
        best = worst;
        located[f] = c;
      }
    }
  }
  return located;
}

// The same for meshes of two files of one geometry (a room exported densely and the room
// itself), by place alone: the coarse element in whose triangle the fine centroid lies, among
// those in its plane that face its way. Throws where a fine element lies on none.
inline std::vector<std::uint32_t> locate_by_place(const ElementMesh& coarse,
                                                  const ElementMesh& fine) {
  // Coarse elements by the cells of a grid their bounding boxes reach.
  const double cell = std::max(coarse.max_edge, fine.max_edge);
  auto key = [&](glm::dvec3 p) {
    const glm::i64vec3 c(glm::floor(p / cell));
    return (std::uint64_t(c.x & 0x1fffff) << 42) | (std::uint64_t(c.y & 0x1fffff) << 21) |
           std::uint64_t(c.z & 0x1fffff);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t e = 0; e < coarse.element_count(); ++e) {
    glm::dvec3 low = coarse.corner(e, 0), high = low;
    for (int k = 1; k < 3; ++k) {
      low = glm::min(low, coarse.corner(e, k));
      high = glm::max(high, coarse.corner(e, k));
    }
    const glm::i64vec3 a(glm::floor(low / cell)), b(glm::floor(high / cell));
    for (auto x = a.x; x <= b.x; ++x) {
      for (auto y = a.y; y <= b.y; ++y) {
        for (auto z = a.z; z <= b.z; ++z) {
          cells[key((glm::dvec3(x, y, z) + 0.5) * cell)].push_back(e);
        }
      }
    }
  }
  std::vector<std::uint32_t> located(fine.element_count());
  for (std::size_t f = 0; f < fine.element_count(); ++f) {
    const glm::dvec3 p = fine.centroid[f];
    double best = -std::numeric_limits<double>::infinity();
    const auto found = cells.find(key(p));
    if (found != cells.end()) {
      for (std::uint32_t c : found->second) {
        const glm::dvec3 a = coarse.corner(c, 0);
        if (glm::dot(coarse.normal[c], fine.normal[f]) < 0.99 ||
            std::abs(glm::dot(p - a, coarse.normal[c])) > 1e-6 * cell) {
          continue;
        }
        const double worst = worst_barycentric(coarse, c, p);
        if (worst > best) {
          best = worst;
          located[f] = c;
        }
      }
    }
    if (best < -1e-6) {
      throw std::runtime_error("the fine mesh's element at (" + std::to_string(p.x) + ", " +
                               std::to_string(p.y) + ", " + std::to_string(p.z) +
                               ") lies on no element of the coarse one: are they one geometry?");
    }
  }
  return located;
}

// For each element of `mesh`, the element of `reference` with the same centroid: gathering
// patches and grouping elements reorder a mesh's elements, never change them (patch_gathering.h).
// Throws where `mesh` has an element `reference` lacks.
inline std::vector<std::uint32_t> match_elements(const ElementMesh& mesh,
                                                 const ElementMesh& reference) {
  auto bits = [](const glm::dvec3& c) {
    std::uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) h = (h ^ std::hash<double>{}(c[k])) * 1099511628211ull;
    return h;
  };
  std::unordered_multimap<std::uint64_t, std::uint32_t> by_centroid;
  for (std::uint32_t e = 0; e < reference.element_count(); ++e) {
    by_centroid.emplace(bits(reference.centroid[e]), e);
  }
  if (mesh.element_count() != reference.element_count()) {
    throw std::runtime_error("a solved mesh has other elements than the reference's");
  }
  std::vector<std::uint32_t> match(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto [first, last] = by_centroid.equal_range(bits(mesh.centroid[e]));
    const auto same = std::find_if(first, last, [&](const auto& entry) {
      return reference.centroid[entry.second] == mesh.centroid[e] &&
             reference.element_source_triangle[entry.second] == mesh.element_source_triangle[e];
    });
    if (same == last) throw std::runtime_error("a solved mesh's element is not the reference's");
    match[e] = same->second;
  }
  return match;
}

// Values per element of a mesh (element e is in_reference[e] of the reference), in the
// reference's order.
inline std::vector<glm::dvec3> reordered(const std::vector<glm::dvec3>& b,
                                         const std::vector<std::uint32_t>& in_reference) {
  std::vector<glm::dvec3> out(b.size());
  for (std::size_t e = 0; e < b.size(); ++e) out[in_reference[e]] = b[e];
  return out;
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
