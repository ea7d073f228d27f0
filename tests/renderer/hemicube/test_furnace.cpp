// The closed furnace per element (issue #12 item 4): a unit cube inside, reflectance 0.9 and
// emission 1 on every element, so B = 1 / (1 - 0.9) = 10 everywhere, at 3,072 and 12,288
// elements (faces of 16 x 16 and 32 x 32 quads). What makes it exact for the gathering form
// B_i = E_i + rho sum_j F_ij B_j is that every row of a closed scene sums to 1, the near field
// included: the rows are checked at both densities and N = 64, 128, 256, and the gathered
// furnace on every element. A shooting solver needs each column, sum_i A_i F_ij / A_j, to be 1
// too (reciprocity), which the hemicube's aliasing of small receivers breaks: bench_furnace
// measures that (BENCHMARKS.md, "The furnace per element"). Factors taken at the receivers
// (receiver_side.h) restore it: the last two tests shoot the furnace with them, one patch per
// element at 3,072 elements, and patches gathered from the elements, as a dense export meshes,
// at 3,072 and 12,288 through the progressive solver itself.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/form_factor_cache.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/direct_solver.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "tests/support/furnace_rows.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// The furnace with faces of cells x cells quads, one element per triangle: each its own patch, or
// gathered into patches about 1 / patch_cells of a face across.
rad::ElementMesh furnace(int cells, int patch_cells = 0) {
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {rad::test::add_material(scene, "furnace", dvec3(0.9))}, cells);
  rad::MeshingOptions meshing;
  meshing.max_edge = 1.5 / cells;  // above a cell's diagonal: no splits
  meshing.gather_patches = patch_cells > 0;
  meshing.patch_max_edge = patch_cells > 0 ? 1.5 / patch_cells : 0.0;
  // Emitters are never gathered: the walls are lit after meshing, as if switched on then.
  rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  for (auto& emission : mesh.emission) emission = dvec3(1.0);
  return mesh;
}

// The rows of `shooters`, in batches of the source's size.
std::vector<rad::FormFactorRow> rows_of(rad::FormFactorSource& source,
                                        const std::vector<std::uint32_t>& shooters) {
  std::vector<rad::FormFactorRow> rows(shooters.size());
  const std::size_t batch = std::max<std::size_t>(1, source.traits().preferred_batch);
  for (std::size_t first = 0; first < shooters.size(); first += batch) {
    const std::size_t count = std::min(batch, shooters.size() - first);
    source.compute_rows(std::span(shooters.data() + first, count),
                        std::span(rows.data() + first, count));
  }
  return rows;
}

TEST(Furnace, EveryRowSumsToOneAtAnyDensityAndResolution) {
  rad::test::shared_gl_context();
  for (const int cells : {16, 32}) {
    const rad::ElementMesh mesh = furnace(cells);
    ASSERT_EQ(mesh.element_count(), 12u * cells * cells);
    ASSERT_EQ(mesh.patch_count(), mesh.element_count());
    // 48 shooters spread over the faces: centres, edges and corners, where the near field
    // replaces most of the row.
    std::vector<std::uint32_t> shooters;
    for (std::uint32_t p = 0; p < mesh.patch_count(); p += mesh.patch_count() / 48) {
      shooters.push_back(p);
    }
    for (const int n : {64, 128, 256}) {
      rad::gl::HemicubeOptions options;
      options.resolution = n;
      options.random_rotation = true;
      rad::gl::HemicubeFormFactors source(mesh, options);
      const std::vector<rad::FormFactorRow> rows = rows_of(source, shooters);
      double worst = 0.0;
      for (const rad::FormFactorRow& row : rows) {
        worst = std::max(worst, std::abs(row.sum() - 1.0));
        EXPECT_EQ(row.blocked, 0.0);
      }
      // Measured: 8e-15 at worst (round-off).
      EXPECT_LT(worst, 1e-9) << mesh.element_count() << " elements, N = " << n;
    }
  }
}

TEST(Furnace, GatheredWithHemicubeRowsEveryElementIsTen) {
  // Every row of the 3,072-element furnace at N = 64, the coarsest hemicube against the
  // smallest elements of the targets; Gauss-Seidel gathers B = E + rho F B.
  rad::test::shared_gl_context();
  const rad::ElementMesh mesh = furnace(16);
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  rad::gl::HemicubeFormFactors source(mesh, options, 0);
  const rad::FormFactorMatrix matrix = rad::compute_form_factor_matrix(mesh, source);
  const rad::DirectSolution solution = rad::solve_direct(mesh, matrix, 1e-9);
  double worst = 0.0;
  for (const dvec3& b : solution.radiosity) worst = std::max(worst, std::abs(b.x / 10.0 - 1.0));
  // The target is 0.5%; measured 4e-9 (the solve's tolerance). The same rows shot
  // progressively put the worst element 2.0% off (bench_furnace).
  EXPECT_LT(worst, 1e-6);
}

