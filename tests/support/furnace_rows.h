#pragma once
// What a shooting solver converges to on a closed furnace (rho 0.9, E 1, each patch one element)
// with given rows: B_j = E + rho sum_i A_i F_ij B_i / A_j, by iteration. Returns the worst
// element's relative error against the exact B = E / (1 - rho) = 10.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad::test {

inline double worst_shot_furnace_error(const ElementMesh& mesh,
                                       const std::vector<FormFactorRow>& rows) {
  std::vector<double> b(mesh.element_count(), 1.0);
  for (int sweep = 0; sweep < 300; ++sweep) {
    std::vector<double> gathered(mesh.element_count(), 0.0);
    for (std::uint32_t i = 0; i < rows.size(); ++i) {
      for (std::size_t k = 0; k < rows[i].receivers.size(); ++k) {
        gathered[rows[i].receivers[k]] += mesh.area[i] * rows[i].factors[k] * b[i];
      }
    }
    for (std::size_t j = 0; j < b.size(); ++j) b[j] = 1.0 + 0.9 * gathered[j] / mesh.area[j];
  }
  double worst = 0.0;
  for (const double value : b) worst = std::max(worst, std::abs(value / 10.0 - 1.0));
  return worst;
}

}  // namespace rad::test
