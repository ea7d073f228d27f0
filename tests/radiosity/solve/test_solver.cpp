// The progressive refinement solver on small scenes with known form factors (no GL): against a
// direct solve, the energy budget, the ambient term, the stop rules and reflectance clamping.
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "radiosity/common/errors.h"
#include "radiosity/form_factors/grouped_rows.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/direct_solver.h"
#include "radiosity/solve/progressive_solver.h"
#include "radiosity/solve/shooter_queue.h"
#include "tests/support/counting_source.h"
#include "tests/support/element_mesh_builder.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// A dense, reciprocal form-factor matrix as a FormFactorSource.
class MatrixFormFactors final : public rad::test::CountingSource {
 public:
  explicit MatrixFormFactors(std::vector<std::vector<double>> f)
      : CountingSource("matrix"), f_(std::move(f)) {}
  double operator()(std::size_t i, std::size_t j) const { return f_[i][j]; }

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    for (std::uint32_t j = 0; j < f_.size(); ++j) {
      if (f_[shooter][j] > 0.0) {
        row.receivers.push_back(j);
        row.factors.push_back(f_[shooter][j]);
      }
    }
  }
  std::vector<std::vector<double>> f_;
};

// Only the per-element fields the solver reads; geometry does not matter with a given matrix.
rad::ElementMesh make_elements(const std::vector<double>& areas, const std::vector<dvec3>& rho,
                               const std::vector<dvec3>& emission) {
  rad::ElementMesh mesh;
  mesh.area = areas;
  mesh.reflectance = rho;
  mesh.emission = emission;
  mesh.normal.assign(areas.size(), dvec3(0, 0, 1));
  mesh.centroid.assign(areas.size(), dvec3(0.0));
  mesh.element_material.assign(areas.size(), 0);
  rad::use_elements_as_patches(mesh);
  return mesh;
}

// A random "enclosure": symmetric exchange areas G_ij = A_i F_ij, rows summing to at most 1.
struct RandomScene {
  rad::ElementMesh mesh;
  std::vector<std::vector<double>> f;
};

RandomScene random_scene(std::size_t n, unsigned seed, double max_rho, bool closed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> area(n);
  for (double& a : area) a = 0.2 + 2.0 * unit(random);
  std::vector<std::vector<double>> g(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j)
      g[i][j] = g[j][i] = unit(random) < 0.7 ? unit(random) : 0;
  }
  // Scale so that every row of F = G / A sums to at most 1 (exactly 1 if closed).
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double row = 0.0;
    for (double v : g[i]) row += v;
    worst = std::max(worst, row / area[i]);
  }
  std::vector<std::vector<double>> f(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) f[i][j] = g[i][j] / worst / area[i];
  }
  if (closed) {
    // Choosing each area as its row of exchange areas makes every row of F sum to exactly 1
    // while G stays symmetric, so reciprocity still holds.
    for (std::size_t i = 0; i < n; ++i) {
      double row = 0.0;
      for (double v : g[i]) row += v;
      area[i] = row / worst;
      for (std::size_t j = 0; j < n; ++j) f[i][j] = g[i][j] / worst / area[i];
    }
  }
  std::vector<dvec3> rho(n), emission(n, dvec3(0.0));
  for (dvec3& r : rho) r = dvec3(unit(random), unit(random), unit(random)) * max_rho;
  emission[0] = dvec3(10.0, 5.0, 1.0);
  emission[n / 2] = dvec3(0.5, 1.0, 2.0);
  return {make_elements(area, rho, emission), f};
}

// B = E + rho F B solved outright (radiosity/solve/direct_solver.h) to round-off.
std::vector<dvec3> direct_solve(const rad::ElementMesh& mesh,
                                const std::vector<std::vector<double>>& f) {
  MatrixFormFactors source(f);
  const rad::DirectSolution solution =
      rad::solve_direct(mesh, rad::compute_form_factor_matrix(mesh, source), 1e-15);
  EXPECT_LE(solution.residual, 1e-15);
  return solution.radiosity;
}

double max_relative_error(const std::vector<dvec3>& a, const std::vector<dvec3>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(a[i][c] - b[i][c]) / std::max(std::abs(b[i][c]), 1e-12));
    }
  }
  return worst;
}

