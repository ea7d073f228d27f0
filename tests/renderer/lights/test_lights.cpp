// Punctual lights and the uniform sky against closed forms: the inverse square cosine law under
// a point light, the spot cone's falloff as KHR_lights_punctual defines it, E cos(theta) from a
// directional light, the range cut-off, exact shadows (through direct_irradiance, the program's
// way in: light_rays.h does the lights), and a sky seen through the opening of a
// box (the parallel-plate form factor). Irradiance is in program units (radiosity/solve/lights.h):
// lux / pi, so a light of pi candela 1 m above a surface gives it irradiance 1.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/solve/lights.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "renderer/lights/sky.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"
#include "tests/support/sky_rays.h"

namespace {

using glm::dvec3;
constexpr double kPi = std::numbers::pi;
const std::filesystem::path kTestData = RADIOSITY_TEST_DATA_DIR;

// Single-level, one element per triangle piece: the light each element gets on its own (the
// groups' pooling of it is SolveGl's and the solver's to test).
rad::ElementMesh mesh_of(const rad::Scene& scene, double max_edge) {
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  meshing.group_elements = false;
  return rad::mesh_scene(scene, meshing);
}

// A size x size square centred on the origin in the plane z = 0, facing +z.
rad::Scene floor_scene(double size, double reflectance = 0.5) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(reflectance));
  const double h = 0.5 * size;
  rad::test::add_quad(scene, {-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}, grey);
  return scene;
}

rad::PunctualLight point_light(dvec3 position, double intensity) {
  rad::PunctualLight light;
  light.position = position;
  light.intensity = intensity;
  return light;
}

// The sky's two methods (renderer/lights/sky.h): the patches' hemicube rows, and parallel passes.
enum class SkyMethod { Rows, Passes };

rad::gl::SkyOptions sky_options(SkyMethod method,
                                int directions = rad::gl::SkyOptions{}.directions) {
  rad::gl::SkyOptions options;
  options.directions = directions;
  options.row_patches = method == SkyMethod::Rows ? SIZE_MAX : 0;
  if (method == SkyMethod::Rows) options.row_triangles = SIZE_MAX;
  return options;
}

std::vector<dvec3> irradiance_of(const rad::ElementMesh& mesh,
                                 const std::vector<rad::PunctualLight>& lights,
                                 std::optional<dvec3> sky = std::nullopt,
                                 SkyMethod method = SkyMethod::Rows) {
  rad::test::shared_gl_context();
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  return rad::gl::direct_irradiance(mesh, lights, sky, rows, {}, sky_options(method));
}

// The mean of f over the element: the centroid rule on 4^5 congruent sub-triangles.
double element_mean(const rad::ElementMesh& mesh, std::size_t e,
                    const std::function<double(dvec3)>& f) {
  std::function<double(dvec3, dvec3, dvec3, int)> mean = [&](dvec3 a, dvec3 b, dvec3 c,
                                                             int levels) {
    if (levels == 0) return f((a + b + c) / 3.0);
    const dvec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    return 0.25 * (mean(a, ab, ca, levels - 1) + mean(ab, b, bc, levels - 1) +
                   mean(ca, bc, c, levels - 1) + mean(ab, bc, ca, levels - 1));
  };
  return mean(mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2), 5);
}

// Irradiance in program units at floor point p from `light` (pi candela straight above p at
// distance h gives 1): I cos(theta) / (pi d^2), with the spot falloff and the range window.
double point_irradiance(const rad::PunctualLight& light, dvec3 p) {
  const dvec3 to_point = p - light.position;
  const double d = glm::length(to_point);
  const double cos_incidence = -to_point.z / d;
  return light.intensity * rad::spot_falloff(light, glm::dot(to_point / d, light.direction)) *
         rad::range_window(light, d) * cos_incidence / (kPi * d * d);
}

struct Errors {
  double worst_element = 0.0;  // relative, elements whose centroid is within `near_radius`
  double worst_ring = 0.0;     // relative, area-weighted means over rings 0.5 wide (20+ elements)
  double total = 0.0;          // relative error of sum(H A)
};

