// The whole pipeline (meshing, GPU hemicube, progressive solver) against exact solutions: the
// furnace, the sphere interior, the parallel plates; the energy budget on the Cornell box.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "radiosity/form_factors/form_factor_cache.h"
#include "radiosity/form_factors/near_field.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_solve.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;
const std::filesystem::path kAssets = RADIOSITY_ASSETS_DIR;

rad::test::SolvedScene solve(const std::string& asset, double max_edge, double stop_unshot,
                             int resolution = 64, bool overshoot = true) {
  const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(
      rad::load_gltf(kAssets / asset), max_edge, resolution, stop_unshot, overshoot);
  EXPECT_EQ(solved.reason, rad::StopReason::Converged);
  return solved;
}

TEST(SolveGl, FurnaceGivesEmissionOverOneMinusReflectance) {
  // A closed cube, reflectance 0.9 and emission 1 everywhere: B = 1 / (1 - 0.9) = 10.
  for (bool overshoot : {true, false}) {
    const rad::test::SolvedScene furnace = solve("closed_cube.gltf", 0.3, 1e-4, 64, overshoot);
    for (std::size_t e = 0; e < furnace.mesh.element_count(); ++e) {
      ASSERT_NEAR(furnace.radiosity[e].x / 10.0, 1.0, 0.005) << "element " << e;
    }
  }
}

TEST(SolveGl, SphereInteriorMatchesItsClosedForm) {
  // Inside a sphere every point sees every area in proportion to its size (F = A_k / A), so with
  // uniform reflectance rho the mean radiosity M satisfies M = E A_cap / A + rho M, and every
  // wall element gets B = rho M. The mesh is a polyhedron of 10-degree facets, whose nearest
  // neighbours tilt towards each point more than a sphere's would, most of all in the thin
  // triangles around the poles: elements stay within 10% of the closed form (8% measured), each
  // band of latitude within 1.5%.
  const rad::test::SolvedScene sphere = solve("sphere_interior.gltf", 0.25, 1e-4, 64);
  double cap_area = 0.0, total_area = 0.0, cap_emission = 0.0;
  for (std::size_t e = 0; e < sphere.mesh.element_count(); ++e) {
    total_area += sphere.mesh.area[e];
    if (sphere.mesh.emission[e].x > 0.0) {
      cap_area += sphere.mesh.area[e];
      cap_emission = sphere.mesh.emission[e].x;
    }
  }
  const double rho = 0.5;
  const double wall_expected = rho * cap_emission * cap_area / total_area / (1.0 - rho);
  std::map<int, std::pair<double, double>> bands;  // polar angle / 20 degrees -> (sum B A, A)
  for (std::size_t e = 0; e < sphere.mesh.element_count(); ++e) {
    if (sphere.mesh.emission[e].x > 0.0) continue;
    EXPECT_NEAR(sphere.radiosity[e].x / wall_expected, 1.0, 0.10) << "element " << e;
    const dvec3 c = sphere.mesh.centroid[e];
    const int band =
        static_cast<int>(std::acos(c.y / glm::length(c)) * 180 / std::numbers::pi / 20);
    bands[band].first += sphere.mesh.area[e] * sphere.radiosity[e].x;
    bands[band].second += sphere.mesh.area[e];
  }
  EXPECT_GE(bands.size(), 7u);
  for (const auto& [band, sums] : bands) {
    EXPECT_NEAR(sums.first / sums.second / wall_expected, 1.0, 0.015) << "band " << band;
  }
}

TEST(SolveGl, ParallelSquaresReceiveTheirFormFactor) {
  // One bounce only (the emitter is black): the receiver's mean radiosity is
  // rho * E * F(emitter -> receiver) * A_e / A_r, with F from Howell C-11.
  const rad::test::SolvedScene plates = solve("parallel_squares.gltf", 0.1, 1e-9, 128);
  double received = 0.0, area = 0.0, emission = 0.0;
  for (std::size_t e = 0; e < plates.mesh.element_count(); ++e) {
    if (plates.mesh.emission[e].x > 0.0) {
      emission = plates.mesh.emission[e].x;
    } else {
      received += plates.mesh.area[e] * plates.radiosity[e].x;
      area += plates.mesh.area[e];
    }
  }
  const double expected = 0.5 * emission * rad::test::parallel_opposed_rectangles(1, 1, 1);
  EXPECT_NEAR(received / area / expected, 1.0, 0.004);
}

