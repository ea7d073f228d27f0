// Two-sided surfaces (glTF's doubleSided; issue #12 item 1): each side of a double-sided
// element receives and reflects on its own. A double-sided plate between a light above and one
// below gets on each side rho x (what that side's light gives it), against closed forms: point
// lights by exact solid angle (rho I Omega / (pi A)), a sun from below (E cos / pi on the back),
// emitting squares through the hemicube (rho E F of parallel opposed squares), and the sky
// (rho S on both sides of a plate in the open). In a closed box with a double-sided pane no
// light is lost on the pane's back: the energy ledger balances and the box is a furnace,
// B = E / (1 - rho) on every side. A block on a double-sided floor seals the floor's front
// only, and vertex colours carry both sides.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/coincident_faces.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/vertex_colors.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;
constexpr double kPi = std::numbers::pi;

// A size x size square centred on the origin at height z, facing +z (front) and -z (back).
void add_plate(rad::Scene& scene, double size, double z, std::uint32_t material) {
  const double h = 0.5 * size;
  rad::test::add_quad(scene, {-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}, material);
}

// The same square facing -z only.
void add_plate_facing_down(rad::Scene& scene, double size, double z, std::uint32_t material) {
  const double h = 0.5 * size;
  rad::test::add_quad(scene, {-h, -h, z}, {-h, h, z}, {h, h, z}, {h, -h, z}, material);
}

std::uint32_t add_double_sided(rad::Scene& scene, dvec3 reflectance, dvec3 emission = dvec3(0)) {
  const std::uint32_t m = rad::test::add_material(scene, "two-sided", reflectance, emission);
  scene.materials[m].double_sided = true;
  return m;
}

rad::ElementMesh mesh_of(const rad::Scene& scene, double max_edge) {
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  return rad::mesh_scene(scene, meshing);
}

// The area-weighted mean of `values` (per side) over the fronts or the backs of the elements of
// `material`.
double side_mean(const rad::ElementMesh& mesh, const std::vector<dvec3>& values,
                 std::uint32_t material, bool back) {
  double weighted = 0.0, area = 0.0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != material) continue;
    const std::uint32_t side = mesh.side_of(e, back);
    if (side == rad::ElementMesh::kNoBack) return 0.0;
    weighted += mesh.area[e] * values[side].x;
    area += mesh.area[e];
  }
  return weighted / area;
}

// Solid angle of a size x size square seen from a point on its axis at distance h.
double square_solid_angle(double size, double h) {
  return 4.0 * std::asin(size * size / (size * size + 4.0 * h * h));
}

rad::PunctualLight point_light(dvec3 position, double intensity) {
  rad::PunctualLight light;
  light.position = position;
  light.intensity = intensity;
  return light;
}

rad::gl::HemicubeOptions hemicube(int resolution = 128) {
  rad::gl::HemicubeOptions options;
  options.resolution = resolution;
  options.random_rotation = true;
  return options;
}

TEST(TwoSided, TheSidesAreNumberedAfterTheElementsOnlyWhereAMaterialIsDoubleSided) {
  rad::Scene scene;
  const auto one = rad::test::add_material(scene, "one-sided", dvec3(0.5));
  const auto two = add_double_sided(scene, dvec3(0.5));
  add_plate(scene, 1.0, 0.0, one);
  add_plate(scene, 1.0, 1.0, two);
  const rad::ElementMesh mesh = mesh_of(scene, 0.3);
  std::size_t two_sided = 0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    const std::uint32_t back = mesh.side_of(e, true);
    if (mesh.element_material[e] == one) {
      EXPECT_EQ(back, rad::ElementMesh::kNoBack);
      continue;
    }
    ++two_sided;
    ASSERT_NE(back, rad::ElementMesh::kNoBack);
    EXPECT_EQ(mesh.side_element(back), e);
    EXPECT_EQ(mesh.side_normal(back), -mesh.normal[e]);
    // A side belongs to the shooter made of its patch's matching sides.
    const std::uint32_t shooter = mesh.side_shooter(back);
    EXPECT_EQ(mesh.shooter_patch(shooter), mesh.element_patch[e]);
    const auto [first, last] = mesh.shooter_sides(shooter);
    EXPECT_TRUE(first <= back && back < last);
  }
  EXPECT_EQ(mesh.side_count(), mesh.element_count() + two_sided);
  EXPECT_EQ(mesh.shooter_count(), mesh.patch_count() + mesh.back_patch.size());

  // Without a double-sided material nothing is added.
  scene.materials[two].double_sided = false;
  const rad::ElementMesh one_sided = mesh_of(scene, 0.3);
  EXPECT_EQ(one_sided.side_count(), one_sided.element_count());
  EXPECT_EQ(one_sided.shooter_count(), one_sided.patch_count());
  EXPECT_TRUE(one_sided.element_back.empty() && one_sided.patch_back.empty());
}