// Compares each element's irradiance with the mean of `expected_at` over it. Rings are about
// `centre` in the plane z = 0 (the floor scenes).
Errors compare(const rad::ElementMesh& mesh, const std::vector<dvec3>& irradiance,
               const std::function<double(dvec3)>& expected_at, dvec3 centre = dvec3(0.0),
               double near_radius = INFINITY) {
  Errors errors;
  struct Ring {
    double got = 0.0, expected = 0.0;  // power
    int elements = 0;
  };
  std::map<int, Ring> rings;
  double got_total = 0.0, expected_total = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const double expected = element_mean(mesh, e, expected_at);
    const double got = irradiance[e].x;
    got_total += got * mesh.area[e];
    expected_total += expected * mesh.area[e];
    const double r = glm::length(glm::dvec2(mesh.centroid[e] - centre));
    auto& ring = rings[static_cast<int>(r / 0.5)];
    ring.got += got * mesh.area[e];
    ring.expected += expected * mesh.area[e];
    ++ring.elements;
    if (expected > 0.0 && r < near_radius) {
      errors.worst_element = std::max(errors.worst_element, std::abs(got / expected - 1.0));
    }
  }
  for (const auto& [index, ring] : rings) {
    // The last rings hold only the square's corners: a few elements, seen edge on.
    if (ring.expected > 0.0 && ring.elements >= 20) {
      errors.worst_ring = std::max(errors.worst_ring, std::abs(ring.got / ring.expected - 1.0));
    }
  }
  errors.total = std::abs(got_total / expected_total - 1.0);
  return errors;
}

TEST(Lights, PointLightAbovePlaneFollowsTheInverseSquareCosineLaw) {
  // E(r) = I h / (h^2 + r^2)^(3/2) lux, here I = pi cd and h = 1: H = 1 / (1 + r^2)^(3/2).
  const rad::Scene scene = floor_scene(8.0);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  const rad::PunctualLight light = point_light({0.1, -0.05, 1.0}, kPi);
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {light});
  const Errors errors = compare(
      mesh, irradiance, [&](dvec3 p) { return point_irradiance(light, p); }, light.position, 1.0);
  // Each element receives I x its exact solid angle (radiosity/solve/light_rays.h), so what is
  // left is the reference's own quadrature error. Measured: 5e-6 at worst per element (it was
  // 0.93% with pixels counted in a cube of item buffers), 3e-6 per ring, 3e-8 in all.
  EXPECT_LT(errors.worst_element, 1e-4);
  EXPECT_LT(errors.worst_ring, 1e-4);
  EXPECT_LT(errors.total, 1e-6);
  for (const dvec3& h : irradiance) {
    ASSERT_EQ(h.x, h.y);  // white light
    ASSERT_EQ(h.x, h.z);
  }

  // The solver starts from the first bounce rho H, counts it as emitted, and a lone plane sends
  // all of it away: B = rho H = 0.5 H at the end, and the ledger balances.
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  rad::ProgressiveSolver solver(mesh, rows, true, irradiance);
  EXPECT_NEAR(solver.unshot_fraction(), 1.0, 1e-12);
  double emitted = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    emitted += 0.5 * irradiance[e].x * mesh.area[e];
  }
  EXPECT_NEAR(solver.ledger().emitted.x / emitted, 1.0, 1e-12);
  rad::SolverOptions until;
  until.stop_unshot = 1e-9;
  EXPECT_EQ(solver.run(until), rad::StopReason::Converged);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    ASSERT_NEAR(solver.radiosity()[e].x, 0.5 * irradiance[e].x, 1e-12);
  }
  const rad::EnergyLedger& ledger = solver.ledger();
  EXPECT_NEAR(ledger.shot.x, ledger.received.x + ledger.escaped.x, 1e-9 * ledger.shot.x);
  EXPECT_NEAR(ledger.shot.x, ledger.emitted.x, 1e-6 * ledger.emitted.x);
}

