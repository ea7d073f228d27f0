// Patches gathered from scene triangles smaller than a patch (radiosity/mesh/patch_gathering.h):
// dense meshes get patches of about the patch size, within one material, one side of a crease
// and the size bound, with every element and its area kept; meshes of large triangles are left
// exactly as they were.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/closest_point.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/mesh/patch_gathering.h"
#include "tests/support/mesh_checks.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

using glm::dvec3;

// The inside of a unit box, each face a grid of 30 x 30 quads: 10,800 triangles of 1/30.
Scene dense_box(int cells = 30) {
  Scene scene;
  test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                       {test::add_material(scene, "wall", dvec3(0.5))}, cells);
  return scene;
}

// A closed cylinder wall of `segments` facets around the z axis, each facet `rings` quads high,
// facing inwards.
Scene cylinder(int segments, int rings) {
  Scene scene;
  const auto material = test::add_material(scene, "wall", dvec3(0.5));
  for (int s = 0; s < segments; ++s) {
    const double a0 = 2.0 * std::numbers::pi * s / segments;
    const double a1 = 2.0 * std::numbers::pi * (s + 1) / segments;
    const dvec3 p0(std::cos(a0), std::sin(a0), 0.0), p1(std::cos(a1), std::sin(a1), 0.0);
    test::add_grid_quad(scene, p1, p0, p0 + dvec3(0, 0, 1), p1 + dvec3(0, 0, 1), material, rings);
  }
  return scene;
}

MeshingOptions two_level(double max_edge, bool gather = true) {
  MeshingOptions options;
  options.max_edge = max_edge;
  options.patch_edge_ratio = 2.0;
  options.gather_patches = gather;
  return options;
}

// What every patch of a gathered mesh must be: a contiguous run of one material whose area is
// its elements', within the size bound across, its faces within the gathering angle of its
// first one, and (gathered) standing on one of its own elements.
void expect_well_formed_patches(const ElementMesh& mesh) {
  ASSERT_EQ(mesh.patch_first_element.size(), mesh.patch_count() + 1);
  ASSERT_EQ(mesh.patch_first_element.back(), mesh.element_count());
  const double smallest_cosine = std::cos(glm::radians(kGatherAngleDegrees)) - 1e-12;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const std::uint32_t first = mesh.patch_first_element[p], last = mesh.patch_first_element[p + 1];
    ASSERT_LT(first, last) << "patch " << p;
    double area = 0.0;
    dvec3 low(mesh.corner(first, 0)), high(low);
    bool stands_on_an_element = false;
    for (std::uint32_t e = first; e < last; ++e) {
      ASSERT_EQ(mesh.element_patch[e], p);
      ASSERT_EQ(mesh.element_material[e], mesh.element_material[first]) << "patch " << p;
      ASSERT_GE(glm::dot(mesh.normal[e], mesh.normal[first]), smallest_cosine) << "patch " << p;
      area += mesh.area[e];
      for (int k = 0; k < 3; ++k) {
        low = glm::min(low, mesh.corner(e, k));
        high = glm::max(high, mesh.corner(e, k));
      }
      const dvec3 centre = mesh.patch_centroid[p];
      stands_on_an_element |= glm::length(centre - closest_point_on_triangle(
                                                       centre, mesh.corner(e, 0), mesh.corner(e, 1),
                                                       mesh.corner(e, 2))) < 1e-12;
    }
    EXPECT_NEAR(mesh.patch_area[p], area, 1e-12 * area) << "patch " << p;
    if (mesh.gathered(p)) {
      EXPECT_LE(glm::length(high - low), mesh.patch_max_edge * (1 + 1e-12)) << "patch " << p;
      EXPECT_TRUE(stands_on_an_element) << "patch " << p;
      EXPECT_NEAR(glm::length(mesh.patch_normal[p]), 1.0, 1e-12);
    }
  }
}

// The elements' centroids, sorted: the same set of elements whatever their order.
std::vector<std::array<double, 3>> sorted_centroids(const ElementMesh& mesh) {
  std::vector<std::array<double, 3>> centroids;
  for (const dvec3& c : mesh.centroid) centroids.push_back({c.x, c.y, c.z});
  std::sort(centroids.begin(), centroids.end());
  return centroids;
}

