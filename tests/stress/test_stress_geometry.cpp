// Geometric stress through the whole GPU pipeline (issue #5's remaining cases): element areas
// 1e8 apart in one scene, coplanar overlapping faces, a box pushed into a corner, a wall a
// thousandth of the room thick. In each: nothing is NaN, Inf or negative, the energy ledger
// balances, the answer stays within a stated distance of the exact solution on the same mesh,
// and what no light can reach stays exactly dark.
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/progressive_solver.h"
#include "tests/support/gl_solve.h"
#include "tests/support/reference_solve.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// Every element finite and non-negative, and the ledger balanced to round-off.
void expect_sane(const rad::test::SolvedScene& solved) {
  EXPECT_EQ(solved.reason, rad::StopReason::Converged);
  for (std::size_t e = 0; e < solved.mesh.element_count(); ++e) {
    const dvec3 b = solved.radiosity[e];
    ASSERT_TRUE(std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.z)) << e;
    ASSERT_GE(std::min({b.x, b.y, b.z}), 0.0) << e;
  }
  EXPECT_LE(rad::test::ledger_imbalance(solved.mesh, solved.ledger, solved.unshot), 1e-9);
}

// Whether all three corners of an element satisfy `inside`.
bool all_corners(const rad::ElementMesh& mesh, std::size_t e,
                 const std::function<bool(dvec3)>& inside) {
  return inside(mesh.corner(e, 0)) && inside(mesh.corner(e, 1)) && inside(mesh.corner(e, 2));
}

// A closed room with a light panel a hair below its ceiling, facing down.
rad::Scene lit_room(dvec3 size, dvec3 light_low, dvec3 light_high, std::uint32_t* white) {
  rad::Scene scene;
  *white = rad::test::add_material(scene, "white", dvec3(0.6));
  const auto light = rad::test::add_material(scene, "light", dvec3(0.0), dvec3(10.0));
  rad::test::add_box_inside(scene, dvec3(0.0), size, {*white});
  const double z = size.z - 1e-3;
  rad::test::add_quad(scene, {light_low.x, light_low.y, z}, {light_low.x, light_high.y, z},
                      {light_high.x, light_high.y, z}, {light_high.x, light_low.y, z}, light);
  return scene;
}

TEST(StressGeometry, ElementAreasDifferingByOneHundredMillion) {
  // A 10 x 10 x 5 room meshed into elements of about 1.6 square units, lit only by a square
  // emitter 1.5e-4 on a side (elements of 1.1e-8) hanging off-centre, where float positions
  // are coarser than its lift and near plane would be if they were measured in float.
  rad::Scene scene;
  const auto wall = rad::test::add_material(scene, "wall", dvec3(0.5));
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(10.0, 10.0, 5.0), {wall});
  const double side = 1.5e-4;
  const auto light =
      rad::test::add_material(scene, "light", dvec3(0.0), dvec3(1.0 / (side * side)));
  const dvec3 c(8.9, 1.3, 4.6);
  rad::test::add_quad(scene, c, c + dvec3(0, side, 0), c + dvec3(side, side, 0),
                      c + dvec3(side, 0, 0), light);  // faces down
  const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(scene, 2.5, 64, 1e-6);
  expect_sane(solved);
  const auto [smallest, largest] =
      std::minmax_element(solved.mesh.area.begin(), solved.mesh.area.end());
  EXPECT_GE(*largest / *smallest, 1e8);
  const std::vector<dvec3> reference = rad::test::reference_radiosity(solved.mesh);
  const double error = rad::test::relative_l2_error(solved.mesh, solved.radiosity, reference);
  std::printf("areas %g..%g, %zu elements, error %g\n", *smallest, *largest,
              solved.mesh.element_count(), error);
  // 8e-7 measured, bound 1e-5: seen from a shooter this small the hemicube is a point sampler,
  // and receivers within 1.5 element sizes get exact factors.
  EXPECT_LE(error, 1e-5);
}