TEST(Lights, SpotConeIsFullInsideZeroOutsideAndFollowsTheSpecBetween) {
  const rad::Scene scene = floor_scene(4.0);
  const rad::ElementMesh mesh = mesh_of(scene, 0.2);
  rad::PunctualLight spot = point_light({0.0, 0.0, 1.0}, kPi);
  spot.type = rad::PunctualLight::Type::Spot;
  spot.direction = {0.0, 0.0, -1.0};
  spot.inner_cone_angle = 0.3;
  spot.outer_cone_angle = 0.6;
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {spot});
  double worst_inside = 0.0, worst_between = 0.0;
  int inside = 0, between = 0, outside = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    double least = INFINITY, most = 0.0;  // corners' angles off the axis
    for (int k = 0; k < 3; ++k) {
      const dvec3 p = mesh.corner(e, k);
      const double angle = std::atan(std::hypot(p.x, p.y));
      least = std::min(least, angle);
      most = std::max(most, angle);
    }
    if (least > spot.outer_cone_angle) {
      ++outside;
      EXPECT_EQ(irradiance[e], dvec3(0.0)) << "element " << e << " outside the outer cone";
      continue;
    }
    const double expected =
        element_mean(mesh, e, [&](dvec3 p) { return point_irradiance(spot, p); });
    const double error = std::abs(irradiance[e].x / expected - 1.0);
    if (most < spot.inner_cone_angle) {
      ++inside;
      // Inside the inner cone the falloff is exactly 1: the point light's law.
      EXPECT_NEAR(element_mean(mesh, e,
                               [&](dvec3 p) {
                                 return point_irradiance(point_light(spot.position, kPi), p);
                               }) /
                      expected,
                  1.0, 1e-12);
      worst_inside = std::max(worst_inside, error);
    } else if (expected > 0.05) {
      // The falloff is read at each pixel's centre, and it changes fastest here; the faintest
      // elements at the outer edge are left to the zero test above.
      ++between;
      worst_between = std::max(worst_between, error);
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(between, 20);
  EXPECT_GT(outside, 500);
  // Inside the cone: the exact solid angle. Between, the falloff is sampled at 16 points of
  // each element. Measured: 2e-6 inside (the reference's quadrature), 0.54% between (0.38% and
  // 0.83% with counted pixels).
  EXPECT_LT(worst_inside, 1e-4);
  EXPECT_LT(worst_between, 0.01);
}

TEST(Lights, DirectionalLightOnATiltedPlaneGivesECosTheta) {
  // A 2 x 2 plane tilted by 50 degrees about x, under pi lux straight down: H = cos(50 deg).
  const double tilt = 50.0 * kPi / 180.0;
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  const dvec3 across(2.0, 0.0, 0.0), up_slope(0.0, 2.0 * std::cos(tilt), 2.0 * std::sin(tilt));
  const dvec3 a(-1.0, -1.0, 0.0);
  rad::test::add_quad(scene, a, a + across, a + across + up_slope, a + up_slope, grey);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  rad::PunctualLight sun;
  sun.type = rad::PunctualLight::Type::Directional;
  sun.direction = {0.0, 0.0, -1.0};
  sun.intensity = kPi;
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {sun});
  const Errors errors = compare(mesh, irradiance, [&](dvec3) { return std::cos(tilt); });
  // Illuminance x projected area: exact to rounding (0.25% per element with counted pixels).
  EXPECT_LT(errors.worst_element, 1e-12);
  EXPECT_LT(errors.total, 1e-12);

  // From below it meets only the plane's back, which receives nothing.
  sun.direction = {0.0, 0.0, 1.0};
  for (const dvec3& h : irradiance_of(mesh, {sun})) ASSERT_EQ(h, dvec3(0.0));
}

TEST(Lights, RangeCutsThePointLightOffWithTheSpecWindow) {
  const rad::Scene scene = floor_scene(8.0);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  rad::PunctualLight light = point_light({0.0, 0.0, 1.0}, kPi);
  light.range = 2.5;
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {light});
  int beyond = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    double nearest = INFINITY;
    for (int k = 0; k < 3; ++k) {
      nearest = std::min(nearest, glm::length(mesh.corner(e, k) - light.position));
    }
    if (nearest > light.range) {
      ++beyond;
      ASSERT_EQ(irradiance[e], dvec3(0.0)) << "element " << e << " beyond the range";
    }
  }
  EXPECT_GT(beyond, 500);
  // Inside the range, the inverse square law times the window, sampled at 16 points of each
  // element. Measured: 1e-5 at worst per element near the light's foot, 0.13% per ring (the
  // ring the window ends in), 3e-5 in all.
  const Errors errors = compare(
      mesh, irradiance, [&](dvec3 p) { return point_irradiance(light, p); }, light.position, 1.0);
  EXPECT_LT(errors.worst_element, 1e-4);
  EXPECT_LT(errors.worst_ring, 0.005);
  EXPECT_LT(errors.total, 1e-4);
}

