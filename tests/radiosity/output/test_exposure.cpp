// Automatic exposure: the weighted percentile on hand-made samples, and what counts as visible
// on a small meshed scene (in front of the eye, facing it, not emitting).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/exposure.h"
#include "radiosity/scene/view.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

TEST(Exposure, WeightedPercentileOfEqualWeights) {
  const std::vector<LuminanceSample> samples{{3.0, 1.0}, {1.0, 1.0}, {4.0, 1.0}, {2.0, 1.0}};
  EXPECT_EQ(weighted_percentile(samples, 0.0), 1.0);
  EXPECT_EQ(weighted_percentile(samples, 0.25), 1.0);
  EXPECT_EQ(weighted_percentile(samples, 0.5), 2.0);
  EXPECT_EQ(weighted_percentile(samples, 0.51), 3.0);
  EXPECT_EQ(weighted_percentile(samples, 0.9), 4.0);
  EXPECT_EQ(weighted_percentile(samples, 1.0), 4.0);
}

TEST(Exposure, WeightedPercentileFollowsTheWeights) {
  // A small bright spot (a tenth of the picture) does not set the level at the 90th percentile.
  std::vector<LuminanceSample> samples{{10.0, 1.0}};
  for (int k = 0; k < 90; ++k) samples.push_back({1.0 + 0.001 * k, 0.1});
  EXPECT_NEAR(weighted_percentile(samples, 0.9), 1.089, 1e-12);
  EXPECT_EQ(weighted_percentile(samples, 0.95), 10.0);
  EXPECT_EQ(weighted_percentile({}, 0.9), 0.0);
  EXPECT_EQ(weighted_percentile({{5.0, 0.0}}, 0.9), 0.0);
}

TEST(Exposure, MapsThePercentileToTheLevel) {
  std::vector<LuminanceSample> samples;
  for (int k = 1; k <= 10; ++k) samples.push_back({0.01 * k, 1.0});
  EXPECT_DOUBLE_EQ(exposure_for(samples), kAutoExposureLevel / 0.09);
  // A scene ten times brighter gets a tenth of the exposure: the same picture.
  for (LuminanceSample& sample : samples) sample.luminance *= 10.0;
  EXPECT_DOUBLE_EQ(exposure_for(samples), kAutoExposureLevel / 0.9);
  EXPECT_EQ(exposure_for({{0.0, 1.0}, {0.0, 2.0}}), 1.0) << "black stays at exposure 1";
  EXPECT_EQ(exposure_for({}), 1.0);
}

TEST(Exposure, LuminanceIsRec709) {
  EXPECT_DOUBLE_EQ(luminance(glm::dvec3(1.0)), 1.0);
  EXPECT_DOUBLE_EQ(luminance(glm::dvec3(0.0, 1.0, 0.0)), 0.7152);
}

// Four unit squares in the plane z = 0 seen from (0.5, 0.5, 3) looking down -z: one facing the
// eye (grey, 0.5), one facing away (3), one emitting (100), and one behind the eye at z = 4 (5).
struct Fixture {
  ElementMesh mesh;
  std::vector<glm::vec3> colors;
  View view;
};

Fixture fixture() {
  Scene scene;
  const auto front = test::add_material(scene, "front", glm::dvec3(0.5));
  const auto away = test::add_material(scene, "away", glm::dvec3(0.5));
  const auto lamp = test::add_material(scene, "lamp", glm::dvec3(0.5), glm::dvec3(1.0));
  const auto behind = test::add_material(scene, "behind", glm::dvec3(0.5));
  const glm::dvec3 step(0.0, 1.0, 0.0);
  auto square = [&](glm::dvec3 at, std::uint32_t material, bool facing_up) {
    const glm::dvec3 a = at, b = at + glm::dvec3(1, 0, 0), c = b + step, d = a + step;
    facing_up ? test::add_quad(scene, a, b, c, d, material)
              : test::add_quad(scene, a, d, c, b, material);
  };
  square({0.0, 0.0, 0.0}, front, true);
  square({0.0, -1.0, 0.0}, away, false);
  square({-1.0, 0.0, 0.0}, lamp, true);
  square({0.0, 0.0, 4.0}, behind, true);
  Fixture result;
  MeshingOptions options;
  options.max_edge = 0.5;
  result.mesh = mesh_scene(scene, options);
  const float value[] = {0.5f, 3.0f, 100.0f, 5.0f};
  result.colors.assign(result.mesh.vertex_count(), glm::vec3(0.0f));
  for (std::size_t e = 0; e < result.mesh.element_count(); ++e) {
    for (const std::uint32_t v : result.mesh.element_vertices[e]) {
      result.colors[v] = glm::vec3(value[result.mesh.element_material[e]]);
    }
  }
  result.view.position = glm::dvec3(0.5, 0.5, 3.0);
  result.view.forward = glm::dvec3(0.0, 0.0, -1.0);
  result.view.yfov = 1.2;
  result.view.zfar = 10.0;
  return result;
}

TEST(Exposure, CountsOnlyWhatFacesTheEyeInFrontAndReflects) {
  const Fixture f = fixture();
  const std::vector<LuminanceSample> samples = visible_samples(f.mesh, f.colors, f.view, 1.0);
  ASSERT_FALSE(samples.empty());
  double weight = 0.0;
  for (const LuminanceSample& sample : samples) {
    EXPECT_NEAR(sample.luminance, 0.5, 1e-6);
    weight += sample.weight;
  }
  // The front square's solid angle seen from 3 above its centre, about area / distance^2.
  EXPECT_NEAR(weight, 1.0 / 9.0, 0.01);
  EXPECT_NEAR(auto_exposure(f.mesh, f.colors, f.view, 1.0), kAutoExposureLevel / 0.5, 1e-5);
}

TEST(Exposure, NothingInViewFallsBackToEverySurfaceThatReflects) {
  Fixture f = fixture();
  f.view.forward = glm::dvec3(1.0, 0.0, 0.0);  // along the plane: nothing faces the eye
  f.view.position = glm::dvec3(10.0, 0.5, 3.0);
  // By area: front 0.5, away 3, behind 5 (a third each); the 90th percentile is 5.
  EXPECT_NEAR(auto_exposure(f.mesh, f.colors, f.view, 1.0), kAutoExposureLevel / 5.0, 1e-6);
}

TEST(Exposure, WhereEverythingEmitsTheEmittersCount) {
  // A furnace: every surface emits, so leaving the emitters out would leave nothing.
  Scene scene;
  const auto glowing = test::add_material(scene, "glowing", glm::dvec3(0.5), glm::dvec3(1.0));
  test::add_box_inside(scene, glm::dvec3(-1.0), glm::dvec3(1.0), {glowing});
  const ElementMesh mesh = mesh_scene(scene);
  const std::vector<glm::vec3> colors(mesh.vertex_count(), glm::vec3(2.0f));  // E / (1 - rho)
  View view;
  view.forward = glm::dvec3(0.0, 0.0, -1.0);
  EXPECT_NEAR(auto_exposure(mesh, colors, view, 1.0), kAutoExposureLevel / 2.0, 1e-6);
}

}  // namespace
}  // namespace rad
