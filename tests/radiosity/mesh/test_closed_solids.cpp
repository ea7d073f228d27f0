// Closed solids (radiosity/mesh/closed_solids.h): which parts of a mesh enclose a volume with
// their fronts facing out, and whether a point lies inside one.
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// Single-level, a patch per triangle piece even where triangles are smaller than an element.
rad::ElementMesh mesh_of(const rad::Scene& scene, double max_edge = 0.4) {
  rad::MeshingOptions options;
  options.max_edge = max_edge;
  options.group_elements = false;
  return rad::mesh_scene(scene, options);
}

std::size_t in_solids(const rad::ElementMesh& mesh) {
  std::size_t count = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) count += mesh.in_solid(e);
  return count;
}

TEST(ClosedSolids, AWholeBoxIsASolidAndAFloorIsNot) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_quad(scene, {-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}, grey);
  rad::test::add_solid_box(scene, {0, 0, 0.1}, {1, 1, 1.1}, grey);
  // Split into many elements by the bound, each face's vertices apart from its neighbours' at
  // the box's edges (the 90-degree crease is past the welding's angle).
  const rad::ElementMesh mesh = mesh_of(scene);
  ASSERT_EQ(mesh.element_solid.size(), mesh.element_count());
  std::set<std::uint32_t> solids;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const bool box = mesh.centroid[e].z > 0.05;
    EXPECT_EQ(mesh.in_solid(e), box) << e;
    if (box) solids.insert(mesh.element_solid[e]);
  }
  EXPECT_EQ(solids, (std::set<std::uint32_t>{0}));
}

TEST(ClosedSolids, AnOpenBoxAnInsideOutBoxAndGlassAreNone) {
  rad::Scene open;
  const auto grey = rad::test::add_material(open, "grey", dvec3(0.5));
  rad::test::add_block_outside(open, {0, 0, 0}, {1, 1, 1}, grey);  // no bottom
  EXPECT_TRUE(mesh_of(open).element_solid.empty());

  rad::Scene inside_out;  // closed, but facing in: a room, whose free space is inside
  rad::test::add_box_inside(inside_out, {0, 0, 0}, {1, 1, 1},
                            {rad::test::add_material(inside_out, "grey", dvec3(0.5))});
  EXPECT_TRUE(mesh_of(inside_out).element_solid.empty());

  rad::Scene glass;  // its backs show through it
  rad::Material pane;
  pane.name = "glass";
  pane.base_color = dvec3(1.0);
  pane.transmission = 0.9;
  glass.materials.push_back(pane);
  rad::test::add_solid_box(glass, {0, 0, 0}, {1, 1, 1}, 0);
  EXPECT_TRUE(mesh_of(glass).element_solid.empty());
}

TEST(ClosedSolids, AFaceLaidTwiceOrTurnedOpensTheBox) {
  rad::Scene doubled;
  const auto grey = rad::test::add_material(doubled, "grey", dvec3(0.5));
  rad::test::add_solid_box(doubled, {0, 0, 0}, {1, 1, 1}, grey);
  rad::test::add_quad(doubled, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, grey);  // the top again
  EXPECT_TRUE(mesh_of(doubled).element_solid.empty());

  rad::Scene turned;
  rad::test::add_material(turned, "grey", dvec3(0.5));
  rad::test::add_block_outside(turned, {0, 0, 0}, {1, 1, 1}, 0);
  rad::test::add_quad(turned, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, 0);  // bottom facing in
  EXPECT_TRUE(mesh_of(turned).element_solid.empty());
}

TEST(ClosedSolids, CornersComputedTwiceStillClose) {
  // A seam whose two copies of a vertex differ in the last bits (as sin(2 pi) is not 0).
  rad::Scene scene;
  rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, 0);
  scene.corner_position[0] += dvec3(1e-14, -1e-14, 0.0);
  const rad::ElementMesh mesh = mesh_of(scene);
  EXPECT_EQ(in_solids(mesh), mesh.element_count());
}

TEST(ClosedSolids, TwoBoxesAreTwoSolidsAndAPointKnowsWhichItIsIn) {
  rad::Scene scene;
  rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, 0);
  rad::test::add_solid_box(scene, {2, 0, 0}, {3, 1, 1}, 0);
  const rad::ElementMesh mesh = mesh_of(scene);
  ASSERT_EQ(in_solids(mesh), mesh.element_count());
  std::set<std::uint32_t> solids(mesh.element_solid.begin(), mesh.element_solid.end());
  EXPECT_EQ(solids, (std::set<std::uint32_t>{0, 1}));
  const rad::Bvh bvh(mesh);
  const double reach = rad::ray_reach(mesh);
  EXPECT_TRUE(rad::inside_closed_solid(bvh, mesh, {0.5, 0.5, 0.5}, reach));
  EXPECT_TRUE(rad::inside_closed_solid(bvh, mesh, {2.3, 0.7, 0.2}, reach));
  EXPECT_FALSE(rad::inside_closed_solid(bvh, mesh, {1.5, 0.5, 0.5}, reach));
  EXPECT_FALSE(
      rad::inside_closed_solid(bvh, mesh, {0.5, 0.5, 1.0 + 1e-6}, reach));  // just above a top
  EXPECT_FALSE(rad::inside_closed_solid(bvh, mesh, {-5, 3, 2}, reach));
}