TEST(Lights, NothingReachesTheFloorUnderABlock) {
  rad::Scene scene = floor_scene(8.0);
  const auto block = rad::test::add_material(scene, "block", dvec3(0.7));
  rad::test::add_block_outside(scene, dvec3(-1.0, -0.8, 0.0), dvec3(0.6, 1.0, 0.8), block);
  const rad::ElementMesh mesh = mesh_of(scene, 0.3);
  rad::PunctualLight sun;
  sun.type = rad::PunctualLight::Type::Directional;
  sun.direction = glm::normalize(dvec3(0.3, -0.2, -1.0));
  sun.intensity = 5.0;
  const std::vector<dvec3> irradiance =
      irradiance_of(mesh, {point_light({0.2, 0.1, 3.0}, 10.0), sun});
  int under = 0, lit = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 0) continue;  // the floor
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const dvec3 p = mesh.corner(e, k);
      inside = inside && p.x > -1.0 && p.x < 0.6 && p.y > -0.8 && p.y < 1.0;
    }
    if (inside) {
      ++under;
      EXPECT_EQ(irradiance[e], dvec3(0.0)) << "floor element " << e << " under the block";
    } else {
      lit += irradiance[e].x > 0.0;
    }
  }
  EXPECT_GT(under, 4);
  EXPECT_GT(lit, 500);
}

TEST(Sky, AnUnoccludedSurfaceReceivesExactlyTheSky) {
  const rad::Scene scene = floor_scene(2.0);
  const rad::ElementMesh mesh = mesh_of(scene, 0.5);
  const dvec3 sky(1.0, 0.5, 2.0);
  for (const SkyMethod method : {SkyMethod::Rows, SkyMethod::Passes}) {
    // Passes: the ratio estimator makes it exact whatever K, grazing directions included.
    for (const dvec3& h : irradiance_of(mesh, {}, sky, method)) ASSERT_EQ(h, sky);
  }
}

TEST(Sky, TheFloorUnderABlockSeesNoSkyThroughTheBlocksInside) {
  // The block has no bottom: the floor under it sees only the backs of its walls, which hide the
  // sky as well as fronts do. Around it the floor sees the sky, less where the block stands.
  rad::Scene scene = floor_scene(8.0);
  const auto block = rad::test::add_material(scene, "block", dvec3(0.7));
  rad::test::add_block_outside(scene, dvec3(-1.0, -0.8, 0.0), dvec3(0.6, 1.0, 0.8), block);
  const rad::ElementMesh mesh = mesh_of(scene, 0.3);
  const dvec3 sky(1.0);
  for (const SkyMethod method : {SkyMethod::Rows, SkyMethod::Passes}) {
    SCOPED_TRACE(method == SkyMethod::Rows ? "rows" : "passes");
    const std::vector<dvec3> irradiance = irradiance_of(mesh, {}, sky, method);
    int under = 0;
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (mesh.element_material[e] != 0) continue;  // the floor
      int corners_under = 0;
      for (int k = 0; k < 3; ++k) {
        const dvec3 p = mesh.corner(e, k);
        corners_under += p.x > -1.0 && p.x < 0.6 && p.y > -0.8 && p.y < 1.0;
      }
      if (corners_under == 3) {
        ++under;
        EXPECT_LT(irradiance[e].x, 1e-3) << "floor element " << e << " under the block";
      } else if (corners_under == 0) {
        EXPECT_GT(irradiance[e].x, 0.3) << "floor element " << e << " beside the block";
      }
    }
    EXPECT_GT(under, 4);
  }
}

