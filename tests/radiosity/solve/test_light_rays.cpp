// Direct light by closed form per element (radiosity/solve/light_rays.h) against references
// computed another way: the triangle's solid angle against the rectangle's closed form, a point
// light over a finely meshed plane against a dense quadrature of I cos(theta) / (pi d^2), shadows
// that cover elements wholly or in part, a directional light at incidence, and a spot's cone.
// Irradiance is in program units (radiosity/solve/lights.h): lux / pi.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/light_rays.h"
#include "radiosity/solve/lights.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;
constexpr double kPi = std::numbers::pi;

rad::ElementMesh mesh_of(const rad::Scene& scene, double max_edge) {
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  return rad::mesh_scene(scene, meshing);
}

// A size x size square centred on the origin in the plane z = 0, facing +z: material 0.
rad::Scene floor_scene(double size) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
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

rad::PunctualLight sun(dvec3 direction, double lux) {
  rad::PunctualLight light;
  light.type = rad::PunctualLight::Type::Directional;
  light.direction = glm::normalize(direction);
  light.intensity = lux;
  return light;
}

std::vector<dvec3> irradiance_of(const rad::ElementMesh& mesh,
                                 const std::vector<rad::PunctualLight>& lights,
                                 const rad::LightRayOptions& options = {}) {
  rad::LightRays rays(mesh, options);
  return rad::light_irradiance(mesh, lights, rays);
}

// The mean of f over the element: the centroid rule on 4^levels congruent sub-triangles.
double element_mean(const rad::ElementMesh& mesh, std::size_t e,
                    const std::function<double(dvec3)>& f, int levels) {
  std::function<double(dvec3, dvec3, dvec3, int)> mean = [&](dvec3 a, dvec3 b, dvec3 c, int left) {
    if (left == 0) return f((a + b + c) / 3.0);
    const dvec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    return 0.25 * (mean(a, ab, ca, left - 1) + mean(ab, b, bc, left - 1) +
                   mean(ca, bc, c, left - 1) + mean(ab, bc, ca, left - 1));
  };
  return mean(mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2), levels);
}

// Irradiance at floor point p (normal +z) from a point or spot light, program units.
double point_irradiance(const rad::PunctualLight& light, dvec3 p) {
  const dvec3 to_point = p - light.position;
  const double d = glm::length(to_point);
  return light.intensity * rad::spot_falloff(light, glm::dot(to_point / d, light.direction)) *
         rad::range_window(light, d) * (-to_point.z / d) / (kPi * d * d);
}

TEST(TriangleSolidAngle, MatchesClosedForms) {
  // An octant's triangle: an eighth of the sphere.
  EXPECT_NEAR(rad::triangle_solid_angle(dvec3(0.0), {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), kPi / 2,
              1e-14);
  // A square of side 2 s at height h over its centre, in two triangles:
  // 4 atan(s^2 / (h sqrt(h^2 + 2 s^2))).
  for (const double h : {1e-3, 0.5, 1.0, 1e3}) {
    const double s = 0.5;
    const dvec3 eye(0.0, 0.0, h), a(-s, -s, 0), b(s, -s, 0), c(s, s, 0), d(-s, s, 0);
    const double omega =
        rad::triangle_solid_angle(eye, a, b, c) + rad::triangle_solid_angle(eye, a, c, d);
    const double expected = 4.0 * std::atan(s * s / (h * std::sqrt(h * h + 2 * s * s)));
    EXPECT_NEAR(omega / expected, 1.0, 1e-12) << "height " << h;
  }
  // The winding and the eye's side do not matter; in the plane it is 0.
  EXPECT_NEAR(rad::triangle_solid_angle({0, 0, -1}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}),
              rad::triangle_solid_angle({0, 0, 1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}), 1e-15);
  EXPECT_EQ(rad::triangle_solid_angle({5, 5, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}), 0.0);
}

TEST(LightRays, PointLightOverA16kElementPlaneIsExactOnEveryElement) {
  // Issue #12's case: 1 x 1 plane, 1 cd 1 above its centre, 16,384 elements. With pixel
  // counting single elements were 35% to 165% of their closed form.
  const rad::ElementMesh mesh = mesh_of(floor_scene(1.0), 0.02);
  ASSERT_EQ(mesh.element_count(), 16384u);
  const rad::PunctualLight light = point_light({0.0, 0.0, 1.0}, 1.0);
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {light});
  double worst = 0.0, worst_exact = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    ASSERT_EQ(irradiance[e].x, irradiance[e].z);  // white light
    // The exact mean I Omega / (pi A), and independently a 256-point quadrature of the law.
    const double exact = light.intensity *
                         rad::triangle_solid_angle(light.position, mesh.corner(e, 0),
                                                   mesh.corner(e, 1), mesh.corner(e, 2)) /
                         (kPi * mesh.area[e]);
    const double quadrature = element_mean(
        mesh, e, [&](dvec3 p) { return point_irradiance(light, p); }, 4);
    worst = std::max(worst, std::abs(irradiance[e].x / quadrature - 1.0));
    worst_exact = std::max(worst_exact, std::abs(irradiance[e].x / exact - 1.0));
  }
  // The target is 2%; measured: 1e-12 against the exact mean, 2e-6 against the quadrature
  // (the quadrature's own error).
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(worst_exact, 1e-9);
}