TEST(ShooterQueue, TracksMaximumAndSumLikeAScan) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t n : {1u, 2u, 5u, 64u, 1000u}) {
    rad::ShooterQueue queue(n);
    std::vector<double> power(n, 0.0);
    for (int step = 0; step < 5000; ++step) {
      const std::size_t e = random() % n;
      power[e] = unit(random) < 0.1 ? 0.0 : unit(random);
      queue.set(e, power[e]);
      const auto best = std::max_element(power.begin(), power.end());
      ASSERT_EQ(queue.top_power(), *best);
      ASSERT_EQ(power[queue.top()], *best);
      double sum = 0.0;
      for (double p : power) sum += p;
      ASSERT_NEAR(queue.total(), sum, 1e-12 * std::max(1.0, sum));
    }
  }
}

class SolverAgainstDirect : public testing::TestWithParam<bool> {};

TEST_P(SolverAgainstDirect, ConvergesToTheDirectSolution) {
  const bool overshoot = GetParam();
  RandomScene scene = random_scene(40, 3, 0.9, false);
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, overshoot);
  rad::SolverOptions options;
  options.stop_unshot = 1e-12;
  options.max_shots = 200000;
  EXPECT_EQ(solver.run(options), rad::StopReason::Converged);
  const auto exact = direct_solve(scene.mesh, scene.f);
  EXPECT_LT(max_relative_error(solver.radiosity(), exact), 1e-9);
}

TEST_P(SolverAgainstDirect, KeepsTheEnergyBudgetAfterEveryShot) {
  RandomScene scene = random_scene(30, 11, 0.95, false);
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, GetParam());
  for (int shot = 0; shot < 500 && solver.shoot(); ++shot) {
    const rad::EnergyLedger& ledger = solver.ledger();
    dvec3 unshot_power(0.0), gained_power(0.0);
    for (std::size_t e = 0; e < scene.mesh.element_count(); ++e) {
      unshot_power += solver.unshot()[e] * scene.mesh.area[e];
      gained_power += (solver.radiosity()[e] - scene.mesh.emission[e]) * scene.mesh.area[e];
    }
    for (int c = 0; c < 3; ++c) {
      const double scale = ledger.emitted[c] + std::abs(ledger.reflected[c]);
      // Power shot = power received + power that left the scene.
      ASSERT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * scale);
      // Emitted + reflected = shot + still unshot.
      ASSERT_NEAR(ledger.emitted[c] + ledger.reflected[c], ledger.shot[c] + unshot_power[c],
                  1e-9 * scale);
      // What the accumulated radiosity gained is exactly what was reflected into it.
      ASSERT_NEAR(gained_power[c], ledger.reflected[c], 1e-9 * scale);
      ASSERT_TRUE(std::isfinite(solver.radiosity()[shot % 30][c]));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Overshoot, SolverAgainstDirect, testing::Bool(),
                         [](const auto& info) { return info.param ? "on" : "off"; });

TEST(Solver, FurnaceGivesEmissionOverOneMinusReflectance) {
  // A closed enclosure with uniform reflectance and emission: B = E / (1 - rho) everywhere.
  RandomScene scene = random_scene(25, 5, 0.0, true);
  for (std::size_t e = 0; e < scene.mesh.element_count(); ++e) {
    scene.mesh.reflectance[e] = dvec3(0.9);
    scene.mesh.emission[e] = dvec3(1.0);
  }
  for (bool overshoot : {false, true}) {
    MatrixFormFactors form_factors(scene.f);
    rad::ProgressiveSolver solver(scene.mesh, form_factors, overshoot);
    rad::SolverOptions options;
    options.stop_unshot = 1e-9;
    ASSERT_EQ(solver.run(options), rad::StopReason::Converged);
    for (const dvec3& b : solver.radiosity()) EXPECT_NEAR(b.x, 10.0, 1e-6);
  }
}