TEST(Sky, EachElementOfAPatchGetsItsOwnSky) {
  // The same floor and block in patches of several elements, as the bake meshes by default. A
  // patch's hemicube row is its centre's view, so from the rows every element of a patch got
  // that point's sky: a patch across the block's foot lit all of its elements alike, in the
  // open or under the block, and on a curved surface patches showed as blotches. Such a mesh
  // takes the passes, each element sampling the sky itself, whatever the row limits say: against
  // rays along the same directions from the same points every floor element is within 0.05
  // (0.01 on average), and the elements of a patch differ where the block stands on part of it.
  rad::Scene scene = floor_scene(8.0);
  const auto block = rad::test::add_material(scene, "block", dvec3(0.7));
  rad::test::add_block_outside(scene, dvec3(-1.0, -0.8, 0.0), dvec3(0.6, 1.0, 0.8), block);
  rad::MeshingOptions meshing;
  meshing.max_edge = 0.3;
  meshing.patch_edge_ratio = 2.0;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  ASSERT_LT(mesh.patch_count(), mesh.element_count() / 2);
  EXPECT_FALSE(rad::gl::sky_from_rows(mesh, sky_options(SkyMethod::Rows)));
  EXPECT_TRUE(rad::gl::sky_from_rows(mesh_of(scene, 0.3), sky_options(SkyMethod::Rows)));
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {}, dvec3(1.0), SkyMethod::Rows);
  std::vector<std::uint32_t> floor;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] == 0) floor.push_back(e);
  }
  const std::vector<double> rays =
      rad::test::ray_sky_fractions(mesh, floor, rad::gl::SkyOptions{}.directions);
  double sum = 0.0;
  for (std::size_t k = 0; k < floor.size(); ++k) {
    const double off = std::abs(irradiance[floor[k]].x - rays[k]);
    EXPECT_LT(off, 0.05) << "floor element " << floor[k];
    sum += off;
  }
  EXPECT_LT(sum / floor.size(), 0.01);
  double widest = 0.0;  // the largest difference between two elements of one floor patch
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const std::uint32_t first = mesh.patch_first_element[p], last = mesh.patch_first_element[p + 1];
    if (mesh.element_material[first] != 0) continue;
    for (std::uint32_t e = first; e < last; ++e) {
      widest = std::max(widest, std::abs(irradiance[e].x - irradiance[first].x));
    }
  }
  EXPECT_GT(widest, 0.5) << "a patch half under the block";
}

// Solves the open box under `sky` by `method` and checks the floor's mean radiosity against
// rho S F, within `tolerance`. Returns the hemicubes the solve rendered beyond the sky's.
std::uint64_t check_open_box(SkyMethod method, int directions, double tolerance) {
  // The floor sees the sky only through the opening, so its mean irradiance is S F with F the
  // parallel-plate form factor to the opening (Howell C-11), and since the walls reflect
  // nothing and the floor cannot see itself, its mean radiosity stays rho S F.
  const rad::ElementMesh mesh = mesh_of(rad::test::open_box(), 0.1);
  const std::uint32_t floor = 1;
  rad::test::shared_gl_context();
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  const dvec3 sky(1.0, 2.0, 0.5);
  const std::vector<dvec3> irradiance =
      rad::gl::direct_irradiance(mesh, {}, sky, rows, {}, sky_options(method, directions));
  const std::uint64_t hemicubes = rows.hemicubes_rendered();
  rad::ProgressiveSolver solver(mesh, rows, true, irradiance);
  rad::SolverOptions until;
  until.stop_unshot = 1e-6;
  EXPECT_EQ(solver.run(until), rad::StopReason::Converged);
  dvec3 floor_power(0.0);
  double floor_area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != floor) continue;
    floor_power += mesh.area[e] * solver.radiosity()[e];
    floor_area += mesh.area[e];
  }
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(floor_power[c] / floor_area / (0.5 * sky[c] * f), 1.0, tolerance)
        << "channel " << c;
  }
  return rows.hemicubes_rendered() - hemicubes;
}

TEST(Sky, FloorOfAnOpenBoxSeesTheSkyThroughItsOpening) {
  // From the rows: the hemicube's form factors, as in
  // SolveGl.ParallelSquaresReceiveTheirFormFactor.
  EXPECT_EQ(check_open_box(SkyMethod::Rows, 0, 0.004), 0u) << "the solve reuses the sky's rows";
  // By parallel passes the floor's mean is a quadrature over the K directions, whose error
  // depends on how the set is turned (bench_sky, BENCHMARKS.md): at K = 512, -0.08% for seed 1,
  // 0.18% RMS and 0.38% at worst over seeds 1..8, so the rows' tolerance holds; at the default
  // K = 256, -0.89% for seed 1 (the worst of the eight), 0.54% RMS.
  check_open_box(SkyMethod::Passes, 512, 0.004);
  check_open_box(SkyMethod::Passes, 256, 0.015);
}

