// The framing of scenes without a camera: from inside when the centre is enclosed (a room),
// from outside otherwise (an object, an open box, a solid seen from its inside).
#include <utility>

#include <gtest/gtest.h>

#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

const glm::dvec3 kLow(-2.0, -1.0, -1.0);
const glm::dvec3 kHigh(2.0, 1.0, 1.0);  // 4 wide along x, the longest horizontal extent

Scene room(bool double_sided = false) {
  Scene scene;
  const auto wall = test::add_material(scene, "wall", glm::dvec3(0.8));
  scene.materials[wall].double_sided = double_sided;
  test::add_box_inside(scene, kLow, kHigh, {wall});
  return scene;
}

// The same box with every face turned outwards: a solid block.
Scene block(bool double_sided = false) {
  Scene scene = room(double_sided);
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    std::swap(scene.corner_position[3 * t + 1], scene.corner_position[3 * t + 2]);
  }
  return scene;
}

bool inside_bounds(glm::dvec3 point) {
  return glm::all(glm::lessThan(kLow, point)) && glm::all(glm::lessThan(point, kHigh));
}

TEST(Framing, ClosedRoomIsEnclosedAndSeenFromInside) {
  const Scene scene = room();
  EXPECT_EQ(enclosure(scene, glm::dvec3(0.0)), 1.0);
  const View view = initial_view(scene, 1.5);
  EXPECT_TRUE(inside_bounds(view.position));
  // Along the longest horizontal extent (x), from three quarters of the way to the wall behind.
  EXPECT_NEAR(view.position.x, 1.5, 1e-12);
  EXPECT_NEAR(view.position.y, 0.0, 1e-12);
  EXPECT_NEAR(view.position.z, 0.0, 1e-12);
  EXPECT_NEAR(view.forward.x, -1.0, 1e-12);
  EXPECT_NEAR(view.up.y, 1.0, 1e-12);
  // The far wall, 3.5 away, lies between the planes.
  EXPECT_LT(view.znear, 0.01);
  EXPECT_GT(view.zfar, 3.5);
}

TEST(Framing, LongestExtentAlongZLooksDownMinusZ) {
  Scene scene;
  const auto wall = test::add_material(scene, "wall", glm::dvec3(0.8));
  test::add_box_inside(scene, glm::dvec3(-1.0, 0.0, -3.0), glm::dvec3(1.0, 2.0, 3.0), {wall});
  const Camera camera = interior_camera(scene, scene.bounds().center());
  EXPECT_EQ(camera.forward, glm::dvec3(0.0, 0.0, -1.0));
  EXPECT_NEAR(camera.position.z, 2.25, 1e-12);
  EXPECT_NEAR(camera.position.y, 1.0, 1e-12);
}

TEST(Framing, ARoomWhoseCentreIsInsideABlockIsSeenFromBesideIt) {
  // A one-sided block (facing outwards) round the room's centre: from the centre every ray
  // meets its back, a quarter of the way along x the room is closed round the point.
  Scene scene = room();
  const auto block_material = test::add_material(scene, "block", glm::dvec3(0.5));
  Scene block_scene;
  test::add_material(block_scene, "block", glm::dvec3(0.5));
  test::add_box_inside(block_scene, glm::dvec3(-0.5), glm::dvec3(0.5), {0});
  for (std::size_t t = 0; t < block_scene.triangle_count(); ++t) {
    scene.corner_position.push_back(block_scene.corner_position[3 * t]);
    scene.corner_position.push_back(block_scene.corner_position[3 * t + 2]);  // outwards
    scene.corner_position.push_back(block_scene.corner_position[3 * t + 1]);
    scene.triangle_material.push_back(block_material);
  }
  EXPECT_EQ(enclosure(scene, glm::dvec3(0.0)), 0.0);
  ASSERT_TRUE(enclosed_point(scene).has_value());
  EXPECT_EQ(*enclosed_point(scene), glm::dvec3(1.0, 0.0, 0.0));
  // Three quarters of the way from there to the +x wall, looking at the block.
  const View view = initial_view(scene, 1.0);
  EXPECT_NEAR(view.position.x, 1.75, 1e-12);
  EXPECT_NEAR(view.forward.x, -1.0, 1e-12);
}

TEST(Framing, SolidBlockIsFramedFromOutside) {
  // From its centre every ray meets the back of a one-sided face: a solid, not a room.
  const Scene scene = block();
  EXPECT_EQ(enclosure(scene, glm::dvec3(0.0)), 0.0);
  EXPECT_FALSE(enclosed_point(scene).has_value());
  const View view = initial_view(scene, 1.0);
  EXPECT_FALSE(inside_bounds(view.position));
  const View framed = camera_view(scene, frame_scene(scene.bounds(), 1.0));
  EXPECT_EQ(view.position, framed.position);
}

TEST(Framing, DoubleSidedBoxIsARoomWhicheverWayItFaces) {
  // Blender's exports mark materials doubleSided, and a room made from a cube keeps its
  // outward normals: from inside its walls still count.
  const Scene scene = block(/*double_sided=*/true);
  EXPECT_EQ(enclosure(scene, glm::dvec3(0.0)), 1.0);
  EXPECT_TRUE(inside_bounds(initial_view(scene, 1.0).position));
}

TEST(Framing, OpenBoxIsFramedFromOutside) {
  // Without its top and its front, a third of the directions from the centre escape.
  Scene scene = room();
  // Faces -x, +x, -y, +y, -z, +z, two triangles each: keep all but +y and +z.
  Scene open = scene;
  open.corner_position.clear();
  open.triangle_material.clear();
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    if (t / 2 == 3 || t / 2 == 5) continue;
    for (int k = 0; k < 3; ++k) open.corner_position.push_back(scene.corner_position[3 * t + k]);
    open.triangle_material.push_back(scene.triangle_material[t]);
  }
  const double enclosed = enclosure(open, open.bounds().center());
  EXPECT_GT(enclosed, 0.5);
  EXPECT_LT(enclosed, kEnclosedFraction);
  EXPECT_FALSE(inside_bounds(initial_view(open, 1.0).position));
}

TEST(Framing, SceneWithACameraUsesIt) {
  Scene scene = room();
  Camera camera;
  camera.position = glm::dvec3(0.5, 0.25, 0.0);
  scene.cameras.push_back(camera);
  EXPECT_EQ(initial_view(scene, 1.0).position, camera.position);
}

}  // namespace
}  // namespace rad