// The target of the issue: a double-sided plate between a light above and a light below, lit on
// both sides, each side's mean within 2% of rho I Omega / (pi A) (light_rays.h gives it to
// round-off: the solid angles are exact).
TEST(TwoSided, APlateBetweenTwoPointLightsIsLitOnBothSides) {
  rad::test::shared_gl_context();
  constexpr double kSize = 1.0, kRho = 0.5;
  rad::Scene scene;
  const auto plate = add_double_sided(scene, dvec3(kRho));
  add_plate(scene, kSize, 0.0, plate);
  const double above = 1.0, below = 0.6, i_above = 3.0, i_below = 5.0;
  scene.lights = {point_light({0, 0, above}, i_above), point_light({0, 0, -below}, i_below)};
  const rad::ElementMesh mesh = mesh_of(scene, 0.2);
  ASSERT_EQ(mesh.side_count(), 2 * mesh.element_count());

  rad::gl::HemicubeFormFactors rows(mesh, hemicube());
  std::vector<dvec3> irradiance =
      rad::gl::direct_irradiance(mesh, scene.lights, std::nullopt, rows);
  ASSERT_EQ(irradiance.size(), mesh.side_count());
  rad::ProgressiveSolver solver(mesh, rows, true, irradiance);
  rad::SolverOptions until;
  until.stop_unshot = 1e-9;
  solver.run(until);

  const double area = kSize * kSize;
  const double top = kRho * i_above * square_solid_angle(kSize, above) / (kPi * area);
  const double bottom = kRho * i_below * square_solid_angle(kSize, below) / (kPi * area);
  const double got_top = side_mean(mesh, solver.radiosity(), plate, false);
  const double got_bottom = side_mean(mesh, solver.radiosity(), plate, true);
  // Measured: both to 7e-16 (exact solid angles; a flat plate sees nothing of itself).
  EXPECT_NEAR(got_top, top, 0.02 * top);
  EXPECT_NEAR(got_bottom, bottom, 0.02 * bottom);
  EXPECT_NEAR(got_top, top, 1e-9 * top);
  EXPECT_NEAR(got_bottom, bottom, 1e-9 * bottom);
}

// A sun shining up from below at 60 degrees off the normal lights the back alone, with
// E cos(theta) / pi (radiosity/solve/lights.h's units).
TEST(TwoSided, ASunFromBelowLightsTheBackOfAPlate) {
  rad::test::shared_gl_context();
  rad::Scene scene;
  const auto plate = add_double_sided(scene, dvec3(0.5));
  add_plate(scene, 1.0, 0.0, plate);
  rad::PunctualLight sun;
  sun.type = rad::PunctualLight::Type::Directional;
  sun.intensity = 2.0;
  sun.direction = glm::normalize(dvec3(std::sqrt(3.0), 0.0, 1.0));  // 60 degrees off +z
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  rad::gl::HemicubeFormFactors rows(mesh, hemicube());
  const std::vector<dvec3> irradiance = rad::gl::direct_irradiance(mesh, {sun}, std::nullopt, rows);
  const double expected = sun.intensity * 0.5 / kPi;
  EXPECT_NEAR(side_mean(mesh, irradiance, plate, true), expected, 1e-12);
  EXPECT_EQ(side_mean(mesh, irradiance, plate, false), 0.0);
}