// Elements 0 and 1 of `single` as one patch, the others each their own: a two-level mesh of
// the same elements.
rad::ElementMesh group_first_two(const rad::ElementMesh& single) {
  rad::ElementMesh mesh = single;
  const std::size_t count = single.element_count();
  mesh.patch_area.assign(1, single.area[0] + single.area[1]);
  mesh.patch_normal.assign(1, single.normal[0]);
  mesh.patch_centroid.assign(1, single.centroid[0]);
  mesh.patch_first_element.assign(1, 0);
  mesh.element_patch.assign(count, 0);
  for (std::uint32_t e = 2; e < count; ++e) {
    mesh.patch_first_element.push_back(e);
    mesh.element_patch[e] = static_cast<std::uint32_t>(mesh.patch_area.size());
    mesh.patch_area.push_back(single.area[e]);
    mesh.patch_normal.push_back(single.normal[e]);
    mesh.patch_centroid.push_back(single.centroid[e]);
  }
  mesh.patch_first_element.push_back(static_cast<std::uint32_t>(count));
  mesh.patch_corners.resize(mesh.patch_area.size());
  return mesh;
}

// The rows of that two-level mesh from an element-level matrix f: the pair's row is
// F_Pj = sum_e A_e F_ej / A_P, and with `split` every receiver says how that splits between
// the two, as the near field says it for the receivers beside a patch.
class GroupedFormFactors final : public rad::test::CountingSource {
 public:
  GroupedFormFactors(const rad::ElementMesh& mesh, std::vector<std::vector<double>> f, bool split)
      : CountingSource("grouped"), mesh_(mesh), f_(std::move(f)), split_(split) {}

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    const std::uint32_t first = mesh_.patch_first_element[shooter];
    const std::uint32_t last = mesh_.patch_first_element[shooter + 1];
    for (std::uint32_t j = 0; j < f_.size(); ++j) {
      if (mesh_.element_patch[j] == shooter) continue;
      double weighted = 0.0;
      for (std::uint32_t e = first; e < last; ++e) weighted += mesh_.area[e] * f_[e][j];
      if (!(weighted > 0.0)) continue;
      if (split_ && last - first > 1) {
        row.split_positions.push_back(static_cast<std::uint32_t>(row.receivers.size()));
        for (std::uint32_t e = first; e < last; ++e) {
          row.split_weights.push_back(mesh_.area[e] * f_[e][j] / weighted);
        }
        row.split_width = last - first;
      }
      row.receivers.push_back(j);
      row.factors.push_back(weighted / mesh_.patch_area[shooter]);
    }
  }
  const rad::ElementMesh& mesh_;
  std::vector<std::vector<double>> f_;
  bool split_;
};

TEST(Solver, APatchWhoseRowsSplitEveryFactorConvergesToTheElementSolution) {
  // Two elements that cannot see each other as one patch, shooting their mean: each receiver
  // gets light as if from one uniform patch, and the solution is off the elements' own. With
  // every receiver's factor split between them, each element shoots its own unshot light, and
  // the solve is the elements' exactly.
  RandomScene scene = random_scene(8, 21, 0.8, false);
  scene.f[0][1] = scene.f[1][0] = 0.0;  // reciprocal still
  scene.mesh.emission[1] = dvec3(0.0);  // the patch lit unevenly
  const std::vector<dvec3> exact = direct_solve(scene.mesh, scene.f);
  const rad::ElementMesh mesh = group_first_two(scene.mesh);
  double error[2];
  for (const bool split : {false, true}) {
    GroupedFormFactors form_factors(mesh, scene.f, split);
    rad::ProgressiveSolver solver(mesh, form_factors, true);
    rad::SolverOptions options;
    options.stop_unshot = 1e-14;
    ASSERT_EQ(solver.run(options), rad::StopReason::Converged);
    error[split] = max_relative_error(solver.radiosity(), exact);
    const rad::EnergyLedger& ledger = solver.ledger();
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * ledger.shot[c]);
    }
  }
  EXPECT_GT(error[0], 1e-2) << "the mean shot misplaces light";
  EXPECT_LT(error[1], 1e-9);
}