// The floor of a lit room with a rug of the floor's own material lying exactly in its plane,
// over part of it, cut along the other diagonal: the item buffer z-fights between the two. The
// reference is the room without the rug: the union of two coplanar faces of one material is
// one surface, while the exact CPU source on the doubled scene sees both in full and counts the
// light on the overlap twice (its rows sum to more than 1). The meshes agree off the rug.
void coplanar_overlap(bool check_floor_power) {
  std::uint32_t white = 0;
  rad::Scene single = lit_room(dvec3(2.0, 2.0, 1.5), {0.7, 0.7, 0}, {1.3, 1.3, 0}, &white);
  rad::Scene doubled = single;
  rad::test::add_quad(doubled, {0.35, 0.45, 0}, {1.45, 0.45, 0}, {1.45, 1.55, 0}, {0.35, 1.55, 0},
                      white);
  const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(doubled, 0.75, 64, 1e-6);
  expect_sane(solved);
  rad::ElementMesh single_mesh = rad::mesh_scene(single, {.max_edge = 0.75});
  const std::size_t shared = single_mesh.element_count();
  ASSERT_LT(shared, solved.mesh.element_count());
  for (std::size_t e = 0; e < shared; ++e) {
    ASSERT_EQ(single_mesh.centroid[e], solved.mesh.centroid[e]) << "the rug's elements come last";
  }
  const std::vector<dvec3> reference = rad::test::reference_radiosity(single_mesh);

  // Off the floor, element by element; on the floor, the power of floor and rug together.
  double error = 0.0, norm = 0.0, floor_power = 0.0, reference_floor_power = 0.0;
  for (std::size_t e = 0; e < solved.mesh.element_count(); ++e) {
    const bool on_floor = solved.mesh.element_material[e] == white &&
                          all_corners(solved.mesh, e, [](dvec3 p) { return p.z == 0.0; });
    if (on_floor) {
      floor_power += solved.mesh.area[e] * solved.radiosity[e].x;
      if (e < shared) reference_floor_power += solved.mesh.area[e] * reference[e].x;
    } else {
      const double d = solved.radiosity[e].x - reference[e].x;
      error += solved.mesh.area[e] * d * d;
      norm += solved.mesh.area[e] * reference[e].x * reference[e].x;
    }
  }
  std::printf("off-floor error %g, floor power %g vs %g\n", std::sqrt(error / norm), floor_power,
              reference_floor_power);
  // Off the floor: 0.66% measured, bound 2%.
  EXPECT_LE(std::sqrt(error / norm), 0.02);
  // The floor's power: 0.24% too little measured, bound 2% (6.3% too much while the near field
  // gave both faces of a near overlap their whole exact factor; now it gives each the part of
  // its pixels that the hemicube saw, or half the overlap where it has too few pixels to say).
  if (check_floor_power) {
    EXPECT_NEAR(floor_power / reference_floor_power, 1.0, 0.02);
  }
}

TEST(StressGeometry, CoplanarOverlappingFaces) {
  coplanar_overlap(false);
}
TEST(StressGeometry, CoplanarOverlappingFacesKeepTheFloorsPower) {
  coplanar_overlap(true);
}

// A closed box pushed into a corner of a lit room. Its faces against the walls and the floor
// must stay exactly dark; so must the walls and floor behind it. The light and the floor
// glimpse those through pixels along the junctions (F ~ 1e-4: the box's edge and the wall
// element's run along one line with different end points and rasterise differently), which
// the near field and the box's closed inside once turned into up to 0.03; the near field now
// knows them as sealed (coincident_faces.h) and drops them.
void box_in_corner(bool check_covered) {
  std::uint32_t white = 0;
  rad::Scene scene = lit_room(dvec3(2.0, 2.0, 1.5), {0.7, 0.7, 0}, {1.3, 1.3, 0}, &white);
  // A closed box (all six faces, facing out) touching the floor and the walls x = 0 and y = 0.
  // Its corners lie on the element grid, so elements are either covered or not.
  const auto box = rad::test::add_material(scene, "box", dvec3(0.6));
  const dvec3 high(0.5, 1.0, 0.75);
  rad::test::add_block_outside(scene, dvec3(0.0), high, box);
  rad::test::add_quad(scene, {0, 0, 0}, {0, high.y, 0}, {high.x, high.y, 0}, {high.x, 0, 0}, box);
  const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(scene, 0.75, 64, 1e-6);
  expect_sane(solved);
  const rad::ElementMesh& mesh = solved.mesh;
  int dark = 0, lit = 0;
  auto in_box = [&](dvec3 p) { return p.x <= high.x && p.y <= high.y && p.z <= high.z; };
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const dvec3 n = mesh.normal[e];
    // The box's faces against the walls and floor, and the walls and floor behind them.
    const bool against = mesh.element_material[e] == box ? (n.x < -0.5 || n.y < -0.5 || n.z < -0.5)
                                                         : all_corners(mesh, e, in_box);
    if (against && (check_covered || mesh.element_material[e] == box)) {
      ++dark;
      EXPECT_EQ(solved.radiosity[e].x, 0.0)
          << "element " << e << " at " << mesh.centroid[e].x << " " << mesh.centroid[e].y << " "
          << mesh.centroid[e].z << " facing " << n.x << " " << n.y << " " << n.z;
    } else {
      lit += solved.radiosity[e].x > 0.0;
    }
  }
  EXPECT_GT(dark, check_covered ? 20 : 8);
  const std::vector<dvec3> reference = rad::test::reference_radiosity(mesh);
  const double error = rad::test::relative_l2_error(mesh, solved.radiosity, reference);
  std::printf("%zu elements, %d dark, %d lit, error %g\n", mesh.element_count(), dark, lit, error);
  // 0.73% measured, bound 2%.
  EXPECT_LE(error, 0.02);
}

