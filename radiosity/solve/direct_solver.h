#pragma once
// The radiosity equation solved outright, B = E + rho F B, for references: every element's
// form-factor row computed once (the full matrix, sparse), then Gauss-Seidel sweeps until the
// residual is below a tolerance. Memory grows with the number of element pairs that see each
// other, so this is for the benchmarks and tests on meshes of a few thousand elements, not for
// the program's solves (progressive_solver.h never holds the matrix).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

// Row i holds F(i -> j): what element i sees, which is also what i gathers from.
struct FormFactorMatrix {
  std::vector<FormFactorRow> rows;
  std::size_t nonzeros() const;
};

// Asks `source` for every patch's row (every element's, in a single-level mesh), in batches of its
// preferred size. `progress` (may be empty) is told how many rows are done.
FormFactorMatrix compute_form_factor_matrix(
    const ElementMesh& mesh, FormFactorSource& source,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

// A matrix kept on disk between benchmark runs: a small binary file tagged with `key` (say, the
// scene, the mesh and the settings that made it). load returns false, leaving `matrix` alone,
// when the file is missing, damaged, or was made for another key or element count.
void save_form_factor_matrix(const std::filesystem::path& path, std::uint64_t key,
                             const FormFactorMatrix& matrix);
bool load_form_factor_matrix(const std::filesystem::path& path, std::uint64_t key,
                             std::size_t element_count, FormFactorMatrix& matrix);

struct DirectSolution {
  std::vector<glm::dvec3> radiosity;
  int sweeps = 0;
  // max over elements and channels of |E + rho F B - B|, relative to the largest radiosity.
  double residual = 0.0;
};

// Gauss-Seidel from B = E, on a single-level mesh (rows per element), until the relative residual
// is at most `tolerance` (or `max_sweeps`). Converges for reflectances below 1: each sweep shrinks
// the error by about max(rho).
DirectSolution solve_direct(const ElementMesh& mesh, const FormFactorMatrix& matrix,
                            double tolerance = 1e-10, int max_sweeps = 100000);

}  // namespace rad
