// Light through glass (KHR_materials_transmission, thin-walled): an open box under the sky with
// a glass lid, against the parallel-plate form factor; a furnace with a clear pane inside,
// against E / (1 - rho); and the ledger's balance with what the panes pass on.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/lights.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/sky.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_solve.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// A thin-walled glass material: transmission t, base colour `colour`.
std::uint32_t add_glass(rad::Scene& scene, double t, dvec3 colour = dvec3(1.0)) {
  const std::uint32_t glass = rad::test::add_material(scene, "glass", colour);
  scene.materials[glass].transmission = t;
  return glass;
}

// The unit box of rad::test::open_box (black walls, a floor of reflectance 0.5), its lid of
// a glass lid of transmission `lid` facing in (none where lid < 0).
rad::Scene box_under_the_sky(double lid) {
  if (lid < 0.0) return rad::test::open_box();
  rad::Scene scene;
  const auto black = rad::test::add_material(scene, "black", dvec3(0.0));
  const auto floor = rad::test::add_material(scene, "floor", dvec3(0.5));
  const auto glass = add_glass(scene, lid);
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {black, black, black, black, floor, glass});
  return scene;
}

struct Lit {
  dvec3 floor_mean{0.0};  // the floor's mean radiosity
  rad::EnergyLedger ledger;
};

// How the sky's direct light is found: from the patches' hemicube rows, or by the parallel
// passes' depth maps of the opaque elements and of the panes (renderer/lights/sky.h), which a
// mesh of many patches gets. The passes' quadrature over the default 256 directions puts the
// open box's floor -0.89% off rho S F (test_lights.cpp,
// Sky.FloorOfAnOpenBoxSeesTheSkyThroughItsOpening), inside these tests' 3%.
enum class SkyMethod { Rows, Passes };

// Solves the box under a uniform sky of radiosity 1.
Lit solve_under_the_sky(const rad::Scene& scene, SkyMethod method = SkyMethod::Rows,
                        double max_edge = 0.2) {
  rad::test::shared_gl_context();
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  std::vector<dvec3> irradiance(mesh.element_count(), dvec3(0.0));
  if (method == SkyMethod::Rows) {
    rad::add_sky_irradiance(mesh, dvec3(1.0), rows, irradiance);
  } else {
    irradiance = rad::gl::sky_irradiance(mesh, dvec3(1.0));
  }
  rad::ProgressiveSolver solver(mesh, rows, true, irradiance);
  rad::SolverOptions until;
  until.stop_unshot = 1e-6;
  EXPECT_EQ(solver.run(until), rad::StopReason::Converged);
  Lit lit;
  dvec3 power(0.0);
  double area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 1) continue;
    power += mesh.area[e] * solver.radiosity()[e];
    area += mesh.area[e];
  }
  lit.floor_mean = power / area;
  lit.ledger = solver.ledger();
  return lit;
}

void expect_balanced(const rad::EnergyLedger& ledger) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(ledger.shot[c], ledger.received[c] - ledger.transmitted[c] + ledger.escaped[c],
                1e-9 * ledger.shot[c])
        << "channel " << c;
  }
}

TEST(Glass, AClearLidLetsTheSkyOntoTheFloorAsIfItWereNotThere) {
  // The floor sees the sky through the lid only: rho S F, F the parallel-plate factor (Howell
  // C-11) to the opening; the walls are black and the floor cannot see itself. A clear lid
  // (t = 1) reflects nothing and passes all.
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  const double expected = 0.5 * 1.0 * f;
  const Lit open = solve_under_the_sky(box_under_the_sky(-1.0));
  EXPECT_NEAR(open.floor_mean.x / expected, 1.0, 0.03);
  const Lit clear = solve_under_the_sky(box_under_the_sky(1.0));
  EXPECT_NEAR(clear.floor_mean.x / expected, 1.0, 0.03);
  EXPECT_NEAR(clear.floor_mean.x / open.floor_mean.x, 1.0, 1e-3);
  expect_balanced(clear.ledger);
  EXPECT_GT(clear.ledger.transmitted.x, 0.0);
}