TEST(PatchGathering, ADenseBoxGetsPatchesOfAboutThePatchSize) {
  const Scene scene = dense_box();
  const ElementMesh gathered = mesh_scene(scene, two_level(0.1));
  const ElementMesh separate = mesh_scene(scene, two_level(0.1, false));
  ASSERT_EQ(separate.patch_count(), scene.triangle_count()) << "one patch per small triangle";
  ASSERT_EQ(gathered.element_count(), separate.element_count());
  // A face of 1 x 1 in patches at most 0.2 across: at least 25 a face; boxes of whole grid cells
  // 0.2 across hold 4 x 4 cells at most, so about 56 a face.
  EXPECT_LT(gathered.patch_count(), 6u * 120u);
  EXPECT_GE(gathered.patch_count(), 6u * 25u);
  expect_well_formed_patches(gathered);
  EXPECT_EQ(sorted_centroids(gathered), sorted_centroids(separate));
  EXPECT_EQ(gathered.vertex_position, separate.vertex_position) << "vertices untouched";
  EXPECT_EQ(test::count_cracks(gathered), 0u);
  double total = 0.0;
  for (double a : gathered.patch_area) total += a;
  EXPECT_NEAR(total, 6.0, 1e-12);
  // The vertex adjacency follows the elements to their new places.
  for (std::uint32_t v = 0; v < gathered.vertex_count(); ++v) {
    for (std::uint32_t k = gathered.vertex_element_offset[v];
         k < gathered.vertex_element_offset[v + 1]; ++k) {
      const auto& corners = gathered.element_vertices[gathered.vertex_elements[k]];
      ASSERT_NE(std::find(corners.begin(), corners.end(), v), corners.end()) << "vertex " << v;
    }
  }
}

// What every element group must be (element_mesh.h): contiguous runs covering the elements in
// order, each inside one patch, within the element bound across and the group angle of its first
// element, of whole scene triangles that neither emit nor pass light unless alone.
void expect_well_formed_groups(const ElementMesh& mesh) {
  ASSERT_TRUE(mesh.grouped());
  ASSERT_EQ(mesh.element_group.size(), mesh.element_count());
  ASSERT_EQ(mesh.group_first_element.front(), 0u);
  ASSERT_EQ(mesh.group_first_element.back(), mesh.element_count());
  const double smallest_cosine = std::cos(glm::radians(kGroupAngleDegrees)) - 1e-12;
  for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
    const std::uint32_t first = mesh.group_first_element[g], last = mesh.group_first_element[g + 1];
    ASSERT_LT(first, last) << "group " << g;
    dvec3 low(mesh.corner(first, 0)), high(low);
    for (std::uint32_t e = first; e < last; ++e) {
      ASSERT_EQ(mesh.element_group[e], g);
      ASSERT_EQ(mesh.element_patch[e], mesh.element_patch[first]) << "group " << g;
      ASSERT_GE(glm::dot(mesh.normal[e], mesh.normal[first]), smallest_cosine) << "group " << g;
      for (int k = 0; k < 3; ++k) {
        low = glm::min(low, mesh.corner(e, k));
        high = glm::max(high, mesh.corner(e, k));
      }
      if (last - first > 1) {
        EXPECT_EQ(mesh.emission[e], dvec3(0.0)) << "group " << g;
        EXPECT_FALSE(mesh.transmissive(e)) << "group " << g;
      }
    }
    if (last - first > 1) {
      EXPECT_LE(glm::length(high - low), mesh.max_edge * (1 + 1e-12)) << "group " << g;
    }
  }
}