TEST(Sky, ParallelPassesCostKWhateverTheElementCount) {
  // One pass per direction, of the whole scene, for 32 elements as for 20,000.
  rad::test::shared_gl_context();
  rad::gl::SkyOptions options;
  options.directions = 48;
  std::vector<std::size_t> elements;
  for (const double edge : {0.5, 0.02}) {
    const rad::ElementMesh mesh = mesh_of(floor_scene(2.0), edge);
    std::uint64_t passes = 0;
    const std::vector<dvec3> fractions = rad::gl::sky_fractions(mesh, options, &passes);
    EXPECT_EQ(passes, 48u) << mesh.element_count() << " elements";
    for (const dvec3& f : fractions) ASSERT_EQ(f, dvec3(1.0));
    elements.push_back(mesh.element_count());
  }
  EXPECT_GT(elements[1], 100 * elements[0]);
}

// The floor's mean sky fraction in the open box, against its closed form F (Howell C-11).
double open_box_floor_error(const rad::ElementMesh& mesh, const std::vector<dvec3>& fractions) {
  double seen = 0.0, area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 1) continue;  // the floor
    seen += mesh.area[e] * fractions[e].x;
    area += mesh.area[e];
  }
  return seen / area / rad::test::parallel_opposed_rectangles(1, 1, 1) - 1.0;
}

TEST(Sky, PassesAFewAtATimeGiveExactlyTheWholeSky) {
  // The viewer's worker starts from a coarse sky of 32 directions (its first picture) and
  // renders the full one a pass at a time between shots (app/worker/worker_solve.h).
  rad::test::shared_gl_context();
  const rad::ElementMesh mesh = mesh_of(rad::test::open_box(), 0.1);
  rad::gl::SkyOptions coarse;
  coarse.directions = 32;
  rad::gl::SkyPasses first(mesh, coarse);
  first.render(first.total());
  // A Fibonacci set of 32: +4.7% for seed 1 (BENCHMARKS.md, "The sky by parallel passes").
  EXPECT_NEAR(open_box_floor_error(mesh, first.fractions()), 0.047, 0.005);

  rad::gl::SkyPasses sky(mesh);
  ASSERT_EQ(sky.total(), 256);
  for (const dvec3& f : sky.fractions()) ASSERT_EQ(f, dvec3(0.0)) << "no pass yet, no sky";
  while (!sky.complete()) sky.render(37);  // the last render has fewer left than it asks for
  EXPECT_EQ(sky.done(), 256);
  sky.render(1);  // and no more
  EXPECT_EQ(sky.done(), 256);
  EXPECT_EQ(sky.fractions(), rad::gl::sky_fractions(mesh));
}

// A sheet of bumps and hollows, z = 0.05 sin(3 pi x) sin(3 pi y) over [-1, 1]^2, of 160 x 160
// quads: 51,200 triangles about as wide as the maps' pixels at M = 256, as a sculpt's or a scan's
// are at the default M.
rad::Scene bumpy_sheet() {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  const int n = 160;
  const auto at = [&](int i, int j) {
    const double x = -1.0 + 2.0 * i / n, y = -1.0 + 2.0 * j / n;
    return dvec3(x, y, 0.05 * std::sin(3 * kPi * x) * std::sin(3 * kPi * y));
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      rad::test::add_triangle(scene, at(i, j), at(i + 1, j), at(i + 1, j + 1), grey);
      rad::test::add_triangle(scene, at(i, j), at(i + 1, j + 1), at(i, j + 1), grey);
    }
  }
  return scene;
}

