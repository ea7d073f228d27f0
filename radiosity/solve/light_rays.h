#pragma once
// lights.h's LightTransport on the CPU, by closed form per element instead of counted pixels.
// Each element is split into 4^levels congruent pieces; a piece adds
//   - under a point or spot light: intensity(towards its centroid) x its exact solid angle from
//     the light, if the segment from the light to its centroid is clear;
//   - under a directional light: illuminance x its area x cos(incidence), if the ray from its
//     centroid back towards the light leaves the scene unblocked.
// Solid angles add up, so an unshadowed element under a uniform point light receives exactly
// I x Omega(element), however small it is; the pieces only sample what varies across it (the
// spot's falloff, the range window, shadows). Visibility comes from shadow rays through a BVH:
// for a point light they cost about what rendering a depth cube of the same scene costs on
// llvmpipe (BENCHMARKS.md, "Direct light by closed form"), they need no GL context and no depth
// bias, and a shadow edge is as sharp as the pieces are, not a depth map's pixels. The side of an
// element turned to the light receives: its front, or the back of a two-sided element (fluxes
// are per side, element_mesh.h); any surface, front or back, blocks, except that glass
// (ElementMesh::transmittance) passes its transmittance on, from either side.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/lights.h"

namespace rad {

struct LightRayOptions {
  // Each element is split 4^levels ways for shadows and varying intensity: 2 gives 16 shadow
  // rays per element and light, so a shadow edge crossing an element is placed to about a
  // quarter of its width.
  int levels = 2;
  int threads = 0;  // 0: one per hardware thread
};

// The solid angle of triangle (a, b, c) seen from `eye` (Van Oosterom & Strackee 1983), in
// [0, 2 pi]; 0 when the eye lies in the triangle's plane.
double triangle_solid_angle(glm::dvec3 eye, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

class LightRays final : public LightTransport {
 public:
  // Throws InputError when levels is outside 0..5.
  explicit LightRays(const ElementMesh& mesh, const LightRayOptions& options = {});

  void add_point_flux(glm::dvec3 position, const Intensity& intensity,
                      std::vector<glm::dvec3>& flux) override;
  void add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                         std::vector<glm::dvec3>& flux) override;

  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  // For every element, on several threads, the side facing_side(element) (kNoBack: none) gets
  // the sum of piece_flux(element, the side's normal, piece corners, rays) over the pieces; each
  // side's sum is written by one thread only.
  template <typename FacingSide, typename PieceFlux>
  void add_over_pieces(FacingSide&& facing_side, PieceFlux&& piece_flux,
                       std::vector<glm::dvec3>& flux);
  // What of each channel the segment from -> to lets through to `receiver`: 1 or 0, or
  // through glass (ElementMesh::transmittance) the product of the panes' transmittances.
  glm::dvec3 visibility(glm::dvec3 from, glm::dvec3 to, std::uint32_t receiver) const;

  const ElementMesh& mesh_;
  Bvh bvh_;
  unsigned threads_ = 1;
  double reach_ = 0.0;  // longer than any segment inside the mesh's bounds
  // The pieces' corners as weights of an element's corners 1 and 2.
  std::vector<std::array<glm::dvec2, 3>> pieces_;
  std::uint64_t rays_cast_ = 0;
};

}  // namespace rad
