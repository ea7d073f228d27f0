#pragma once
// The yardstick for a solve on a given mesh: the same mesh solved outright with exact CPU form
// factors (reference_form_factors.h, direct_solver.h), and the area-weighted relative L2 error
// of any radiosity against it. For meshes of a few hundred elements: the exact rows cost
// about n^2 pair integrals.

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/direct_solver.h"
#include "radiosity/solve/progressive_solver.h"

namespace rad::test {

// B = E + rho F B with exact form factors, to a relative residual of `tolerance`.
inline std::vector<glm::dvec3> reference_radiosity(const ElementMesh& mesh,
                                                   const ReferenceOptions& options = {},
                                                   double tolerance = 1e-10) {
  ReferenceFormFactors exact(mesh, options);
  return solve_direct(mesh, compute_form_factor_matrix(mesh, exact), tolerance).radiosity;
}

// sqrt(sum A |B - B_ref|^2 / sum A |B_ref|^2) over the elements (all three channels); an
// element's weight is its area, so the number reads as an error in the scene's light, not in
// the count of elements. 0 when both are dark everywhere.
inline double relative_l2_error(const ElementMesh& mesh, const std::vector<glm::dvec3>& radiosity,
                                const std::vector<glm::dvec3>& reference) {
  double error = 0.0, norm = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const glm::dvec3 difference = radiosity[e] - reference[e];
    error += mesh.area[e] * glm::dot(difference, difference);
    norm += mesh.area[e] * glm::dot(reference[e], reference[e]);
  }
  return norm > 0.0 ? std::sqrt(error / norm) : (error > 0.0 ? INFINITY : 0.0);
}

// How far the ledger is from balancing, relative to the power shot: every shot's power either
// reaches a receiver or escapes (shot = received + escaped), and what was emitted or reflected
// was shot or is still unshot (emitted + reflected = shot + unshot). The larger of the two, over
// the channels.
inline double ledger_imbalance(const ElementMesh& mesh, const EnergyLedger& ledger,
                               const std::vector<glm::dvec3>& unshot) {
  glm::dvec3 unshot_power(0.0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) unshot_power += mesh.area[e] * unshot[e];
  double worst = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double scale = std::abs(ledger.shot[c]) + std::abs(unshot_power[c]);
    if (!(scale > 0.0)) continue;
    const double delivered = std::abs(ledger.shot[c] - ledger.received[c] - ledger.escaped[c]);
    const double budget =
        std::abs(ledger.emitted[c] + ledger.reflected[c] - ledger.shot[c] - unshot_power[c]);
    worst = std::max({worst, delivered / scale, budget / scale});
  }
  return worst;
}

}  // namespace rad::test