TEST(Solver, ASplitRowGivesNearReceiversEachElementsLightAndTheRestToTheFarOnes) {
  // A patch of two unit elements, the first with unshot radiosity 2, the second none; one
  // receiver beside the first (its factor 0.3, nine tenths of it from the first element) and one
  // far away. The near one gets A_P F (0.9 x 2 + 0.1 x 0) = 1.08 of power, not the mean's 0.6.
  // The first element gives the near receiver N_0 = 0.3 x 0.9 x 2 / 1 = 0.54 of its hemisphere;
  // the rest, 0.46, goes to the far receiver and the open sky in the patch's proportions, far / (1
  // - 0.3). In a closed scene (far 0.7, no sky) that is all 0.46 of it, so the element's row keeps
  // the patch's sum; in an open one (far 0.5, sky 0.2) the sky takes its part of what the near
  // receiver did not.
  const rad::ElementMesh single =
      make_elements({1.0, 1.0, 1.0, 2.0}, std::vector<dvec3>(4, dvec3(0.5)),
                    {dvec3(2.0), dvec3(0.0), dvec3(0.0), dvec3(0.0)});
  const rad::ElementMesh mesh = group_first_two(single);
  class OneRow final : public rad::test::CountingSource {
   public:
    explicit OneRow(double far) : CountingSource("one row"), far_(far) {}

   private:
    void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
      if (shooter != 0) return;
      row.receivers = {2, 3};
      row.factors = {0.3, far_};
      row.split_width = 2;
      row.split_positions = {0};
      row.split_weights = {0.9, 0.1};
    }
    double far_;
  };
  for (const double far : {0.7, 0.5}) {
    SCOPED_TRACE(far == 0.7 ? "closed" : "open");
    OneRow source(far);
    rad::ProgressiveSolver solver(mesh, source, false);
    ASSERT_EQ(solver.shoot(1), 1u);
    EXPECT_EQ(solver.last_shooter(), 0u);
    const double far_power = 2.0 * 0.46 * far / 0.7;
    EXPECT_NEAR(solver.radiosity()[2].x, 0.5 * 1.08 / 1.0, 1e-12);
    EXPECT_NEAR(solver.radiosity()[3].x, 0.5 * far_power / 2.0, 1e-12);
    EXPECT_EQ(solver.unshot()[0], dvec3(0.0));
    EXPECT_EQ(solver.unshot()[1], dvec3(0.0));
    EXPECT_NEAR(solver.ledger().received.x, 1.08 + far_power, 1e-12);
    // Closed, all of the patch's power lands (2 - 1.08 - 0.92 = 0); open, 0.26 of it escapes.
    EXPECT_NEAR(solver.ledger().escaped.x, 2.0 - 1.08 - far_power, 1e-12);
  }
}

TEST(Solver, AnElementGroupReceivesAsOneElement) {
  // Elements 2, 3 and 4 as one element group (element_mesh.h): every shot's light on any of
  // them is shared among them by area, so they gather their group's mean row. The exact
  // solution is the direct solve of that system: B_t = E_t + rho_t sum_i F_gi B_i for t in g,
  // F_gi = sum_t A_t F_ti / A_g; each keeps its own reflectance and emission.
  RandomScene scene = random_scene(9, 33, 0.8, false);
  rad::ElementMesh& mesh = scene.mesh;
  mesh.group_first_element = {0, 1, 2, 5, 6, 7, 8, 9};
  mesh.element_group = {0, 1, 2, 2, 2, 3, 4, 5, 6};
  std::vector<std::vector<double>> gathered = scene.f;
  double group_area = 0.0;
  for (std::uint32_t t = 2; t < 5; ++t) group_area += mesh.area[t];
  for (std::size_t i = 0; i < gathered.size(); ++i) {
    double mean = 0.0;
    for (std::uint32_t t = 2; t < 5; ++t) mean += mesh.area[t] * scene.f[t][i] / group_area;
    for (std::uint32_t t = 2; t < 5; ++t) gathered[t][i] = mean;
  }
  rad::ElementMesh ungrouped = mesh;
  ungrouped.group_first_element.clear();
  ungrouped.element_group.clear();
  const std::vector<dvec3> exact = direct_solve(ungrouped, gathered);
  const std::vector<dvec3> elements_own = direct_solve(ungrouped, scene.f);
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(mesh, form_factors, true);
  rad::SolverOptions options;
  options.stop_unshot = 1e-14;
  ASSERT_EQ(solver.run(options), rad::StopReason::Converged);
  EXPECT_LT(max_relative_error(solver.radiosity(), exact), 1e-9);
  EXPECT_GT(max_relative_error(elements_own, exact), 1e-2) << "the group changes the answer";
  // One irradiance over the group.
  for (std::uint32_t t = 3; t < 5; ++t) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR((solver.radiosity()[t][c] - mesh.emission[t][c]) / mesh.reflectance[t][c],
                  (solver.radiosity()[2][c] - mesh.emission[2][c]) / mesh.reflectance[2][c],
                  1e-9 * solver.radiosity()[2][c] / mesh.reflectance[2][c]);
    }
  }
  const rad::EnergyLedger& ledger = solver.ledger();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * ledger.shot[c]);
  }
}