TEST(SolveGl, CornellBoxKeepsItsEnergyBudgetAndStaysFinite) {
  const rad::test::SolvedScene cornell = solve("cornell_box.gltf", 100.0, 1e-3);
  const rad::EnergyLedger& ledger = cornell.ledger;
  for (int c = 0; c < 3; ++c) {
    // Power shot = power received + power that left the scene, to round-off.
    EXPECT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * ledger.shot[c]);
    // The open front lets light out, so some must have escaped, and less came back than went.
    EXPECT_GT(ledger.escaped[c], 0.01 * ledger.shot[c]);
    EXPECT_LT(ledger.reflected[c], ledger.received[c]);
  }
  for (const dvec3& b : cornell.radiosity) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(b[c]));
      ASSERT_GE(b[c], 0.0);
    }
  }
}

TEST(SolveGl, CachedRowsGiveTheSameAnswerWithFewerHemicubes) {
  rad::test::shared_gl_context();
  const rad::Scene scene = rad::load_gltf(kAssets / "cornell_box.gltf");
  rad::MeshingOptions meshing;
  meshing.max_edge = 150.0;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  rad::gl::HemicubeOptions options;
  options.resolution = 32;
  rad::SolverOptions stop;
  stop.stop_unshot = 1e-3;

  rad::gl::Hemicube plain_hemicube(mesh, options);
  rad::NearFieldCorrection plain(mesh, plain_hemicube);
  rad::ProgressiveSolver uncached(mesh, plain, true);
  uncached.run(stop);

  rad::gl::Hemicube cached_hemicube(mesh, options);
  rad::NearFieldCorrection near_field(mesh, cached_hemicube);
  rad::FormFactorCache cache(near_field, mesh.patch_count());
  rad::ProgressiveSolver cached(mesh, cache, true);
  cached.run(stop);

  EXPECT_EQ(cached.shots(), uncached.shots());
  EXPECT_EQ(cached.radiosity(), uncached.radiosity()) << "bit for bit";
  EXPECT_EQ(cached_hemicube.rows_computed() + cache.rows_reused(), cached.shots());
  EXPECT_LE(cached_hemicube.rows_computed(), mesh.element_count());
  EXPECT_LT(2 * cached_hemicube.rows_computed(), plain_hemicube.rows_computed());
}

TEST(SolveGl, PatchesShootAndElementsReceiveInAFurnace) {
  // Two-level: 24 patches shoot into 384 elements. The furnace's answer (B = 10 everywhere)
  // holds for any patch layout, and the energy budget still closes.
  const rad::test::SolvedScene furnace = rad::test::solve_with_hemicube(
      rad::load_gltf(kAssets / "closed_cube.gltf"), 0.25, 64, 1e-4, true, 0, 1.0);
  ASSERT_EQ(furnace.reason, rad::StopReason::Converged);
  EXPECT_EQ(furnace.mesh.patch_count(), 24u);
  EXPECT_EQ(furnace.mesh.element_count(), 384u);
  EXPECT_LE(furnace.hemicubes, furnace.mesh.patch_count()) << "one hemicube per patch at most";
  for (std::size_t e = 0; e < furnace.mesh.element_count(); ++e) {
    ASSERT_NEAR(furnace.radiosity[e].x / 10.0, 1.0, 0.005) << "element " << e;
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(furnace.ledger.shot[c], furnace.ledger.received[c] + furnace.ledger.escaped[c],
                1e-9 * furnace.ledger.shot[c]);
  }
}

TEST(SolveGl, GatheredPatchesKeepTheFurnaceForAFractionOfTheHemicubes) {
  // A unit furnace whose faces are 16 x 16 grids of quads, as a dense export has them: 3,072
  // triangles below the element size, gathered into patches (radiosity/mesh/patch_gathering.h)
  // that shoot from one hemicube each. The energy budget closes, and B = 10 holds on average;
  // single elements scatter by the hemicube's aliasing of receivers this small (a few pixels
  // each), which the random rotation spreads over the shots: 2.5% at worst measured.
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {rad::test::add_material(scene, "furnace", dvec3(0.9))}, 16);
  rad::MeshingOptions meshing;
  meshing.max_edge = 0.1;
  meshing.patch_edge_ratio = 2.0;
  // Emitters are never gathered: the walls are lit after meshing, as if switched on then.
  rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  for (auto& emission : mesh.emission) emission = dvec3(1.0);
  ASSERT_EQ(mesh.element_count(), scene.triangle_count());
  ASSERT_EQ(mesh.patch_count(), 6u * 64u) << "2 x 2 cells (0.18 across) a patch";
  rad::test::shared_gl_context();
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  options.random_rotation = true;
  rad::gl::HemicubeFormFactors form_factors(mesh, options);
  rad::ProgressiveSolver solver(mesh, form_factors, true);
  rad::SolverOptions until;
  until.stop_unshot = 1e-3;
  ASSERT_EQ(solver.run(until), rad::StopReason::Converged);
  EXPECT_LE(form_factors.hemicubes_rendered(), mesh.patch_count());
  double worst = 0.0, mean = 0.0, area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const double b = solver.radiosity_with_ambient()[e].x;
    worst = std::max(worst, std::abs(b / 10.0 - 1.0));
    mean += mesh.area[e] * b;
    area += mesh.area[e];
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  EXPECT_NEAR(mean / area / 10.0, 1.0, 0.002);
  EXPECT_LT(worst, 0.04);
  const rad::EnergyLedger& ledger = solver.ledger();
  EXPECT_NEAR(ledger.shot.x, ledger.received.x + ledger.escaped.x, 1e-9 * ledger.shot.x);
}