TEST(StressGeometry, BoxPushedIntoACorner) {
  box_in_corner(false);
}
TEST(StressGeometry, BoxPushedIntoACornerHidesTheWallsBehindIt) {
  box_in_corner(true);
}

TEST(StressGeometry, ThinWallKeepsTheFarSideDark) {
  for (double thickness : {2e-3, 2e-6}) {
    // A 2 x 1 x 1 room cut in two by a wall `thickness` thick at x = 1, lit on the left only.
    // Floor, ceiling and side walls are cut at the wall's faces, so every element lies wholly
    // on one side or inside the wall.
    rad::Scene scene;
    const auto white = rad::test::add_material(scene, "white", dvec3(0.6));
    const auto light = rad::test::add_material(scene, "light", dvec3(0.0), dvec3(10.0));
    const double left = 1.0 - 0.5 * thickness, right = 1.0 + 0.5 * thickness;
    auto slab = [&](double x0, double x1) {
      // Floor, ceiling and the two side walls between x0 and x1, facing in.
      rad::test::add_quad(scene, {x0, 0, 0}, {x1, 0, 0}, {x1, 1, 0}, {x0, 1, 0}, white);
      rad::test::add_quad(scene, {x0, 0, 1}, {x0, 1, 1}, {x1, 1, 1}, {x1, 0, 1}, white);
      rad::test::add_quad(scene, {x0, 0, 0}, {x0, 0, 1}, {x1, 0, 1}, {x1, 0, 0}, white);
      rad::test::add_quad(scene, {x0, 1, 0}, {x1, 1, 0}, {x1, 1, 1}, {x0, 1, 1}, white);
    };
    slab(0.0, left);
    slab(left, right);
    slab(right, 2.0);
    rad::test::add_quad(scene, {0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}, white);  // x = 0
    rad::test::add_quad(scene, {2, 0, 0}, {2, 0, 1}, {2, 1, 1}, {2, 1, 0}, white);  // x = 2
    rad::test::add_quad(scene, {left, 0, 0}, {left, 0, 1}, {left, 1, 1}, {left, 1, 0}, white);
    rad::test::add_quad(scene, {right, 0, 0}, {right, 1, 0}, {right, 1, 1}, {right, 0, 1}, white);
    const double z = 1.0 - 1e-3;
    rad::test::add_quad(scene, {0.3, 0.3, z}, {0.3, 0.7, z}, {0.7, 0.7, z}, {0.7, 0.3, z}, light);
    const rad::test::SolvedScene solved = rad::test::solve_with_hemicube(scene, 0.75, 64, 1e-6);
    expect_sane(solved);
    const rad::ElementMesh& mesh = solved.mesh;
    int dark = 0;
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (all_corners(mesh, e, [&](dvec3 p) { return p.x >= left + 0.25 * thickness; })) {
        ++dark;
        EXPECT_EQ(solved.radiosity[e].x, 0.0)
            << "element " << e << " at " << mesh.centroid[e].x << " " << mesh.centroid[e].y << " "
            << mesh.centroid[e].z << ", wall " << thickness;
      }
    }
    EXPECT_GT(dark, 50);
    const std::vector<dvec3> reference = rad::test::reference_radiosity(mesh);
    const double error = rad::test::relative_l2_error(mesh, solved.radiosity, reference);
    std::printf("thickness %g: %zu elements, %d dark, error %g\n", thickness, mesh.element_count(),
                dark, error);
    // 1.3% measured for both thicknesses (1.7% before the near field followed occlusion), bound
    // 2%.
    EXPECT_LE(error, 0.02);
  }
}

}  // namespace
