// One solve of the viewer's worker (app/worker/worker_solve.h) on this thread, without the
// worker: a sky by parallel passes gives the first picture from a coarse sky and then becomes,
// a pass at a time between shots, exactly the bake's sky, and the solve converges to the bake's
// answer.
#include <array>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "app/worker/worker_solve.h"
#include "renderer/lights/sky.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

TEST(Solve, ASkyByPassesStartsCoarseAndEndsAsTheBakesSky) {
  rad::test::shared_gl_context();
  auto scene = std::make_shared<const rad::Scene>(rad::test::open_box());
  rad::app::SolverSettings settings;
  settings.max_edge = 0.05;
  settings.patch_max_edge = 0.0;  // every element shoots: too many patches for the rows' sky
  settings.hemicube = 64;
  const dvec3 sky(1.0, 2.0, 0.5);
  auto solve = rad::app::Solve::build(scene, nullptr, settings, {}, sky, {});
  const rad::ElementMesh& mesh = *solve->geometry();
  ASSERT_FALSE(rad::gl::sky_from_rows(mesh)) << mesh.patch_count() << " patches";
  EXPECT_EQ(solve->sky_passes(), std::make_pair(0, 256));

  // The first picture's sky: the coarse set's fractions, as sky_fractions gives them.
  rad::gl::SkyOptions coarse;
  coarse.directions = rad::app::Solve::kCoarseSkyDirections;
  const std::vector<dvec3> first = rad::gl::sky_fractions(mesh, coarse);
  const std::vector<dvec3>& direct = solve->solver().direct_irradiance();
  for (std::size_t e = 0; e < mesh.element_count(); ++e) ASSERT_EQ(direct[e], sky * first[e]);

  // Shots, then the full sky a pass at a time: new light only with the last pass.
  for (int k = 0; k < 20; ++k) solve->solver().shoot();
  int passes = 0;
  while (solve->sky_passes().second > 0) {
    const bool relit = solve->refine_sky();
    ++passes;
    EXPECT_EQ(relit, solve->sky_passes().second == 0) << "pass " << passes;
    if (passes % 50 == 0) solve->solver().shoot();
  }
  EXPECT_EQ(passes, 256);
  EXPECT_FALSE(solve->refine_sky()) << "nothing left to refine";
  const std::vector<dvec3> full = rad::gl::sky_fractions(mesh);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(direct[e][c], sky[c] * full[e][c], 1e-12);
  }

  // And the solve ends where a bake's would: the floor's mean radiosity rho S F (the walls are
  // black and the floor cannot see itself), to the full sky's 1.5% (test_lights.cpp).
  rad::SolverOptions until;
  until.stop_unshot = 1e-6;
  ASSERT_EQ(solve->solver().run(until), rad::StopReason::Converged);
  dvec3 floor_power(0.0);
  double floor_area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 1) continue;
    floor_power += mesh.area[e] * solve->solver().radiosity()[e];
    floor_area += mesh.area[e];
  }
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(floor_power[c] / floor_area / (0.5 * sky[c] * f), 1.0, 0.015) << "channel " << c;
  }
}

TEST(Solve, WeakShotsGetCoarserHemicubesAsInTheBakeUnlessEveryShotIsTakenAtTheReceivers) {
  // The viewer's solve renders shots that carry little light at N/2 and N/4, as the bake does
  // (--adaptive-resolution): its form factors say so in their precision levels.
  rad::test::shared_gl_context();
  auto scene = std::make_shared<const rad::Scene>(rad::test::open_box());
  rad::app::SolverSettings settings;
  settings.max_edge = 0.25;
  settings.hemicube = 128;
  const auto levels = [&](const rad::app::SolverSettings& chosen) {
    auto solve = rad::app::Solve::build(scene, nullptr, chosen, {}, dvec3(1.0), {});
    return solve->solver().form_factors().traits().precision.levels;
  };
  EXPECT_EQ(levels(settings), (std::array<int, 3>{128, 64, 32}));
  rad::app::SolverSettings full = settings;
  full.adaptive_resolution = false;
  EXPECT_EQ(levels(full), (std::array<int, 3>{128, 128, 128}));
  rad::app::SolverSettings at_receivers = settings;
  at_receivers.receivers_every_shot = true;
  EXPECT_EQ(levels(at_receivers), (std::array<int, 3>{128, 128, 128}));
}

}  // namespace