TEST(SolveGl, PatchesGiveTheSingleLevelPictureForAFractionOfTheHemicubes) {
  // The Cornell box at 80 mm elements, shot from 160 mm patches: over three times fewer
  // hemicubes, and B within 3% (area-weighted L2) of the single-level solve on the same
  // elements (1.1% measured; a patch shoots its mean unshot radiosity from its centre).
  const rad::Scene scene = rad::load_gltf(kAssets / "cornell_box.gltf");
  const auto single = rad::test::solve_with_hemicube(scene, 80.0, 64, 1e-3);
  const auto patches = rad::test::solve_with_hemicube(scene, 80.0, 64, 1e-3, true, 0, 160.0);
  ASSERT_EQ(patches.reason, rad::StopReason::Converged);
  ASSERT_EQ(patches.mesh.element_count(), single.mesh.element_count());
  EXPECT_LT(3 * patches.hemicubes, single.hemicubes);
  double difference = 0.0, total = 0.0;
  for (std::size_t e = 0; e < single.mesh.element_count(); ++e) {
    const double d = glm::length(patches.radiosity[e] - single.radiosity[e]);
    const double b = glm::length(single.radiosity[e]);
    difference += single.mesh.area[e] * d * d;
    total += single.mesh.area[e] * b * b;
  }
  EXPECT_LT(std::sqrt(difference / total), 0.03);
}

TEST(SolveGl, AdaptiveResolutionKeepsTheFurnace) {
  // Thresholds so high that every shot renders at N/4 = 32: each row still sums to 1 in a closed
  // box, so nothing escapes. B = E / (1 - rho) holds to the reciprocity of 32-pixel hemicubes
  // (shooting needs F_ij A_i = F_ji A_j): within 1%, 0.64% measured (0.14% at N = 64).
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  options.adaptive_resolution = true;
  options.half_resolution_below = 1.0;
  options.quarter_resolution_below = 0.5;
  const rad::test::SolvedScene furnace = rad::test::solve_with_hemicube(
      rad::load_gltf(kAssets / "closed_cube.gltf"), 0.3, options, 1e-4);
  ASSERT_EQ(furnace.reason, rad::StopReason::Converged);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LE(furnace.ledger.escaped[c], 1e-9 * furnace.ledger.shot[c]);
  }
  for (std::size_t e = 0; e < furnace.mesh.element_count(); ++e) {
    ASSERT_NEAR(furnace.radiosity[e].x / 10.0, 1.0, 0.01) << "element " << e;
  }
}

TEST(SolveGl, AdaptiveResolutionStaysCloseToTheFixedAnswer) {
  // The Cornell box at the bake's resolution, with and without per-shot resolution: the
  // area-weighted relative L2 difference of B (4.8e-4 measured; the fixed answer's own error
  // against the exact one is about 3e-3), and the energy budget.
  const rad::Scene scene = rad::load_gltf(kAssets / "cornell_box.gltf");
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  const rad::test::SolvedScene fixed = rad::test::solve_with_hemicube(scene, 100.0, options, 1e-3);
  options.adaptive_resolution = true;
  const rad::test::SolvedScene adaptive =
      rad::test::solve_with_hemicube(scene, 100.0, options, 1e-3);
  ASSERT_EQ(fixed.reason, rad::StopReason::Converged);
  ASSERT_EQ(adaptive.reason, rad::StopReason::Converged);
  double difference = 0.0, norm = 0.0;
  for (std::size_t e = 0; e < fixed.mesh.element_count(); ++e) {
    const dvec3 d = adaptive.radiosity[e] - fixed.radiosity[e];
    difference += fixed.mesh.area[e] * glm::dot(d, d);
    norm += fixed.mesh.area[e] * glm::dot(fixed.radiosity[e], fixed.radiosity[e]);
  }
  const double relative_l2 = std::sqrt(difference / norm);
  std::printf("adaptive vs fixed resolution: relative L2 %.3g\n", relative_l2);
  EXPECT_LT(relative_l2, 0.002);
  const rad::EnergyLedger& ledger = adaptive.ledger;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * ledger.shot[c]);
  }
}