TEST(Furnace, ShotWithReceiverSideFactorsEveryElementIsTen) {
  // The 3,072-element furnace, every row at N = 64, 128 and 256 through the hemicube and its near
  // field, then taken at the receivers as weak shots have them with weak_rows on (each patch
  // carries 1/3,072 of the light). Shot with the plain rows, the worst element is 2.0% off at
  // N = 64, 0.94% at 128 and 0.40% at 256 (bench_furnace); the 12,288-element furnace (0.20% at
  // N = 64, 515 s) is in BENCHMARKS.md, too long for a test.
  rad::test::shared_gl_context();
  const rad::ElementMesh mesh = furnace(16);
  std::vector<std::uint32_t> shooters(mesh.patch_count());
  for (std::uint32_t p = 0; p < shooters.size(); ++p) shooters[p] = p;
  rad::ReceiverSideOptions receiver_side;
  receiver_side.weak_rows = true;
  for (const int n : {64, 128, 256}) {
    rad::gl::HemicubeOptions options;
    options.resolution = n;
    options.random_rotation = true;
    rad::gl::HemicubeFormFactors source(mesh, options, 0, {}, receiver_side);
    std::vector<rad::FormFactorRow> rows(shooters.size());
    const std::size_t batch = std::max<std::size_t>(1, source.traits().preferred_batch);
    const std::vector<double> importance(batch, 1.0 / double(shooters.size()));
    for (std::size_t first = 0; first < shooters.size(); first += batch) {
      const std::size_t count = std::min(batch, shooters.size() - first);
      source.compute_rows(std::span(shooters.data() + first, count),
                          std::span(rows.data() + first, count),
                          std::span(importance.data(), count));
    }
    EXPECT_EQ(source.receiver_side().rows_with_rays(), 0u);
    for (const rad::FormFactorRow& row : rows) EXPECT_LE(row.sum(), 1.0 + 1e-12);
    // The target is 0.5%; measured 0.20% at N = 64 and 128, 0.18% at 256 (bench_furnace).
    EXPECT_LT(rad::test::worst_shot_furnace_error(mesh, rows), 5e-3) << "N = " << n;
  }
}

TEST(Furnace, GatheredPatchesShotWithReceiverSideFactorsEveryElementIsTen) {
  // The furnace at 3,072 and 12,288 elements gathered into 96 patches (a quarter of a face
  // across: 32 and 128 elements each) and, at 12,288, into 384, shot by the progressive solver
  // with the receivers' factors: weak rows on, and the rows of the first shots, whose overshoot
  // lifts them past rays_from, with shadow rays. Each element's column is then its own view of
  // the patches: the pieces near it area to area, the others by the point rule over their
  // outline. Before the receivers integrated the near patches' pieces themselves (a gathered
  // patch's near field takes its far elements in clusters, 2% off) the worst of the 3,072 was
  // 0.69% off, and patches of more than 64 elements kept the plain rows: 30% off at N = 64 and
  // 4.3% at 256 in 96 patches, 0.84% in 384. Measured now: 0.13% at 3,072 elements, 0.15% at
  // 12,288 in 96 patches, 0.14% in 384.
  rad::test::shared_gl_context();
  struct Case {
    int cells, patch_cells, resolution;
  };
  for (const Case c : {Case{16, 4, 64}, Case{16, 4, 128}, Case{16, 4, 256}, Case{32, 4, 64},
                       Case{32, 4, 256}, Case{32, 8, 128}}) {
    const rad::ElementMesh mesh = furnace(c.cells, c.patch_cells);
    ASSERT_EQ(mesh.element_count(), 12u * c.cells * c.cells);
    ASSERT_EQ(mesh.patch_count(), 6u * c.patch_cells * c.patch_cells);
    rad::gl::HemicubeOptions options;
    options.resolution = c.resolution;
    options.random_rotation = true;
    rad::ReceiverSideOptions receiver_side;
    receiver_side.weak_rows = true;
    rad::gl::HemicubeFormFactors form_factors(mesh, options, rad::FormFactorCache::kDefaultBudget,
                                              {}, receiver_side);
    rad::ProgressiveSolver solver(mesh, form_factors, true);
    rad::SolverOptions until;
    until.stop_unshot = 1e-5;
    ASSERT_EQ(solver.run(until), rad::StopReason::Converged);
    EXPECT_LE(form_factors.hemicubes_rendered(), mesh.patch_count()) << "rows cached";
    double worst = 0.0;
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      worst = std::max(worst, std::abs(solver.radiosity_with_ambient()[e].x / 10.0 - 1.0));
    }
    EXPECT_LT(worst, 5e-3) << mesh.element_count() << " elements in " << mesh.patch_count()
                           << " patches, N = " << c.resolution;
    const rad::EnergyLedger& ledger = solver.ledger();
    EXPECT_NEAR(ledger.shot.x, ledger.received.x + ledger.escaped.x, 1e-9 * ledger.shot.x);
  }
}

}  // namespace