TEST(Sky, ClosedSolidsBacksLeftOutChangeNoSkyAndDrawFewerTriangles) {
  // A floor with a closed box standing on it and one floating above it, a sphere-like solid of
  // many small faces besides: the maps without the backs turned away from each direction show
  // the same depths but at a few silhouette pixels, so every side sees the same sky.
  rad::test::shared_gl_context();
  rad::Scene scene = floor_scene(6.0);
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.6));
  rad::test::add_solid_box(scene, {-1.5, -1.0, 0.0}, {0.0, 0.5, 1.2}, grey);
  rad::test::add_solid_box(scene, {0.5, 0.5, 0.6}, {1.7, 1.5, 1.4}, grey);
  const rad::ElementMesh mesh = mesh_of(scene, 0.2);
  ASSERT_FALSE(mesh.element_solid.empty());
  for (const double cluster : {0.0, 1.0}) {
    SCOPED_TRACE(cluster);
    rad::gl::SkyOptions options;
    options.directions = 48;
    options.resolution = 256;
    options.cluster_pixels = cluster;
    rad::gl::SkyOptions drawn = options;
    drawn.cull_closed_backs = false;
    const std::vector<dvec3> culled = rad::gl::sky_fractions(mesh, options);
    const std::vector<dvec3> all = rad::gl::sky_fractions(mesh, drawn);
    double worst = 0.0, sum = 0.0;
    for (std::size_t s = 0; s < culled.size(); ++s) {
      const double off = std::abs(culled[s].x - all[s].x);
      worst = std::max(worst, off);
      sum += off;
    }
    EXPECT_LT(sum / culled.size(), 1e-4);
    EXPECT_LT(worst, 0.03);  // one direction's point of 48, on an element at a silhouette
  }
  // The triangles a pass draws: the floor's, and from a direction along no axis half of the
  // boxes' (three faces of each turned away; along an axis only one is, the others edge on).
  rad::gl::LightBufferOptions buffer_options;
  buffer_options.parallel_resolution = 256;
  rad::gl::LightBuffers buffers(mesh, buffer_options);
  std::size_t floor_triangles = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) floor_triangles += !mesh.in_solid(e);
  for (const dvec3 direction :
       {dvec3(0.3, -0.5, -0.8), dvec3(-0.6, 0.2, -0.77), dvec3(0.5, 0.5, 0.7)}) {
    buffers.render_parallel(glm::normalize(direction), false, true);
    EXPECT_EQ(buffers.last_pass_triangles(),
              floor_triangles + (buffers.triangles_drawn() - floor_triangles) / 2);
  }
}