TEST(PatchGathering, TrianglesSmallerThanAnElementFormGroupsOfAboutTheElementSize) {
  // Faces of 30 x 30 quads (triangles of 1/30) and elements of 0.1: a group's box is at most
  // 0.1 across, so at most 0.005 of area (a square 0.071 wide), 200 a face or more; of whole
  // cells, 2 x 2 cells (8 triangles) at most. So the receivers follow the area, not the file.
  Scene scene = dense_box();
  // One face emits: its triangles stay elements of their own.
  const auto lamp = test::add_material(scene, "lamp", dvec3(0.5), dvec3(1.0));
  for (std::size_t t = 0; t < 1800; ++t) scene.triangle_material[t] = lamp;
  const ElementMesh grouped = mesh_scene(scene, two_level(0.1));
  MeshingOptions options = two_level(0.1);
  options.group_elements = false;
  const ElementMesh separate = mesh_scene(scene, options);
  EXPECT_FALSE(separate.grouped());
  expect_well_formed_groups(grouped);
  expect_well_formed_patches(grouped);
  ASSERT_EQ(grouped.element_count(), separate.element_count());
  EXPECT_EQ(sorted_centroids(grouped), sorted_centroids(separate));
  EXPECT_EQ(grouped.patch_count(), separate.patch_count()) << "the patches as they were";
  EXPECT_EQ(grouped.patch_centroid, separate.patch_centroid);
  std::size_t lamp_groups = 0, wall_groups = 0;
  for (std::uint32_t g = 0; g < grouped.group_count(); ++g) {
    const bool lamp_group = grouped.emission[grouped.group_first_element[g]] != dvec3(0.0);
    ++(lamp_group ? lamp_groups : wall_groups);
  }
  EXPECT_EQ(lamp_groups, 1800u);
  EXPECT_GE(wall_groups, 5u * 200u);
  EXPECT_LE(wall_groups, 5u * 1800u / 3u);
}

TEST(PatchGathering, ATwoSidedGroupHasABackOnEveryElement) {
  // A double-sided floor of 30 x 30 quads: its groups' backs receive as one element too, so
  // each group's elements have backs, a contiguous run of them, as its fronts are.
  Scene scene;
  const auto sheet = test::add_material(scene, "sheet", dvec3(0.5));
  scene.materials[sheet].double_sided = true;
  test::add_grid_quad(scene, dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0), sheet,
                      30);
  const ElementMesh mesh = mesh_scene(scene, two_level(0.1));
  expect_well_formed_groups(mesh);
  ASSERT_TRUE(mesh.two_sided());
  EXPECT_LT(mesh.group_count(), mesh.element_count() / 3);
  for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
    const std::uint32_t first = mesh.group_first_element[g];
    for (std::uint32_t e = first; e < mesh.group_first_element[g + 1]; ++e) {
      ASSERT_NE(mesh.side_of(e, true), ElementMesh::kNoBack) << "element " << e;
      EXPECT_EQ(mesh.side_of(e, true), mesh.side_of(first, true) + (e - first));
    }
  }
}

TEST(PatchGathering, NoPatchCrossesACreaseOrAMaterial) {
  // Walls meet at 90 degrees: no patch may take faces of two walls; a chequered floor of two
  // materials keeps them apart too.
  Scene scene = dense_box(20);
  const auto black = test::add_material(scene, "black", dvec3(0.0));
  for (std::size_t t = 0; t < scene.triangle_count(); t += 4) scene.triangle_material[t] = black;
  const ElementMesh mesh = mesh_scene(scene, two_level(0.1));
  expect_well_formed_patches(mesh);
  EXPECT_LT(mesh.patch_count(), scene.triangle_count() / 2);
}

TEST(PatchGathering, ACurveIsGatheredWithinTheAngle) {
  // 64 facets around: 5.6 degrees each, so a patch may take up to four on either side of its
  // first, but never more than 25 degrees of turn.
  const Scene scene = cylinder(64, 20);
  const ElementMesh mesh = mesh_scene(scene, two_level(0.12));
  expect_well_formed_patches(mesh);
  EXPECT_LT(mesh.patch_count(), scene.triangle_count() / 4);
  // A coarse polygon: 8 facets, 45 degrees apart, never share a patch.
  const ElementMesh octagon = mesh_scene(cylinder(8, 20), two_level(0.12));
  expect_well_formed_patches(octagon);
}

// A lumpy ball about the origin (scene_builder.h).
Scene lumpy_ball(int rings) {
  Scene scene;
  test::add_lumpy_ball(scene, rings, dvec3(0.0), test::add_material(scene, "ball", dvec3(0.5)));
  return scene;
}

