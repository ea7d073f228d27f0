// The clusters of a gathered patch's elements (radiosity/form_factors/gathered_patch_tree.h):
// every element counted once, whatever the reach, and the far clusters' point factors against
// the element-by-element sum the near field used before.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/gathered_patch_tree.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

using glm::dvec3;

// The inside of a unit box, each face a grid of 24 x 24 quads, its small triangles gathered.
ElementMesh dense_box() {
  Scene scene;
  test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                       {test::add_material(scene, "wall", dvec3(0.5))}, 24);
  MeshingOptions options;
  options.max_edge = 0.1;
  options.patch_edge_ratio = 4.0;
  return mesh_scene(scene, options);
}

TEST(GatheredPatchTree, CoversEveryElementOnceAtAnyReach) {
  const ElementMesh mesh = dense_box();
  std::size_t gathered = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (!mesh.gathered(p)) continue;
    ++gathered;
    const GatheredPatchTree tree(mesh, p);
    const std::uint32_t first = mesh.patch_first_element[p];
    const std::uint32_t count = mesh.patch_first_element[p + 1] - first;
    for (double reach : {0.0, 0.5, 1.5, 1e9}) {
      std::vector<int> seen(count, 0);
      double area = 0.0;
      int far_calls = 0;
      tree.visit(
          mesh.patch_centroid[p] + dvec3(0.1, 0.2, 0.3), 0.05, reach,
          [&](double cluster_area, dvec3, dvec3 normal) {
            area += cluster_area;
            ++far_calls;
            EXPECT_NEAR(glm::length(normal), 1.0, 1e-12);
          },
          [&](std::uint32_t e) {
            ASSERT_GE(e, first);
            ASSERT_LT(e, first + count);
            ++seen[e - first];
            area += mesh.area[e];
          });
      EXPECT_NEAR(area, mesh.patch_area[p], 1e-12 * mesh.patch_area[p]);
      for (int times : seen) EXPECT_LE(times, 1);
      if (reach == 0.0) {
        EXPECT_EQ(far_calls, 1);  // the whole patch as one point
      }
      if (reach == 1e9) {
        EXPECT_EQ(far_calls, 0);
        for (int times : seen) EXPECT_EQ(times, 1);
      }
    }
  }
  EXPECT_GT(gathered, 6u);
}

// F(patch -> receiver) as point factors from every element (as before the tree), against the
// tree's, which takes far clusters as points, at the reach the near field opens them at
// (NearFieldCorrection::kClusterReach x 1.5).
TEST(GatheredPatchTree, FarClustersAsPointsKeepThePatchFactor) {
  const ElementMesh mesh = dense_box();
  constexpr double kReach = 1.5;
  auto point_factor = [](dvec3 point, dvec3 normal, const std::vector<dvec3>& to) {
    const std::vector<dvec3> above = clip_polygon_to_hemisphere(point, normal, to);
    return above.size() >= 3 ? point_to_polygon_form_factor(point, normal, above) : 0.0;
  };
  int compared = 0;
  double worst = 0.0, difference = 0.0, total = 0.0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (!mesh.gathered(p)) continue;
    const GatheredPatchTree tree(mesh, p);
    for (std::uint32_t r = 0; r < mesh.element_count(); r += 37) {
      if (mesh.element_patch[r] == p) continue;
      const std::vector<dvec3> to{mesh.corner(r, 0), mesh.corner(r, 1), mesh.corner(r, 2)};
      const dvec3 normal = mesh.normal[r];
      auto facing = [&](dvec3 point) { return glm::dot(normal, mesh.centroid[r] - point) < 0.0; };
      double each = 0.0;
      for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1];
           ++e) {
        if (facing(mesh.centroid[e])) {
          each += mesh.area[e] * point_factor(mesh.centroid[e], mesh.normal[e], to);
        }
      }
      double clustered = 0.0;
      tree.visit(
          mesh.centroid[r], 0.0, kReach,
          [&](double area, dvec3 centroid, dvec3 cluster_normal) {
            if (facing(centroid)) clustered += area * point_factor(centroid, cluster_normal, to);
          },
          [&](std::uint32_t e) {
            if (facing(mesh.centroid[e])) {
              clustered += mesh.area[e] * point_factor(mesh.centroid[e], mesh.normal[e], to);
            }
          });
      if (each <= 0.0) continue;
      worst = std::max(worst, std::abs(clustered - each) / each);
      difference += std::abs(clustered - each);
      total += each;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  // Single receivers far below the patch's plane get a sliver whose share can be far off, but
  // the near field's pairs in all move by 2.0% (0.56% at twice the reach).
  EXPECT_LT(difference / total, 0.025) << "worst single receiver off by " << worst;
}

}  // namespace
}  // namespace rad