TEST(LightRays, AnOccluderShadowsWhatItCoversAndNothingElse) {
  // A 0.4 x 0.4 roof at height 0.5 under a light at height 2 straight above the origin: its
  // shadow on the floor is the square |x|, |y| < 0.2 x 2 / 1.5. The roof faces down: its back
  // blocks, and receives nothing.
  rad::Scene scene = floor_scene(4.0);
  const auto roof = rad::test::add_material(scene, "roof", dvec3(0.5));
  rad::test::add_quad(scene, {-0.2, -0.2, 0.5}, {-0.2, 0.2, 0.5}, {0.2, 0.2, 0.5}, {0.2, -0.2, 0.5},
                      roof);
  const rad::ElementMesh mesh = mesh_of(scene, 0.1);
  const rad::PunctualLight light = point_light({0.0, 0.0, 2.0}, 3.0);
  const std::vector<dvec3> irradiance = irradiance_of(mesh, {light});
  const double shadow = 0.2 * 2.0 / 1.5;
  int dark = 0, lit = 0, partial = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 0) {
      EXPECT_EQ(irradiance[e], dvec3(0.0)) << "the roof's back faces away";
      continue;
    }
    int inside = 0;
    for (int k = 0; k < 3; ++k) {
      const dvec3 p = mesh.corner(e, k);
      inside += std::abs(p.x) < shadow && std::abs(p.y) < shadow;
    }
    const double full = light.intensity *
                        rad::triangle_solid_angle(light.position, mesh.corner(e, 0),
                                                  mesh.corner(e, 1), mesh.corner(e, 2)) /
                        (kPi * mesh.area[e]);
    if (inside == 3) {
      ++dark;
      EXPECT_EQ(irradiance[e].x, 0.0) << "element " << e << " in the shadow";
    } else if (inside == 0) {
      ++lit;
      EXPECT_NEAR(irradiance[e].x / full, 1.0, 1e-12) << "element " << e << " in the light";
    } else {
      ++partial;
      EXPECT_LT(irradiance[e].x, full) << "element " << e << " on the shadow's edge";
    }
  }
  EXPECT_GT(dark, 20);
  EXPECT_GT(lit, 1000);
  EXPECT_GT(partial, 10);
}

TEST(LightRays, AHalfCoveredElementGetsItsVisibleFraction) {
  // One floor triangle (0,0) (1,0) (0,1) under the sun straight down; a roof over x < c hides
  // the part of it where x < c, whose area is 1 - (1 - c)^2 of the triangle's.
  for (const double c : {0.29, 0.5}) {
    rad::Scene scene;
    const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
    rad::test::add_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, grey);
    const auto roof = rad::test::add_material(scene, "roof", dvec3(0.5));
    rad::test::add_quad(scene, {-1, -1, 1}, {-1, 2, 1}, {c, 2, 1}, {c, -1, 1}, roof);
    const rad::ElementMesh mesh = mesh_of(scene, 10.0);
    ASSERT_EQ(mesh.element_count(), 3u);
    const auto floor = static_cast<std::size_t>(
        std::find(mesh.element_material.begin(), mesh.element_material.end(), grey) -
        mesh.element_material.begin());
    ASSERT_LT(floor, 3u);
    const std::vector<dvec3> irradiance = irradiance_of(mesh, {sun({0, 0, -1}, kPi)});
    const double visible = (1 - c) * (1 - c);
    // 16 pieces place the edge to a fraction of the element: measured 0.2500 for 0.25 (the edge
    // between rows of pieces), 0.5625 for 0.5041.
    EXPECT_NEAR(irradiance[floor].x, visible, 0.07) << "edge at x = " << c;
    // Finer pieces converge on it, to half a row of pieces (1/64 of the side here):
    // 0.5166 measured for 0.5041.
    rad::LightRayOptions fine;
    fine.levels = 5;
    const double finer = irradiance_of(mesh, {sun({0, 0, -1}, kPi)}, fine)[floor].x;
    EXPECT_NEAR(finer, visible, 0.02);
    EXPECT_LT(std::abs(finer - visible), std::abs(irradiance[floor].x - visible) + 1e-12);
  }
}