TEST(ClosedSolids, AFinerMeshKeepsTheSolid) {
  rad::Scene scene;
  rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, 0);
  // A finer bound splits every face's triangles, conformingly: still closed.
  const rad::ElementMesh mesh = mesh_of(scene, 0.1);
  EXPECT_GT(mesh.element_count(), 12u * 16);
  EXPECT_EQ(in_solids(mesh), mesh.element_count());
}

// A point a hair outside a face, far nearer it than a margin of the rays' length would be (the
// eye of a tiny patch: 1e-8 against rays of 4.5), is outside: each ray that heads into the box
// counts the face it enters by. With the shadow rays' margins (1e-7 of the length) the entry was
// lost and the exit made the count odd.
TEST(ClosedSolids, APointAHairOffAFaceIsOutside) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, grey);
  const rad::ElementMesh mesh = mesh_of(scene);
  ASSERT_FALSE(mesh.element_solid.empty());
  const rad::Bvh bvh(mesh);
  const double reach = rad::ray_reach(mesh);
  for (const dvec3 point :
       {dvec3(-1e-8, 0.37, 0.61), dvec3(0.43, 0.58, 1.0 + 1e-8), dvec3(0.52, -1e-8, 0.29)}) {
    EXPECT_FALSE(rad::inside_closed_solid(bvh, mesh, point, reach)) << point.x << " " << point.z;
  }
  EXPECT_TRUE(rad::inside_closed_solid(bvh, mesh, dvec3(1e-8, 0.37, 0.61), reach));
}

// near_closed_solid: an eye by a box's wall, facing it and with part of it above the horizon
// within the radius, is near; one by the wall whose horizon turns the wall away, one the same
// distance behind the wall, one farther than the radius, or one standing on the box's lid, is
// not, whatever its horizon, where the lid is its own patch.
TEST(ClosedSolids, AnEyeByASolidsFrontIsNearIt) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, grey);
  const rad::ElementMesh mesh = mesh_of(scene, 2.0);  // two elements a face, one patch each
  ASSERT_FALSE(mesh.element_solid.empty());
  const rad::Bvh bvh(mesh);
  const double radius = 1e-3;
  const dvec3 by_wall(-5e-4, 0.5, 0.5);  // 5e-4 in front of the x = 0 face
  EXPECT_TRUE(rad::near_closed_solid(bvh, mesh, by_wall, {0, 0, 1}, radius, rad::no_element));
  EXPECT_TRUE(rad::near_closed_solid(bvh, mesh, by_wall, {1, 0, 0}, radius, rad::no_element));
  EXPECT_FALSE(rad::near_closed_solid(bvh, mesh, by_wall, {-1, 0, 0}, radius, rad::no_element));
  EXPECT_FALSE(rad::near_closed_solid(bvh, mesh, by_wall, {0, 0, 1}, 0.5 * 5e-4, rad::no_element));
  EXPECT_FALSE(
      rad::near_closed_solid(bvh, mesh, {5e-4, 0.5, 0.5}, {0, 0, 1}, radius, rad::no_element));
  // On the lid, 5e-4 above its middle, looking up: only the lid is that near.
  std::uint32_t lid = rad::no_element;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const dvec3 c = mesh.patch_centroid[p];
    if (mesh.patch_normal[p].z > 0.9 && std::abs(c.x - 2.0 / 3.0) < 1e-9 &&
        std::abs(c.y - 1.0 / 3.0) < 1e-9) {
      lid = p;
    }
  }
  ASSERT_NE(lid, rad::no_element) << "the lid's triangle with centroid (2/3, 1/3, 1)";
  const dvec3 on_lid(2.0 / 3.0, 1.0 / 3.0, 1.0 + 5e-4);
  EXPECT_FALSE(rad::near_closed_solid(bvh, mesh, on_lid, {0, 0, 1}, radius, rad::no_element));
  // A horizon tilted 45 degrees has the lid rise above it within the radius: the lid is the
  // eye's own surface, and does not count.
  const dvec3 tilted = glm::normalize(dvec3(1, 0, 1));
  EXPECT_TRUE(rad::near_closed_solid(bvh, mesh, on_lid, tilted, radius, rad::no_element));
  EXPECT_FALSE(rad::near_closed_solid(bvh, mesh, on_lid, tilted, radius, lid));
}

}  // namespace