TEST(Glass, AHalfClearLidPassesHalfTheSkyAndReflectsTheFloorsLightBack) {
  // t = 0.5, white: the lid passes t of the sky, S t F, and its diffuse part (reflectance
  // (1 - t) = 0.5) sends back rho_lid F B_floor of the floor's light (the lid sees the floor
  // as the floor sees it, by F), of which F reaches the floor again:
  //   B = rho (t S F + F rho_lid F B)  =>  B = rho t S F / (1 - rho rho_lid F^2).
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  const double rho = 0.5, t = 0.5, rho_lid = 0.5;
  const double expected = rho * t * f / (1.0 - rho * rho_lid * f * f);
  for (const SkyMethod method : {SkyMethod::Rows, SkyMethod::Passes}) {
    const Lit half = solve_under_the_sky(box_under_the_sky(0.5), method);
    EXPECT_NEAR(half.floor_mean.x / expected, 1.0, 0.03)
        << (method == SkyMethod::Rows ? "rows" : "passes");
    expect_balanced(half.ledger);
  }
}

// The box under the sky with a lid and `below` more panes under it, at z = 0.9, 0.8, ..., each
// of transmission 1 and base colour c: they reflect nothing, and the floor sees the sky through
// all of them, rho S F c^(below + 1) per channel (the walls between them are black). Checked by
// both methods, the mesh at `max_edge`.
void expect_the_floor_behind_tinted_panes(dvec3 colour, int below, double max_edge) {
  rad::Scene scene;
  const auto black = rad::test::add_material(scene, "black", dvec3(0.0));
  const auto floor = rad::test::add_material(scene, "floor", dvec3(0.5));
  const auto tinted = add_glass(scene, 1.0, colour);
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {black, black, black, black, floor, tinted});
  for (int k = 1; k <= below; ++k) rad::test::add_square_z(scene, 1.0 - 0.1 * k, false, tinted);
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  for (const SkyMethod method : {SkyMethod::Rows, SkyMethod::Passes}) {
    const Lit lit = solve_under_the_sky(scene, method, max_edge);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(lit.floor_mean[c] / (0.5 * f * std::pow(colour[c], below + 1)), 1.0, 0.03)
          << "channel " << c << (method == SkyMethod::Rows ? ", rows" : ", passes");
    }
    expect_balanced(lit.ledger);
  }
}

TEST(Glass, TwoTintedPanesOneAboveTheOtherMultiplyTheirColours) {
  // The hemicube peels them in two layers.
  expect_the_floor_behind_tinted_panes(dvec3(0.5, 1.0, 0.8), 1, 0.2);
}

TEST(Glass, SevenTintedPanesMultiplyTheirColoursLayerByLayer) {
  // Seven layers; a cap of four would pass the last three as clear (c^4). A coarser mesh, for
  // the rows' sky: every patch's hemicube peels all seven.
  expect_the_floor_behind_tinted_panes(dvec3(0.8, 0.9, 0.95), 6, 0.5);
}

TEST(Glass, TheSkysPassesSeeThroughAClearLidAsIfItWereNotThere) {
  const double expected = 0.5 * rad::test::parallel_opposed_rectangles(1, 1, 1);
  const Lit open = solve_under_the_sky(box_under_the_sky(-1.0), SkyMethod::Passes);
  const Lit clear = solve_under_the_sky(box_under_the_sky(1.0), SkyMethod::Passes);
  EXPECT_NEAR(open.floor_mean.x / expected, 1.0, 0.03);
  // The same directions and points: a clear pane passes exactly all of each.
  EXPECT_NEAR(clear.floor_mean.x / open.floor_mean.x, 1.0, 1e-12);
  expect_balanced(clear.ledger);
}

TEST(Glass, AClearPaneInAFurnaceLeavesEveryWallAtEOverOneMinusRho) {
  // A closed unit box emitting E = 5 with reflectance 0.5 everywhere has B = E / (1 - rho) =
  // 10 on every wall; a clear pane across its middle (t = 1) changes nothing, and has no
  // radiosity of its own (it reflects nothing).
  rad::Scene scene;
  const auto wall = rad::test::add_material(scene, "wall", dvec3(0.5), dvec3(5.0));
  const auto pane = add_glass(scene, 1.0);
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0), {wall});
  rad::test::add_quad(scene, {0.2, 0.2, 0.5}, {0.8, 0.2, 0.5}, {0.8, 0.8, 0.5}, {0.2, 0.8, 0.5},
                      pane);
  const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(scene, 0.25, 128, 1e-4);
  ASSERT_EQ(solved.reason, rad::StopReason::Converged);
  const rad::ElementMesh& mesh = solved.mesh;
  std::size_t panes = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] == pane) {
      ++panes;
      ASSERT_EQ(solved.radiosity[e], dvec3(0.0)) << "element " << e;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(solved.radiosity[e][c] / 10.0, 1.0, 0.005) << "element " << e;
    }
  }
  EXPECT_GT(panes, 0u);
  expect_balanced(solved.ledger);
  EXPECT_GT(solved.ledger.transmitted.x, 0.0);
}

}  // namespace