TEST(Sky, ADenseCurvedSurfaceSeesTheSkyAsRaysFindIt) {
  // Against shadow rays along the same 64 directions from the same points, on 800 of the
  // sheet's elements. Each element's plane, extended to the centre of the pixel a point falls
  // in, passes above or below the neighbour that the map shows there: taking a neighbour a
  // hair above it for a shadow put the hollows' elements in their own shade, 0.20 off on
  // average and 0.47 at the 99th percentile. Now 2.8e-3 and 1.7e-2 (worst 2.3e-2), the same
  // with the maps' vertices merged per pixel-sized cube, as the default has them, or not.
  rad::test::shared_gl_context();
  const rad::Scene scene = bumpy_sheet();
  const rad::ElementMesh mesh = mesh_of(scene, 1.0);
  ASSERT_EQ(mesh.element_count(), 51'200u);
  rad::gl::SkyOptions options;
  options.directions = 64;
  options.resolution = 256;
  std::vector<dvec3> passes = rad::gl::sky_fractions(mesh, options);
  std::vector<std::uint32_t> sample;
  for (std::uint32_t e = 0; e < mesh.element_count(); e += 64) sample.push_back(e);
  const std::vector<double> rays = rad::test::ray_sky_fractions(mesh, sample, 64);
  std::vector<double> off;
  double sum = 0.0;
  for (std::size_t k = 0; k < sample.size(); ++k) {
    off.push_back(std::abs(passes[sample[k]].x - rays[k]));
    sum += off.back();
  }
  std::sort(off.begin(), off.end());
  const double mean = sum / off.size(), p99 = off[off.size() * 99 / 100];
  EXPECT_LT(mean, 1e-2);
  EXPECT_LT(p99, 8e-2);
}

TEST(Sky, PassesDrawnAndSampledApartOrInManyDrawsGiveTheSameSky) {
  // The viewer's worker draws each pass under its driver lock and samples it outside, and lets
  // the window draw between a pass's draws of kTrianglesPerDraw triangles and while it waits for
  // the rasteriser: the same sky, bit for bit, as one render() of single draws.
  rad::test::shared_gl_context();
  rad::Scene scene = floor_scene(2.0);
  rad::test::add_block_outside(scene, dvec3(-0.3, -0.3, 0.0), dvec3(0.3, 0.3, 0.5),
                               rad::test::add_material(scene, "block", dvec3(0.5)));
  const rad::ElementMesh mesh = mesh_of(scene, 0.008);
  ASSERT_GT(mesh.element_count(), 2 * rad::gl::LightBufferOptions::kTrianglesPerDraw);
  rad::gl::SkyOptions options;
  options.directions = 6;
  options.resolution = 256;
  options.cluster_pixels = 0.0;  // every element drawn, so that a pass takes several draws
  const std::vector<dvec3> whole = rad::gl::sky_fractions(mesh, options);

  int between = 0;
  options.between_draws = [&] { ++between; };
  rad::gl::SkyPasses sky(mesh, options);
  while (!sky.complete()) {
    sky.draw_next();
    EXPECT_THROW(sky.draw_next(), std::logic_error) << "the pass drawn is not sampled yet";
    sky.sample_drawn();
    sky.sample_drawn();  // nothing drawn to sample: nothing happens
  }
  EXPECT_EQ(sky.done(), 6);
  const auto draws_per_pass =
      (mesh.element_count() + rad::gl::LightBufferOptions::kTrianglesPerDraw - 1) /
      rad::gl::LightBufferOptions::kTrianglesPerDraw;
  // One call between each two draws, and any while the read-back waits for the rasteriser.
  EXPECT_GE(between, 6 * static_cast<int>(draws_per_pass - 1));
  EXPECT_EQ(sky.fractions(), whole);
  int shaded = 0;
  for (const dvec3& f : whole) shaded += f.x < 0.9;
  EXPECT_GT(shaded, 100) << "the block shades the floor round it";
}

TEST(Sky, ParallelPassesAreTheSameForASeedAndTurnWithIt) {
  rad::test::shared_gl_context();
  const rad::ElementMesh mesh = mesh_of(rad::test::open_box(), 0.1);
  rad::gl::SkyOptions options;
  options.directions = 64;
  const std::vector<dvec3> first = rad::gl::sky_fractions(mesh, options);
  EXPECT_EQ(rad::gl::sky_fractions(mesh, options), first);
  options.seed = 2;
  EXPECT_NE(rad::gl::sky_fractions(mesh, options), first);
  // The directions themselves: unit, and spread evenly (their mean is near the centre).
  const std::vector<dvec3> directions = rad::gl::sky_directions(512, 7);
  dvec3 mean(0.0);
  for (const dvec3& w : directions) {
    ASSERT_NEAR(glm::length(w), 1.0, 1e-12);
    mean += w / 512.0;
  }
  EXPECT_LT(glm::length(mean), 1e-2);
  EXPECT_EQ(rad::gl::sky_directions(512, 7), directions);
}

TEST(Lights, LoadedFromTheGltfExtensionWithItsDefaults) {
  const rad::Scene scene = rad::load_gltf(kTestData / "lights.gltf");
  ASSERT_EQ(scene.lights.size(), 3u);
  const rad::PunctualLight& bulb = scene.lights[0];
  EXPECT_EQ(bulb.type, rad::PunctualLight::Type::Point);
  EXPECT_EQ(bulb.color, dvec3(1.0));
  EXPECT_EQ(bulb.intensity, 1.0);
  EXPECT_EQ(bulb.range, 0.0);                                            // infinite
  EXPECT_NEAR(glm::length(bulb.position - dvec3(2, 2, 3)), 0.0, 1e-12);  // through its parent
  const rad::PunctualLight& spot = scene.lights[1];
  EXPECT_EQ(spot.type, rad::PunctualLight::Type::Spot);
  EXPECT_EQ(spot.name, "Stage");
  EXPECT_EQ(spot.color, dvec3(1.0, 0.5, 0.25));
  EXPECT_EQ(spot.intensity, 20.0);
  EXPECT_EQ(spot.range, 8.0);
  EXPECT_EQ(spot.inner_cone_angle, 0.0);
  EXPECT_EQ(spot.outer_cone_angle, 0.5);
  EXPECT_NEAR(glm::length(spot.position - dvec3(0, 4, 0)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(spot.direction - dvec3(0, -1, 0)), 0.0, 1e-12);
  const rad::PunctualLight& sun = scene.lights[2];
  EXPECT_EQ(sun.type, rad::PunctualLight::Type::Directional);
  EXPECT_EQ(sun.intensity, 3.0);
  EXPECT_NEAR(glm::length(sun.direction - dvec3(0, -1, 0)), 0.0, 1e-12);  // scale ignored

  // Lit by them alone, the floor gets the spot's colour over the sun's 3 lux: everywhere at
  // least 3 / pi, more in red than in blue under the spot.
  const rad::ElementMesh mesh = mesh_of(scene, 1.0);
  const std::vector<dvec3> irradiance = irradiance_of(mesh, scene.lights);
  for (const dvec3& h : irradiance) ASSERT_GT(h.z, 3.0 / kPi * 0.99);
}

}  // namespace