TEST(PatchGathering, AGatheredPatchShootsFromOutsideTheSolidItBounds) {
  // On a curve a patch's centre lies off its surface. Put on the plane of its nearest element
  // but off the element, it lay inside the ball where the ball has dents: 65 of this ball's
  // 1,033 gathered patches shot from inside it, into it. On the element itself, none does.
  const ElementMesh mesh = mesh_scene(lumpy_ball(40), two_level(0.12));
  ASSERT_FALSE(mesh.element_solid.empty());
  expect_well_formed_patches(mesh);
  const Bvh bvh(mesh);
  const double reach = ray_reach(mesh);
  int gathered = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (!mesh.gathered(p)) continue;
    ++gathered;
    const dvec3 eye = mesh.patch_centroid[p] + 1e-6 * mesh.patch_normal[p];
    EXPECT_FALSE(inside_closed_solid(bvh, mesh, eye, reach)) << "patch " << p;
  }
  EXPECT_GT(gathered, 50);
}

TEST(PatchGathering, LargeTrianglesAreLeftExactlyAsTheyWere) {
  Scene scene;
  test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                       {test::add_material(scene, "wall", dvec3(0.5))});
  const ElementMesh gathered = mesh_scene(scene, two_level(0.1));
  const ElementMesh separate = mesh_scene(scene, two_level(0.1, false));
  EXPECT_TRUE(gathered.patch_gathered.empty());
  EXPECT_EQ(gathered.centroid, separate.centroid);
  EXPECT_EQ(gathered.element_patch, separate.element_patch);
  EXPECT_EQ(gathered.patch_centroid, separate.patch_centroid);
  EXPECT_EQ(gathered.patch_corners, separate.patch_corners);
}

TEST(PatchGathering, ASingleLevelMeshOfSmallTrianglesHasAPatchPerElementGroup) {
  // Single-level, faces of 30 x 30 quads and elements of 0.1: each patch is one element, and
  // where triangles are smaller than an element that element is a group of them, so the patches
  // (one hemicube each) follow the area as the groups do, not the 10,800 triangles. One face
  // emits: its triangles stay patches of their own.
  Scene scene = dense_box();
  const auto lamp = test::add_material(scene, "lamp", dvec3(0.5), dvec3(1.0));
  for (std::size_t t = 0; t < 1800; ++t) scene.triangle_material[t] = lamp;
  MeshingOptions options = two_level(0.1);
  options.patch_edge_ratio = 0.0;
  const ElementMesh mesh = mesh_scene(scene, options);
  options.group_elements = false;
  const ElementMesh separate = mesh_scene(scene, options);
  EXPECT_TRUE(separate.single_level()) << "a patch per triangle without the groups";
  EXPECT_FALSE(separate.grouped());
  ASSERT_EQ(separate.patch_count(), scene.triangle_count());

  EXPECT_EQ(mesh.patch_max_edge, mesh.max_edge);
  expect_well_formed_groups(mesh);
  expect_well_formed_patches(mesh);
  EXPECT_EQ(mesh.group_first_element, mesh.patch_first_element) << "each patch one group";
  ASSERT_EQ(mesh.element_count(), separate.element_count());
  EXPECT_EQ(sorted_centroids(mesh), sorted_centroids(separate));
  EXPECT_EQ(test::count_cracks(mesh), 0u);
  std::size_t lamp_patches = 0, wall_patches = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const std::uint32_t first = mesh.patch_first_element[p];
    if (mesh.emission[first] != dvec3(0.0)) {
      ++lamp_patches;
      EXPECT_EQ(mesh.patch_first_element[p + 1] - first, 1u);
      EXPECT_FALSE(mesh.gathered(p));
    } else {
      ++wall_patches;
    }
  }
  EXPECT_EQ(lamp_patches, 1800u);
  // As the groups of the two-level mesh: 200 a face or more, 3 triangles a group or more.
  EXPECT_GE(wall_patches, 5u * 200u);
  EXPECT_LE(wall_patches, 5u * 1800u / 3u);
  // On a curve of 5.6-degree facets, each a grid of small quads, a patch turns within the
  // groups' 10 degrees, not the patches' 25: from its first facet to the next one, where the
  // bound alone would let it reach the third.
  options.max_edge = 0.3;
  options.group_elements = true;
  const Scene drum = cylinder(64, 16);
  const ElementMesh curved = mesh_scene(drum, options);
  expect_well_formed_groups(curved);
  EXPECT_EQ(curved.group_first_element, curved.patch_first_element);
  EXPECT_LT(curved.patch_count(), drum.triangle_count() / 20);
}

}  // namespace
}  // namespace rad