// A lumpy ball of small triangles (`ball_rings`, scene_builder.h) on a plate of `plate_cells` x
// `plate_cells` quads, under a uniform sky S = 1, meshed and shot as the bake does (patches twice
// the elements, the small triangles gathered; random rotation, the near field), at hemicube
// resolution N. Every element's irradiance is a mean over its hemisphere of the sky and of
// other elements' radiosity, so B <= rho max(S, max B) and hence B <= rho S: 0.7 on the ball,
// exactly, whatever the mesh. Returns how far past that the elements come.
struct OverTheSky {
  double worst = 0.0;         // of B / (rho S)
  glm::dvec3 brightest{0.0};  // the worst element's centre
  int over = 0;               // elements above 1.02
  std::size_t elements = 0, patches = 0;
};
OverTheSky over_the_sky(int plate_cells, int ball_rings, int resolution, bool group_elements) {
  rad::Scene scene;
  const auto plate = rad::test::add_material(scene, "plate", dvec3(0.4));
  const auto clay = rad::test::add_material(scene, "clay", dvec3(0.7));
  rad::test::add_grid_quad(scene, {-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}, plate,
                           plate_cells);
  rad::test::add_lumpy_ball(scene, ball_rings, dvec3(0.0, 0.0, 1.2), clay);
  rad::MeshingOptions meshing;
  meshing.patch_edge_ratio = 2.0;
  meshing.group_elements = group_elements;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  EXPECT_EQ(mesh.grouped(), group_elements);
  rad::gl::HemicubeOptions options;
  options.resolution = resolution;
  options.random_rotation = true;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  rad::ProgressiveSolver solver(mesh, rows, true,
                                rad::gl::direct_irradiance(mesh, {}, dvec3(1.0), rows));
  rad::SolverOptions stop;
  stop.stop_unshot = 1e-2;
  EXPECT_EQ(solver.run(stop), rad::StopReason::Converged);
  OverTheSky result;
  result.elements = mesh.element_count();
  result.patches = mesh.patch_count();
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    const double over = solver.radiosity()[e].x / mesh.reflectance[e].x;
    if (over > result.worst) result.worst = over, result.brightest = mesh.centroid[e];
    result.over += over > 1.02;
  }
  return result;
}

TEST(SolveGl, UnderASkyNoElementOutshinesItsReflectanceTimesTheSky) {
  // A ball of 25,280 triangles on a plate of two, N = 128. The near field gives a plate patch
  // beside the ball the exact factors of the ball's near elements; what that takes from or adds
  // to the patch's hemisphere went to its few far receivers alone, not to the sky, as patches of
  // a few elements did again in the solver's split: the worst element was at 5.6 rho S (2.7 with
  // the near field mended alone, 4.3 with the split alone); then 1.02, and 1.005 with the
  // element groups.
  rad::test::shared_gl_context();
  const OverTheSky sky = over_the_sky(1, 80, 128, true);
  ASSERT_LT(sky.patches, sky.elements / 4);
  RecordProperty("worst_over_rho_s", std::to_string(sky.worst));
  // The hemicube's aliasing on elements a few pixels wide leaves some over the bound.
  EXPECT_LT(sky.worst, 1.1) << "at " << sky.brightest.x << ", " << sky.brightest.y << ", "
                            << sky.brightest.z;
  EXPECT_GT(sky.worst, 0.5) << "the ball's top sees nearly the whole sky";
}

TEST(SolveGl, ElementGroupsKeepReceiversFarBelowAPixelWithinTheBound) {
  // 28,800 plate triangles of 1/15 and a ball of 6,240, elements of about 0.7 (the default): each
  // triangle alone is a receiver of a few hemicube pixels from most shooters, and its pixel
  // count scatters it past the bound. Grouped, the receivers are about the element size.
  // Measured: alone, worst 1.052 and 487 elements over 1.02; grouped, 1.015 and none.
  rad::test::shared_gl_context();
  const OverTheSky separate = over_the_sky(120, 40, 64, false);
  const OverTheSky grouped = over_the_sky(120, 40, 64, true);
  RecordProperty("worst_separate", std::to_string(separate.worst));
  RecordProperty("worst_grouped", std::to_string(grouped.worst));
  EXPECT_GT(separate.over, 100);
  EXPECT_LE(grouped.over, 5);
  EXPECT_LT(grouped.worst, 1.03);
}

}  // namespace