TEST(Solver, RowsThatNameAGroupOnceShootAsRowsThatNameItsSides) {
  // Two element groups of elements with reflectances of their own, one emitting. Rows pooled
  // per group (grouped_rows.h) name each group once with its whole factor; the solver must shoot
  // them as it shoots the rows that name every side, overshoot and all, shot after shot: the
  // overshoot's estimate takes a group's mean unshot radiosity either way.
  RandomScene scene = random_scene(10, 41, 0.9, true);
  rad::ElementMesh& mesh = scene.mesh;
  mesh.group_first_element = {0, 1, 4, 5, 6, 9, 10};
  mesh.element_group = {0, 1, 1, 1, 2, 3, 4, 4, 4, 5};
  mesh.emission[7] = dvec3(0.5, 0.25, 3.0);
  MatrixFormFactors sides(scene.f);
  MatrixFormFactors inner(scene.f);
  rad::GroupedRows pooled(mesh, inner);
  rad::ProgressiveSolver by_sides(mesh, sides, true);
  rad::ProgressiveSolver by_groups(mesh, pooled, true);
  for (int shot = 0; shot < 40; ++shot) {
    ASSERT_EQ(by_sides.shoot(1), 1u);
    ASSERT_EQ(by_groups.shoot(1), 1u);
    ASSERT_EQ(by_groups.last_shooter(), by_sides.last_shooter()) << "shot " << shot;
  }
  EXPECT_GT(pooled.entries_pooled(), 40u);  // the rows did name groups once
  EXPECT_LT(max_relative_error(by_groups.radiosity(), by_sides.radiosity()), 1e-12);
  EXPECT_LT(max_relative_error(by_groups.unshot(), by_sides.unshot()), 1e-9);
}

TEST(Solver, TheBacksOfAGroupReceiveAsOneElementToo) {
  // A double-sided floor of small triangles, grouped (mesh_scene): a row that reaches the back
  // of one element lights the backs of its whole group alike, and no front.
  const rad::ElementMesh mesh = rad::test::grouped_double_sided_floor();
  ASSERT_TRUE(mesh.grouped());
  ASSERT_TRUE(mesh.two_sided());
  std::uint32_t group = 0;
  while (mesh.group_first_element[group + 1] - mesh.group_first_element[group] < 3) ++group;
  const std::uint32_t first = mesh.group_first_element[group];
  const std::uint32_t last = mesh.group_first_element[group + 1];
  class ToOneBack final : public rad::test::CountingSource {
   public:
    explicit ToOneBack(std::uint32_t side) : CountingSource("one back"), side_(side) {}

   private:
    void fill_row(std::uint32_t, double, rad::FormFactorRow& row) override {
      row.receivers = {side_};
      row.factors = {0.25};
    }
    std::uint32_t side_;
  };
  ToOneBack source(mesh.side_of(first + 1, true));
  // The light: the front of an element of another patch.
  const std::uint32_t lit =
      mesh.patch_first_element[(mesh.element_patch[first] + 1) % mesh.patch_count()];
  std::vector<dvec3> direct(mesh.side_count(), dvec3(0.0));
  direct[lit] = dvec3(1.0);
  rad::ProgressiveSolver solver(mesh, source, false, direct);
  ASSERT_EQ(solver.shoot(1), 1u);
  // The lit patch shoots its mean unshot radiosity over its area: 0.5 x the lit element's area;
  // a quarter of it arrives, pooled over the group's backs, which reflect half of it.
  double group_area = 0.0;
  for (std::uint32_t e = first; e < last; ++e) group_area += mesh.area[e];
  for (std::uint32_t e = first; e < last; ++e) {
    EXPECT_NEAR(solver.radiosity()[mesh.side_of(e, true)].x,
                0.5 * 0.25 * 0.5 * mesh.area[lit] / group_area, 1e-12)
        << "element " << e;
    EXPECT_EQ(solver.radiosity()[e], dvec3(0.0)) << "element " << e;
  }
}