TEST(LightRays, DirectionalLightGivesECosThetaExactly) {
  // A 2 x 2 plane tilted by 50 degrees about x under pi lux straight down: H = cos(50 deg) on
  // every element; from below, only its back is lit, which receives nothing.
  const double tilt = 50.0 * kPi / 180.0;
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  const dvec3 across(2.0, 0.0, 0.0), up_slope(0.0, 2.0 * std::cos(tilt), 2.0 * std::sin(tilt));
  const dvec3 a(-1.0, -1.0, 0.0);
  rad::test::add_quad(scene, a, a + across, a + across + up_slope, a + up_slope, grey);
  const rad::ElementMesh mesh = mesh_of(scene, 0.25);
  for (const dvec3& h : irradiance_of(mesh, {sun({0, 0, -1}, kPi)})) {
    ASSERT_NEAR(h.x, std::cos(tilt), 1e-12);
  }
  for (const dvec3& h : irradiance_of(mesh, {sun({0, 0, 1}, kPi)})) ASSERT_EQ(h, dvec3(0.0));
}

TEST(LightRays, SpotConeIsExactInsideAndFollowsTheFalloffBetween) {
  const rad::ElementMesh mesh = mesh_of(floor_scene(4.0), 0.1);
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
      least = std::min(least, std::atan(std::hypot(p.x, p.y)));
      most = std::max(most, std::atan(std::hypot(p.x, p.y)));
    }
    if (least > spot.outer_cone_angle) {
      ++outside;
      ASSERT_EQ(irradiance[e], dvec3(0.0)) << "element " << e << " outside the outer cone";
      continue;
    }
    const double expected = element_mean(
        mesh, e, [&](dvec3 p) { return point_irradiance(spot, p); }, 5);
    const double error = std::abs(irradiance[e].x / expected - 1.0);
    if (most < spot.inner_cone_angle) {
      ++inside;
      worst_inside = std::max(worst_inside, error);
    } else if (expected > 0.05) {
      ++between;
      worst_between = std::max(worst_between, error);
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(between, 50);
  EXPECT_GT(outside, 1000);
  // Inside the inner cone the falloff is 1: the exact solid angle. Between the cones the
  // falloff is sampled at 16 points per element.
  EXPECT_LT(worst_inside, 1e-5);
  EXPECT_LT(worst_between, 0.01);
}

TEST(LightRays, GlassPassesItsTransmittanceFromEitherSide) {
  // A floor under two panes of glass (transmission 1, base colour c, facing up and down), lit
  // from straight above by a sun and by a point light: the floor under both gets c^2 of the
  // light in each channel, the panes' fronts get what the panes above them pass.
  const dvec3 colour(0.5, 1.0, 0.8);
  rad::Scene scene = floor_scene(4.0);
  const auto glass = rad::test::add_material(scene, "glass", colour);
  scene.materials[glass].transmission = 1.0;
  rad::test::add_quad(scene, {-3, -3, 1}, {3, -3, 1}, {3, 3, 1}, {-3, 3, 1}, glass);  // up
  rad::test::add_quad(scene, {-3, -3, 2}, {-3, 3, 2}, {3, 3, 2}, {3, -3, 2}, glass);  // down
  const rad::ElementMesh mesh = mesh_of(scene, 1.0);
  ASSERT_FALSE(mesh.transmittance.empty());
  const std::vector<dvec3> sunlit = irradiance_of(mesh, {sun(dvec3(0, 0, -1), kPi)});
  const std::vector<dvec3> bulb_lit = irradiance_of(mesh, {point_light(dvec3(0, 0, 3), 1.0)});
  const std::vector<dvec3> unglazed =
      irradiance_of(mesh_of(floor_scene(4.0), 1.0), {point_light(dvec3(0, 0, 3), 1.0)});
  std::size_t floor = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const bool pane_facing_up = mesh.element_material[e] == glass && mesh.normal[e].z > 0.0;
    if (mesh.element_material[e] == glass && !pane_facing_up) {
      EXPECT_EQ(sunlit[e], dvec3(0.0)) << "the upper pane faces away from the light";
      continue;
    }
    const dvec3 passed = pane_facing_up ? colour : colour * colour;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sunlit[e][c], passed[c], 1e-12) << "element " << e;
    if (pane_facing_up) continue;
    // The floor's elements keep their order in the mesh with the panes after them.
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(bulb_lit[e][c], passed[c] * unglazed[floor][c], 1e-12 * unglazed[floor][c]);
    }
    ++floor;
  }
  EXPECT_EQ(floor, mesh_of(floor_scene(4.0), 1.0).element_count());
}

TEST(LightRays, RefusesLevelsOutsideTheirRange) {
  const rad::ElementMesh mesh = mesh_of(floor_scene(1.0), 1.0);
  rad::LightRayOptions options;
  options.levels = 6;
  EXPECT_THROW(rad::LightRays(mesh, options), rad::InputError);
  options.levels = -1;
  EXPECT_THROW(rad::LightRays(mesh, options), rad::InputError);
}

}  // namespace