// The same with emitting squares, one above facing down and one below facing up, whose light
// reaches the plate through the hemicube: each side gets rho E F(plate -> its emitter), F of
// parallel opposed squares (Howell C-11).
TEST(TwoSided, APlateBetweenTwoEmittersIsLitOnBothSidesThroughTheHemicube) {
  constexpr double kSize = 1.0, kGap = 0.5, kRho = 0.5, kUpper = 1.0, kLower = 2.0;
  rad::test::shared_gl_context();
  rad::Scene scene;
  const auto plate = add_double_sided(scene, dvec3(kRho));
  const auto upper = rad::test::add_material(scene, "upper", dvec3(0.0), dvec3(kUpper));
  const auto lower = rad::test::add_material(scene, "lower", dvec3(0.0), dvec3(kLower));
  add_plate(scene, kSize, 0.0, plate);
  add_plate_facing_down(scene, kSize, kGap, upper);
  add_plate(scene, kSize, -kGap, lower);
  const rad::ElementMesh mesh = mesh_of(scene, 0.125);

  for (const bool single_draw : {false, true}) {
    rad::gl::HemicubeOptions options = hemicube();
    options.single_draw = single_draw;
    rad::gl::HemicubeFormFactors form_factors(mesh, options);
    rad::ProgressiveSolver solver(mesh, form_factors, true);
    rad::SolverOptions until;
    until.stop_unshot = 1e-6;
    solver.run(until);
    const double factor = rad::test::parallel_opposed_rectangles(kSize, kSize, kGap);
    const double got_top = side_mean(mesh, solver.radiosity(), plate, false);
    const double got_bottom = side_mean(mesh, solver.radiosity(), plate, true);
    // Measured: 0.14% and 0.14% off, with either way of drawing.
    EXPECT_NEAR(got_top, kRho * kUpper * factor, 0.02 * kRho * kUpper * factor) << single_draw;
    EXPECT_NEAR(got_bottom, kRho * kLower * factor, 0.02 * kRho * kLower * factor) << single_draw;
  }
}

// A double-sided plate in the open under a uniform sky: both sides see all of it, by either of
// the sky's methods (the patches' rows, the parallel passes).
TEST(TwoSided, APlateUnderTheSkyIsLitOnBothSides) {
  rad::test::shared_gl_context();
  constexpr double kRho = 0.5, kSky = 2.0;
  rad::Scene scene;
  const auto plate = add_double_sided(scene, dvec3(kRho));
  add_plate(scene, 1.0, 0.0, plate);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  for (const bool from_rows : {true, false}) {
    rad::gl::SkyOptions sky;
    sky.row_patches = from_rows ? SIZE_MAX : 0;
    sky.directions = 64;
    rad::gl::HemicubeFormFactors rows(mesh, hemicube());
    const std::vector<dvec3> irradiance =
        rad::gl::direct_irradiance(mesh, {}, dvec3(kSky), rows, {}, sky);
    ASSERT_EQ(irradiance.size(), mesh.side_count());
    for (std::size_t s = 0; s < mesh.side_count(); ++s) {
      EXPECT_NEAR(irradiance[s].x, kSky, 1e-9) << "side " << s << (from_rows ? " rows" : " passes");
    }
    rad::ProgressiveSolver solver(mesh, rows, true, irradiance);
    EXPECT_NEAR(side_mean(mesh, solver.radiosity(), plate, false), kRho * kSky, 1e-9);
    EXPECT_NEAR(side_mean(mesh, solver.radiosity(), plate, true), kRho * kSky, 1e-9);
  }
}

