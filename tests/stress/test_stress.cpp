// Numerical stress through the whole GPU pipeline (issue #5's first cases): extreme emission,
// scale and offset leave the answer unchanged up to the exact scaling; a furnace reflecting
// 99.9% still converges to E / (1 - rho); nothing is ever NaN or negative.
#include <cmath>

#include <gtest/gtest.h>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/progressive_solver.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_solve.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// Two unit squares one apart (times `scale`, moved by `offset`), the lower one emitting.
rad::Scene plates(double scale, dvec3 offset, double emission) {
  rad::Scene scene;
  const auto light = rad::test::add_material(scene, "light", dvec3(0.0), dvec3(emission));
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  auto p = [&](double x, double y, double z) { return offset + scale * dvec3(x, y, z); };
  rad::test::add_quad(scene, p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0), light);
  rad::test::add_quad(scene, p(0, 0, 1), p(0, 1, 1), p(1, 1, 1), p(1, 0, 1), grey);
  return scene;
}

struct Result {
  double receiver_mean = 0.0;  // area-weighted radiosity of the grey square
  bool finite = true;
};

Result solve(const rad::Scene& scene, double scale) {
  const rad::test::SolvedScene solved =
      rad::test::solve_with_hemicube(scene, 0.1 * scale, 64, 1e-9);
  Result result;
  double area = 0.0;
  for (std::size_t e = 0; e < solved.mesh.element_count(); ++e) {
    const dvec3 b = solved.radiosity[e];
    result.finite = result.finite && std::isfinite(b.x) && b.x >= 0.0;
    if (solved.mesh.element_material[e] == 1) {
      result.receiver_mean += solved.mesh.area[e] * b.x;
      area += solved.mesh.area[e];
    }
  }
  result.receiver_mean /= area;
  return result;
}

TEST(Stress, EmissionFromOneMillionthToOneBillion) {
  const Result unit = solve(plates(1.0, dvec3(0.0), 1.0), 1.0);
  const double expected = 0.5 * rad::test::parallel_opposed_rectangles(1, 1, 1);
  EXPECT_NEAR(unit.receiver_mean / expected, 1.0, 0.004);
  for (double emission : {1e-6, 1e-3, 1e3, 1e9}) {
    const Result scaled = solve(plates(1.0, dvec3(0.0), emission), 1.0);
    EXPECT_TRUE(scaled.finite) << emission;
    // Radiosity is linear in emission: the same picture, scaled, to round-off.
    EXPECT_NEAR(scaled.receiver_mean / (emission * unit.receiver_mean), 1.0, 1e-9) << emission;
  }
}

TEST(Stress, SceneScalesFromMillimetresToKilometresAndFarFromTheOrigin) {
  const double reference = solve(plates(1.0, dvec3(0.0), 1.0), 1.0).receiver_mean;
  for (double scale : {1e-3, 1e-1, 1e2, 1e4}) {
    for (dvec3 offset : {dvec3(0.0), dvec3(1e5, -1e5, 1e5)}) {
      const Result result = solve(plates(scale, offset * scale, 1.0), scale);
      EXPECT_TRUE(result.finite);
      // Form factors are scale-free, and float positions relative to the scene's centre keep a
      // scene 1e5 sizes from the origin as precise as one at it: measured within 1e-14 here;
      // 1e-4 leaves room for a rasteriser that rounds a pixel edge the other way.
      EXPECT_NEAR(result.receiver_mean / reference, 1.0, 1e-4)
          << "scale " << scale << " offset " << offset.x;
    }
  }
}

TEST(Stress, FurnaceReflecting999PerMilleConverges) {
  // A closed cube, rho = 0.999, E = 1: B = 1000 everywhere, from an unshot residual of 1e-6.
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {rad::test::add_material(scene, "wall", dvec3(0.999), dvec3(1.0))});
  const rad::test::SolvedScene furnace =
      rad::test::solve_with_hemicube(scene, 0.5, 32, 1e-7, true, 2000000);
  ASSERT_EQ(furnace.reason, rad::StopReason::Converged);
  for (std::size_t e = 0; e < furnace.mesh.element_count(); ++e) {
    // Measured within 1e-4 (the exact near field keeps reciprocity at 99.9% reflectance).
    ASSERT_NEAR(furnace.radiosity[e].x / 1000.0, 1.0, 1e-3) << "element " << e;
  }
  EXPECT_LE(furnace.hemicubes, furnace.mesh.element_count()) << "one hemicube per element";
}

TEST(Stress, NoLightUnderABoxStandingOnTheFloor) {
  // A closed room with a light panel on the ceiling and a block standing on the floor: no
  // light can reach the floor under the block, nor leak along the junctions.
  rad::Scene scene;
  const auto white = rad::test::add_material(scene, "white", dvec3(0.7));
  const auto light = rad::test::add_material(scene, "light", dvec3(0.5), dvec3(10.0));
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(4.0, 4.0, 3.0), {white});
  rad::test::add_quad(scene, {1.5, 1.5, 2.999}, {1.5, 2.5, 2.999}, {2.5, 2.5, 2.999},
                      {2.5, 1.5, 2.999}, light);  // faces down
  const auto block = rad::test::add_material(scene, "block", dvec3(0.7));
  rad::test::add_block_outside(scene, dvec3(0.8, 0.8, 0.0), dvec3(2.4, 2.6, 0.8), block);
  const rad::test::SolvedScene room = rad::test::solve_with_hemicube(scene, 0.35, 32, 1e-3);
  ASSERT_EQ(room.reason, rad::StopReason::Converged);
  const rad::ElementMesh& mesh = room.mesh;
  int under = 0, lit = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != white || mesh.normal[e].z < 0.5) continue;  // the floor
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const dvec3 p = mesh.corner(e, k);
      inside = inside && p.x > 0.8 && p.x < 2.4 && p.y > 0.8 && p.y < 2.6;
    }
    if (inside) {
      ++under;
      EXPECT_EQ(room.radiosity[e], dvec3(0.0)) << "floor element " << e << " under the block";
    } else {
      lit += room.radiosity[e].x > 0.0;
    }
  }
  EXPECT_GT(under, 4);
  EXPECT_GT(lit, 100);
}

}  // namespace