TEST(Solver, OvershootingNeedsFewerShotsInAFurnace) {
  RandomScene scene = random_scene(25, 5, 0.0, true);
  for (std::size_t e = 0; e < scene.mesh.element_count(); ++e) {
    scene.mesh.reflectance[e] = dvec3(0.9);
    scene.mesh.emission[e] = e == 0 ? dvec3(1.0) : dvec3(0.0);
  }
  std::uint64_t shots[2];
  for (bool overshoot : {false, true}) {
    MatrixFormFactors form_factors(scene.f);
    rad::ProgressiveSolver solver(scene.mesh, form_factors, overshoot);
    rad::SolverOptions options;
    options.stop_unshot = 1e-4;
    ASSERT_EQ(solver.run(options), rad::StopReason::Converged);
    shots[overshoot] = solver.shots();
  }
  EXPECT_LT(shots[1], shots[0]);
}

// An overshot channel owes what it overshot, so a shot may never leave its shooter owing more
// than it had: a channel holding only a rounding residue would otherwise shoot the whole
// estimate, owe it back, and overshoot again, in a two-shot cycle that never converges (a
// 250k-triangle atrium under a sky did this for 270,000 shots).
TEST(Solver, AnOvershotShooterNeverOwesMoreThanItHad) {
  // Grey walls, a red light and a green one: a patch near one light holds much of its colour
  // and little of the other's, which its neighbours hold plenty of.
  RandomScene scene = random_scene(40, 11, 0.0, true);
  for (std::size_t e = 0; e < scene.mesh.element_count(); ++e) {
    scene.mesh.reflectance[e] = dvec3(0.9);
    scene.mesh.emission[e] = dvec3(0.0);
  }
  scene.mesh.emission[0] = dvec3(10.0, 0.0, 0.0);
  scene.mesh.emission[20] = dvec3(0.0, 10.0, 0.0);
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, true);
  std::size_t overshot = 0;
  for (int shot = 0; shot < 2000; ++shot) {
    std::vector<dvec3> before = solver.unshot();
    if (solver.shoot(1) == 0) break;
    const std::uint32_t shooter = *solver.last_shooter();
    const dvec3 after = solver.unshot()[shooter];
    for (int c = 0; c < 3; ++c) {
      ASSERT_LE(std::abs(after[c]), std::max(before[shooter][c], 0.0) * (1.0 + 1e-12) + 1e-300)
          << "shot " << shot << ", patch " << shooter << ", channel " << c;
      if (after[c] < 0.0) ++overshot;
    }
  }
  EXPECT_GT(overshot, 100u);  // the overshooting did happen
}

