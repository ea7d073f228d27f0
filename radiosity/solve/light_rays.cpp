#include "radiosity/solve/light_rays.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/common/thread_shares.h"

namespace rad {

namespace {

// Elements are dealt to the threads in blocks of this many, in turn, so that a shadowed corner
// of the scene (cheap) or a lit one (dear) spreads over all of them.
constexpr std::uint32_t kBlock = 256;

// The corners of the 4^levels pieces of the unit triangle by midpoint subdivision, as weights
// of corners 1 and 2. Every piece has a quarter of its parent's area.
std::vector<std::array<glm::dvec2, 3>> pieces_of(int levels) {
  std::vector<std::array<glm::dvec2, 3>> pieces = {
      {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1)}};
  for (int level = 0; level < levels; ++level) {
    std::vector<std::array<glm::dvec2, 3>> finer;
    finer.reserve(4 * pieces.size());
    for (const auto& [a, b, c] : pieces) {
      const glm::dvec2 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
      finer.push_back({a, ab, ca});
      finer.push_back({ab, b, bc});
      finer.push_back({ca, bc, c});
      finer.push_back({ab, bc, ca});
    }
    pieces = std::move(finer);
  }
  return pieces;
}

}  // namespace

double triangle_solid_angle(glm::dvec3 eye, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 ra = a - eye, rb = b - eye, rc = c - eye;
  const double la = glm::length(ra), lb = glm::length(rb), lc = glm::length(rc);
  // The triple product from the edges, not the three long vectors: for a small, distant
  // triangle they are nearly parallel and their own triple product would cancel to noise.
  const double triple = std::abs(glm::dot(ra, glm::cross(b - a, c - a)));
  const double denominator =
      la * lb * lc + glm::dot(ra, rb) * lc + glm::dot(ra, rc) * lb + glm::dot(rb, rc) * la;
  return 2.0 * std::atan2(triple, denominator);
}

LightRays::LightRays(const ElementMesh& mesh, const LightRayOptions& options)
    : mesh_(mesh), bvh_(mesh) {
  if (options.levels < 0 || options.levels > 5) {
    throw InputError("light ray levels " + std::to_string(options.levels) +
                     " is outside 0..5 (4^levels shadow rays per element)");
  }
  pieces_ = pieces_of(options.levels);
  threads_ = thread_count(options.threads);
  reach_ = ray_reach(mesh);
}

glm::dvec3 LightRays::visibility(glm::dvec3 from, glm::dvec3 to, std::uint32_t receiver) const {
  // Without glass a ray is clear or blocked, and the first blocker ends it.
  if (mesh_.transmittance.empty()) return glm::dvec3(bvh_.occluded(from, to, receiver) ? 0.0 : 1.0);
  return bvh_.transmittance(from, to, mesh_.transmittance, receiver);
}

template <typename FacingSide, typename PieceFlux>
void LightRays::add_over_pieces(FacingSide&& facing_side, PieceFlux&& piece_flux,
                                std::vector<glm::dvec3>& flux) {
  const auto count = static_cast<std::uint32_t>(mesh_.element_count());
  const unsigned threads = std::clamp<unsigned>(count / kBlock, 1u, threads_);
  std::atomic<std::uint64_t> rays{0};
  auto add_share = [&](unsigned share) {
    std::uint64_t cast = 0;
    for (std::uint32_t first = share * kBlock; first < count; first += threads * kBlock) {
      for (std::uint32_t e = first; e < std::min(count, first + kBlock); ++e) {
        const std::uint32_t side = facing_side(e);
        if (side == ElementMesh::kNoBack) continue;
        const glm::dvec3 normal = mesh_.side_normal(side);
        const glm::dvec3 origin = mesh_.corner(e, 0);
        const glm::dvec3 edge1 = mesh_.corner(e, 1) - origin, edge2 = mesh_.corner(e, 2) - origin;
        auto at = [&](glm::dvec2 w) { return origin + w.x * edge1 + w.y * edge2; };
        glm::dvec3 sum(0.0);
        for (const auto& [a, b, c] : pieces_) {
          sum += piece_flux(e, normal, at(a), at(b), at(c), cast);
        }
        flux[side] += sum;
      }
    }
    rays += cast;
  };
  run_shares(threads, add_share);
  rays_cast_ += rays;
}

void LightRays::add_point_flux(glm::dvec3 position, const Intensity& intensity,
                               std::vector<glm::dvec3>& flux) {
  add_over_pieces(
      // A plane triangle turns one side to the light, all of it: its front, or its back.
      [&](std::uint32_t e) {
        const double height = glm::dot(mesh_.normal[e], position - mesh_.corner(e, 0));
        return height > 0.0 ? e : height < 0.0 ? mesh_.side_of(e, true) : ElementMesh::kNoBack;
      },
      [&](std::uint32_t e, glm::dvec3, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
          std::uint64_t& rays) -> glm::dvec3 {
        const glm::dvec3 centre = (a + b + c) / 3.0;
        const glm::dvec3 to_centre = centre - position;
        const double distance = glm::length(to_centre);
        const glm::dvec3 power = intensity(to_centre / distance, distance);
        if (power == glm::dvec3(0.0)) return power;  // outside a spot's cone, beyond the range
        ++rays;
        const glm::dvec3 passed = visibility(position, centre, e);
        if (passed == glm::dvec3(0.0)) return passed;
        return passed * power * triangle_solid_angle(position, a, b, c);
      },
      flux);
}

void LightRays::add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                                  std::vector<glm::dvec3>& flux) {
  const glm::dvec3 forward = glm::normalize(direction);
  const double share = 1.0 / static_cast<double>(pieces_.size());  // the pieces are congruent
  add_over_pieces(
      [&](std::uint32_t e) {
        const double cos_incidence = -glm::dot(mesh_.normal[e], forward);
        return cos_incidence > 0.0   ? e
               : cos_incidence < 0.0 ? mesh_.side_of(e, true)
                                     : ElementMesh::kNoBack;
      },
      [&](std::uint32_t e, glm::dvec3 normal, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
          std::uint64_t& rays) -> glm::dvec3 {
        const double cos_incidence = -glm::dot(normal, forward);
        const glm::dvec3 centre = (a + b + c) / 3.0;
        ++rays;
        const glm::dvec3 passed = visibility(centre, centre - reach_ * forward, e);
        if (passed == glm::dvec3(0.0)) return passed;
        return passed * illuminance * (share * mesh_.area[e] * cos_incidence);
      },
      flux);
}

}  // namespace rad