// The furnace with a double-sided pane inside a closed box: every side emits 1 and reflects
// 0.5, so B = 2 on every side, both of the pane's included, and no light leaves: what lands on
// the pane's back is received there, not lost (a one-sided pane would swallow it).
TEST(TwoSided, AClosedBoxWithADoubleSidedPaneIsAFurnaceAndItsLedgerBalances) {
  rad::test::shared_gl_context();
  constexpr double kRho = 0.5, kEmission = 1.0;
  rad::Scene scene;
  const auto walls = rad::test::add_material(scene, "walls", dvec3(kRho), dvec3(kEmission));
  const auto pane = add_double_sided(scene, dvec3(kRho), dvec3(kEmission));
  rad::test::add_box_inside(scene, dvec3(-1.0), dvec3(1.0), {walls}, 2);
  add_plate(scene, 1.0, 0.1, pane);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  rad::gl::HemicubeFormFactors form_factors(mesh, hemicube());
  rad::ProgressiveSolver solver(mesh, form_factors, true);
  rad::SolverOptions until;
  until.stop_unshot = 1e-4;
  solver.run(until);

  const rad::EnergyLedger& ledger = solver.ledger();
  double unshot = 0.0;
  for (std::size_t s = 0; s < mesh.side_count(); ++s) {
    unshot += solver.unshot()[s].x * mesh.area[mesh.side_element(s)];
  }
  // emitted + reflected = shot + unshot, shot = received + escaped, and nothing escapes.
  EXPECT_NEAR(ledger.emitted.x + ledger.reflected.x, ledger.shot.x + unshot, 1e-9 * ledger.shot.x);
  EXPECT_NEAR(ledger.shot.x, ledger.received.x + ledger.escaped.x, 1e-9 * ledger.shot.x);
  // Measured: 6e-18 of the shot power (round-off).
  EXPECT_LT(std::abs(ledger.escaped.x), 1e-6 * ledger.shot.x);

  const double expected = kEmission / (1.0 - kRho);
  const std::vector<dvec3> b = solver.radiosity_with_ambient();
  // Measured: the pane's front 0.009% off, its back 0.07%, the walls 0.003%.
  EXPECT_NEAR(side_mean(mesh, b, pane, false), expected, 0.01 * expected);
  EXPECT_NEAR(side_mean(mesh, b, pane, true), expected, 0.01 * expected);
  EXPECT_NEAR(side_mean(mesh, b, walls, false), expected, 0.01 * expected);
}

// A block standing on a double-sided floor seals the floor's front under it (the block's inside
// is a solid's), and only the front: the floor's back under it faces down into the open, where
// it lies over the block's bottom, facing the same way, and shares that overlap with it. The
// floor is a grid of unit cells and the block stands on one, so that each floor element under it
// is covered by one of its bottom's.
TEST(TwoSided, ABlockSealsTheFrontOfADoubleSidedFloorUnderItNotItsBack) {
  rad::Scene scene;
  const auto floor = add_double_sided(scene, dvec3(0.5));
  const auto block = rad::test::add_material(scene, "block", dvec3(0.5));
  rad::test::add_grid_quad(scene, {-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}, floor, 4);
  rad::test::add_block_outside(scene, dvec3(0.0), dvec3(1.0), block);
  rad::test::add_quad(scene, {0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}, block);  // its bottom
  rad::MeshingOptions meshing;
  meshing.max_edge = 1.5;  // above a cell's diagonal: one element per triangle
  meshing.gather_patches = false;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  const rad::CoincidentFaces faces = rad::find_coincident_faces(mesh);
  ASSERT_EQ(faces.sealed.size(), mesh.side_count());
  int under = 0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != floor) continue;
    const dvec3 c = mesh.centroid[e];
    const bool inside = c.x > 0.0 && c.x < 1.0 && c.y > 0.0 && c.y < 1.0;
    under += inside;
    EXPECT_EQ(faces.sealed[e], inside) << e;
    EXPECT_EQ(faces.own_share[e], 1.0) << e;
    EXPECT_FALSE(faces.sealed[mesh.side_of(e, true)]) << e;
    EXPECT_EQ(faces.own_share[mesh.side_of(e, true)], inside ? 0.5 : 1.0) << e;
  }
  EXPECT_EQ(under, 2);
}

// Vertex colours carry both sides: all the fronts', then all the backs'.
TEST(TwoSided, VertexColoursCarryTheBacksAfterTheFronts) {
  rad::Scene scene;
  const auto plate = add_double_sided(scene, dvec3(0.5));
  add_plate(scene, 1.0, 0.0, plate);
  const rad::ElementMesh mesh = mesh_of(scene, 0.5);
  std::vector<dvec3> values(mesh.side_count());
  for (std::size_t s = 0; s < values.size(); ++s) values[s] = dvec3(mesh.is_back(s) ? 3.0 : 1.0);
  const std::vector<glm::vec3> colors = rad::element_to_vertex_colors(mesh, values);
  ASSERT_EQ(colors.size(), rad::vertex_color_count(mesh));
  ASSERT_EQ(colors.size(), 2 * mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    EXPECT_EQ(colors[v], glm::vec3(1.0f));
    EXPECT_EQ(colors[mesh.vertex_count() + v], glm::vec3(3.0f));
  }
}

}  // namespace