TEST(Solver, LightAddedPartWayConvergesAsIfItHadBeenThereFromTheStart) {
  // The viewer's sky arrives in stages (a coarse estimate, then corrections of either sign):
  // a solve given H1, shot for a while, then told H2 - H1, converges to the solve under H2.
  RandomScene scene = random_scene(30, 11, 0.8, false);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<dvec3> coarse(30), exact(30), change(30);
  for (std::size_t e = 0; e < 30; ++e) {
    exact[e] = dvec3(unit(random), unit(random), unit(random));
    coarse[e] = exact[e] * (0.5 + unit(random));  // some too low, some too high
    change[e] = exact[e] - coarse[e];
  }
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, true, coarse);
  ASSERT_EQ(solver.shoot(7), 1u);
  for (int k = 0; k < 6; ++k) solver.shoot();
  const double emitted_before = solver.ledger().emitted.x;
  solver.add_direct_irradiance(change);
  double bounce = 0.0;
  for (std::size_t e = 0; e < 30; ++e) {
    bounce += scene.mesh.area[e] * scene.mesh.reflectance[e].x * change[e].x;
  }
  EXPECT_NEAR(solver.ledger().emitted.x, emitted_before + bounce, 1e-12);
  for (std::size_t e = 0; e < 30; ++e) EXPECT_EQ(solver.direct_irradiance()[e], exact[e]);
  rad::SolverOptions until;
  until.stop_unshot = 1e-12;
  ASSERT_EQ(solver.run(until), rad::StopReason::Converged);

  MatrixFormFactors fresh_factors(scene.f);
  rad::ProgressiveSolver fresh(scene.mesh, fresh_factors, true, exact);
  ASSERT_EQ(fresh.run(until), rad::StopReason::Converged);
  EXPECT_LT(max_relative_error(solver.radiosity(), fresh.radiosity()), 1e-9);
  // The ledger balances with the added light counted as emitted.
  const rad::EnergyLedger& ledger = solver.ledger();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(ledger.shot[c], ledger.received[c] + ledger.escaped[c], 1e-9 * ledger.shot[c]);
  }
  EXPECT_THROW(solver.add_direct_irradiance(std::vector<dvec3>(3)), std::invalid_argument);
}

TEST(Solver, AmbientTermFillsInTheUnshotEnergy) {
  // Before any shot, the ambient term is the emitted power spread over the area and reflected
  // 1 / (1 - rho_avg) times.
  const auto mesh = make_elements({1.0, 3.0}, {dvec3(0.5), dvec3(0.5)}, {dvec3(4.0), dvec3(0.0)});
  MatrixFormFactors form_factors({{0.0, 0.75}, {0.25, 0.0}});
  rad::ProgressiveSolver solver(mesh, form_factors, false);
  const dvec3 expected = dvec3(4.0 * 1.0 / 4.0 / (1.0 - 0.5));
  EXPECT_NEAR(solver.ambient().x, expected.x, 1e-12);
  EXPECT_NEAR(solver.radiosity_with_ambient()[1].x, 0.5 * expected.x, 1e-12);
  rad::SolverOptions options;
  options.stop_unshot = 1e-12;
  solver.run(options);
  EXPECT_LT(solver.ambient().x, 1e-10) << "converged: nothing left to spread";
}

TEST(Solver, ARowThatIsNotFiniteStopsTheSolveWithAnErrorNotAsConverged) {
  // Seen on a bake through glass: a NaN in one row, and the solve stopped as if converged
  // ("no unshot energy left") on a wrong picture. An infinite factor here (the matrix source
  // drops a NaN as not above zero).
  RandomScene scene = random_scene(6, 3, 0.5, true);
  std::vector<std::vector<double>> f = scene.f;
  f[0][3] = std::numeric_limits<double>::infinity();
  MatrixFormFactors form_factors(f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, true);
  try {
    solver.run(rad::SolverOptions{});
    FAIL() << "a solve gone infinite ran to its end";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("NaN or infinite at shot 1"), std::string::npos)
        << error.what();
  }
}

TEST(Solver, StopRulesAndReset) {
  // A closed scene reflecting 99.9%: its unshot energy lasts well past the limits below.
  RandomScene scene = random_scene(20, 9, 0.0, true);
  for (dvec3& rho : scene.mesh.reflectance) rho = dvec3(0.999);
  MatrixFormFactors form_factors(scene.f);
  rad::ProgressiveSolver solver(scene.mesh, form_factors, true);
  rad::SolverOptions options;
  options.stop_unshot = 0.0;
  options.max_shots = 17;
  EXPECT_EQ(solver.run(options), rad::StopReason::MaxShots);
  EXPECT_EQ(solver.shots(), 17u);
  EXPECT_EQ(form_factors.rows_computed(), 17u);
  options.max_shots = 0;
  options.time_limit_seconds = 0.05;
  EXPECT_EQ(solver.run(options), rad::StopReason::TimeLimit);
  EXPECT_GE(solver.elapsed_seconds(), 0.05);
  solver.reset();
  EXPECT_EQ(solver.shots(), 0u);
  EXPECT_DOUBLE_EQ(solver.unshot_fraction(), 1.0);
  EXPECT_EQ(solver.radiosity()[0], scene.mesh.emission[0]);
}

TEST(Solver, RefusesASceneThatEmitsNothing) {
  const auto mesh = make_elements({1.0}, {dvec3(0.5)}, {dvec3(0.0)});
  MatrixFormFactors form_factors(std::vector<std::vector<double>>{{0.0}});
  EXPECT_THROW(rad::ProgressiveSolver(mesh, form_factors, true), rad::InputError);
}

TEST(Solver, ClampsReflectanceOfOneAndNamesTheMaterial) {
  auto mesh = make_elements({1.0, 1.0, 1.0}, {dvec3(1.0, 0.5, 0.5), dvec3(0.5), dvec3(1.2)},
                            {dvec3(1.0), dvec3(0.0), dvec3(0.0)});
  mesh.element_material = {0, 1, 0};
  std::vector<rad::Material> materials(2);
  materials[0].name = "Snow";
  materials[1].name = "Grey";
  const auto warnings = rad::clamp_reflectance(mesh, materials, 0.99);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'Snow'"), std::string::npos) << warnings[0];
  EXPECT_EQ(mesh.reflectance[0], dvec3(0.99, 0.5, 0.5));
  EXPECT_EQ(mesh.reflectance[1], dvec3(0.5));
  EXPECT_EQ(mesh.reflectance[2], dvec3(0.99));
}

}  // namespace

TEST(DirectSolver, TwoElementsInClosedForm) {
  // B1 = E1 + rho1 F12 B2 and B2 = rho2 F21 B1, so B1 = E1 / (1 - rho1 rho2 F12 F21).
  const rad::ElementMesh mesh = make_elements({1.0, 2.0}, {dvec3(0.5), dvec3(0.8, 0.4, 0.2)},
                                              {dvec3(1.0, 2.0, 3.0), dvec3(0.0)});
  MatrixFormFactors source({{0.0, 0.6}, {0.3, 0.0}});
  const rad::DirectSolution solution =
      rad::solve_direct(mesh, rad::compute_form_factor_matrix(mesh, source), 1e-12);
  for (int c = 0; c < 3; ++c) {
    const double rho2 = mesh.reflectance[1][c];
    const double b1 = mesh.emission[0][c] / (1.0 - 0.5 * rho2 * 0.6 * 0.3);
    EXPECT_NEAR(solution.radiosity[0][c], b1, 1e-11 * b1);
    EXPECT_NEAR(solution.radiosity[1][c], rho2 * 0.3 * b1, 1e-11 * b1);
  }
  EXPECT_LE(solution.residual, 1e-12);
  EXPECT_GT(solution.sweeps, 3);
}

TEST(DirectSolver, MatrixFileRoundTripsAndRefusesAnotherKey) {
  RandomScene scene = random_scene(25, 5, 0.8, true);
  MatrixFormFactors source(scene.f);
  const rad::FormFactorMatrix matrix = rad::compute_form_factor_matrix(scene.mesh, source);
  const auto path = std::filesystem::temp_directory_path() /
                    ("radiosity-matrix-" + std::to_string(::getpid()) + ".bin");
  rad::save_form_factor_matrix(path, 42, matrix);
  rad::FormFactorMatrix loaded;
  ASSERT_TRUE(rad::load_form_factor_matrix(path, 42, 25, loaded));
  ASSERT_EQ(loaded.rows.size(), 25u);
  EXPECT_EQ(loaded.nonzeros(), matrix.nonzeros());
  for (std::size_t i = 0; i < 25; ++i) {
    EXPECT_EQ(loaded.rows[i].receivers, matrix.rows[i].receivers);
    EXPECT_EQ(loaded.rows[i].factors, matrix.rows[i].factors);
  }
  EXPECT_FALSE(rad::load_form_factor_matrix(path, 43, 25, loaded)) << "another key";
  EXPECT_FALSE(rad::load_form_factor_matrix(path, 42, 26, loaded)) << "another mesh";
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  EXPECT_FALSE(rad::load_form_factor_matrix(path, 42, 25, loaded)) << "cut short";
  std::filesystem::remove(path);
}
