// The glTF loader against the fixtures of scripts/make_test_data.py, whose comments give the
// values asserted here, and Texture::sample / frame_scene on hand-made inputs.

#include "radiosity/scene/gltf/gltf_loader.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/scene/scene.h"
#include "tests/support/blender_room.h"
#include "tests/support/run_command.h"
#include "tests/support/vector_match.h"

namespace rad {
namespace {

const std::filesystem::path kData = RADIOSITY_TEST_DATA_DIR;

using test::Near;

glm::dvec3 corner(const Scene& scene, std::size_t triangle, int k) {
  return scene.corner_position[3 * triangle + k];
}

glm::dvec3 front_normal(const Scene& scene, std::size_t triangle) {
  const glm::dvec3 a = corner(scene, triangle, 0);
  return glm::normalize(glm::cross(corner(scene, triangle, 1) - a, corner(scene, triangle, 2) - a));
}

void expect_triangle(const Scene& scene, std::size_t triangle, glm::dvec3 a, glm::dvec3 b,
                     glm::dvec3 c) {
  SCOPED_TRACE("triangle " + std::to_string(triangle));
  EXPECT_TRUE(Near(corner(scene, triangle, 0), a));
  EXPECT_TRUE(Near(corner(scene, triangle, 1), b));
  EXPECT_TRUE(Near(corner(scene, triangle, 2), c));
}

TEST(GltfTransforms, NestedTrsAndMatrixNodesOfTheDefaultScene) {
  // Root: translate (1,2,3) * rotate 90 degrees about Z * scale 2; Child adds a matrix
  // translating z by 5; Grandchild adds translation (1,0,0). Scene 0's node is not drawn.
  const Scene scene = load_gltf(kData / "transforms.gltf");
  ASSERT_EQ(scene.triangle_count(), 3u);
  expect_triangle(scene, 0, {1, 2, 3}, {1, 4, 3}, {-1, 2, 3});
  expect_triangle(scene, 1, {1, 2, 13}, {1, 4, 13}, {-1, 2, 13});
  expect_triangle(scene, 2, {1, 4, 13}, {1, 6, 13}, {-1, 4, 13});
  for (std::size_t t = 0; t < 3; ++t) EXPECT_TRUE(Near(front_normal(scene, t), {0, 0, 1}));
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(GltfTransforms, WithoutScenesEveryRootNodeIsDrawn) {
  const Scene scene = load_gltf(kData / "no_scene_list.gltf");
  ASSERT_EQ(scene.triangle_count(), 3u);
  expect_triangle(scene, 0, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  expect_triangle(scene, 1, {0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  expect_triangle(scene, 2, {0, 0, 2}, {1, 0, 2}, {0, 1, 2});
}

TEST(GltfTransforms, MirroringKeepsTrianglesCounterClockwiseFromTheFront) {
  // The source triangle faces +Z. Mirroring x keeps that front; mirroring z turns it to -Z;
  // mirroring twice restores the original corner order.
  const Scene scene = load_gltf(kData / "mirrored.gltf");
  ASSERT_EQ(scene.triangle_count(), 3u);
  expect_triangle(scene, 0, {0, 0, 0}, {0, 1, 0}, {-1, 0, 0});
  EXPECT_TRUE(Near(front_normal(scene, 0), {0, 0, 1}));
  expect_triangle(scene, 1, {0, 0, -2}, {0, 1, -2}, {1, 0, -2});
  EXPECT_TRUE(Near(front_normal(scene, 1), {0, 0, -1}));
  expect_triangle(scene, 2, {0, 0, 4}, {1, 0, 4}, {0, 1, 4});
  EXPECT_TRUE(Near(front_normal(scene, 2), {0, 0, 1}));
}

TEST(GltfPrimitives, ByteShortIntAndNoIndicesSeveralMeshesAndAStridedView) {
  const Scene scene = load_gltf(kData / "index_kinds.gltf");
  ASSERT_EQ(scene.triangle_count(), 12u);
  // Quads at x = 0 (u8), 2 (u16), 4 (u32), 6 (no indices) and 10 (interleaved, byteStride 20).
  for (std::size_t first : {0u, 2u, 4u, 6u, 10u}) {
    const double x = static_cast<double>(first);
    expect_triangle(scene, first, {x, 0, 0}, {x + 1, 0, 0}, {x + 1, 1, 0});
    expect_triangle(scene, first + 1, {x, 0, 0}, {x + 1, 1, 0}, {x, 1, 0});
  }
  // One mesh of two primitives at x = 8, with materials "A" and "B".
  expect_triangle(scene, 8, {8, 0, 0}, {9, 0, 0}, {8, 1, 0});
  expect_triangle(scene, 9, {8, 0, 0}, {9, 0, 0}, {8, 1, 0});
  ASSERT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.materials[scene.triangle_material[8]].name, "A");
  EXPECT_EQ(scene.materials[scene.triangle_material[9]].name, "B");
  EXPECT_EQ(scene.materials[scene.triangle_material[0]].name, "default");
  EXPECT_EQ(scene.triangle_material[11], scene.triangle_material[0]);
}

TEST(GltfPrimitives, StripsAndFansBecomeCounterClockwiseTriangles) {
  const Scene scene = load_gltf(kData / "strips_fans.gltf");
  ASSERT_EQ(scene.triangle_count(), 6u);
  for (std::size_t t = 0; t < 6; ++t) EXPECT_TRUE(Near(front_normal(scene, t), {0, 0, 1}));
  expect_triangle(scene, 0, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  expect_triangle(scene, 1, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});  // the odd one, reordered
  expect_triangle(scene, 2, {0, 1, 0}, {1, 1, 0}, {0, 2, 0});
  expect_triangle(scene, 3, {6, 0, 0}, {6, 1, 0}, {5, 0, 0});  // fans share their first vertex
  expect_triangle(scene, 5, {5, 1, 0}, {4, 1, 0}, {5, 0, 0});
}

TEST(GltfPrimitives, PointsAndLinesAreSkippedWithOneWarning) {
  const Scene scene = load_gltf(kData / "points_lines.gltf");
  EXPECT_EQ(scene.triangle_count(), 1u);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("skipped 4 primitive(s) of points or lines"), std::string::npos)
      << scene.warnings[0];
  EXPECT_NE(scene.warnings[0].find("mesh \"Wires\" primitive 0"), std::string::npos);
}

TEST(GltfPrimitives, DegenerateTrianglesAreDroppedWithOneWarning) {
  // Three good triangles; dropped: a repeated index, collinear corners, one of 5e-13 m^2.
  const Scene scene = load_gltf(kData / "mixed_degenerate.gltf");
  ASSERT_EQ(scene.triangle_count(), 3u);
  expect_triangle(scene, 2, {1, 0, 0}, {2, 0.5, 0}, {1, 1, 0});
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("dropped 3 degenerate"), std::string::npos) << scene.warnings[0];
}

// The room (4 triangles, 2 m across) with a second copy of its mesh 1e7 m away, scaled by
// `scale`: degeneracy is judged per triangle, so the room's own triangles stay however far the
// copy is, and the copy stays when its triangles are large beside the float steps at 1e7 m
// (about 1.2 m: 2000 m triangles stay, 2 m ones are rounding and go).
Scene room_with_far_copy(const std::string& name, double scale) {
  nlohmann::json root = nlohmann::json::parse(test::read_text(kData / "small_room_embedded.gltf"));
  root["nodes"].push_back(
      {{"mesh", 0}, {"translation", {1e7, 0, 0}}, {"scale", {scale, scale, scale}}});
  root["scenes"][0]["nodes"].push_back(root["nodes"].size() - 1);
  const auto path = test::scratch_directory("gltf-far-copy") / (name + ".gltf");
  std::ofstream(path) << root.dump();
  return load_gltf(path);
}

TEST(GltfPrimitives, DegeneracyIsJudgedByEachTriangleNotTheSceneSize) {
  const Scene large = room_with_far_copy("large", 1000);
  EXPECT_EQ(large.triangle_count(), 8u);
  EXPECT_TRUE(large.warnings.empty()) << large.warnings[0];

  const Scene small = room_with_far_copy("small", 1);
  ASSERT_EQ(small.triangle_count(), 4u);
  for (std::size_t t = 0; t < 4; ++t) EXPECT_LT(std::abs(corner(small, t, 0).x), 2.0);
  ASSERT_EQ(small.warnings.size(), 1u);
  EXPECT_NE(small.warnings[0].find("dropped 4 degenerate"), std::string::npos) << small.warnings[0];
}

// tests/data/lights.gltf with the spot's node scaled by 1e-200 and the sun's by 1e200: a light's
// direction follows its node's rotation alone (both point down, -y), where the squared length of
// the scaled direction underflows or overflows.
TEST(GltfLights, DirectionIgnoresHugeAndTinyNodeScales) {
  nlohmann::json root = nlohmann::json::parse(test::read_text(kData / "lights.gltf"));
  root["nodes"][3]["scale"] = {1e-200, 1e-200, 1e-200};
  root["nodes"][4]["scale"] = {1e200, 1e200, 1e200};
  const auto dir = test::scratch_directory("gltf-light-scale");
  std::filesystem::copy_file(kData / "lights.bin", dir / "lights.bin");
  std::ofstream(dir / "lights.gltf") << root.dump();
  const Scene scene = load_gltf(dir / "lights.gltf");
  ASSERT_EQ(scene.lights.size(), 3u);
  for (const PunctualLight& light : scene.lights) {
    if (light.type == PunctualLight::Type::Point) continue;
    SCOPED_TRACE(light.name);
    EXPECT_TRUE(Near(light.direction, {0, -1, 0}))
        << light.direction.x << " " << light.direction.y << " " << light.direction.z;
  }
  EXPECT_TRUE(Near(scene.lights[2].position, {7, 7, 7}));
}

TEST(GltfMaterials, BaseColourEmissiveFactorAndStrength) {
  const Scene scene = load_gltf(kData / "materials.gltf");
  ASSERT_EQ(scene.materials.size(), 4u);
  EXPECT_EQ(scene.materials[0].name, "Red");
  EXPECT_TRUE(Near(scene.materials[0].base_color, {0.8, 0.1, 0.2}));
  EXPECT_TRUE(Near(scene.materials[0].emission, {0, 0, 0}));
  EXPECT_EQ(scene.materials[1].name, "Lamp");
  EXPECT_TRUE(Near(scene.materials[1].base_color, {1, 1, 1}));
  EXPECT_TRUE(Near(scene.materials[1].emission, {4, 2, 1}));  // (1, 0.5, 0.25) x strength 4
  EXPECT_TRUE(Near(scene.materials[2].emission, {0.5, 0.5, 0.5}));
  EXPECT_EQ(scene.materials[3].name, "default");  // for the primitive without a material
  EXPECT_TRUE(Near(scene.materials[3].base_color, {1, 1, 1}));
  EXPECT_TRUE(Near(scene.materials[3].emission, {0, 0, 0}));
  EXPECT_EQ(scene.triangle_material, (std::vector<std::uint32_t>{0, 0, 1, 1, 2, 2, 3, 3}));
  EXPECT_TRUE(scene.corner_base_color_uv.empty());
  EXPECT_TRUE(scene.corner_emissive_uv.empty());
  EXPECT_TRUE(scene.has_emission());
}

TEST(GltfMaterials, DoubleSidedAsTheFileSays) {
  // Blender's exporter marks every material doubleSided; glTF's default is one-sided.
  const std::filesystem::path folder = test::scratch_directory("gltf-double-sided");
  const Scene blender = load_gltf(test::write_blender_room(folder, "room"));
  ASSERT_EQ(blender.materials.size(), 5u);
  for (const Material& material : blender.materials) EXPECT_TRUE(material.double_sided);
  EXPECT_TRUE(Near(blender.materials[4].emission, {1, 1, 1}));
  const Scene ours = load_gltf(kData / "materials.gltf");
  for (const Material& material : ours.materials) EXPECT_FALSE(material.double_sided);
}

TEST(GltfMaterials, ASceneWithoutEmittersStillLoads) {
  // Its one emissive material is used by no triangle.
  const Scene scene = load_gltf(kData / "no_emitter.gltf");
  EXPECT_EQ(scene.triangle_count(), 2u);
  EXPECT_TRUE(Near(scene.materials[1].emission, {1, 1, 1}));
  EXPECT_FALSE(scene.has_emission());
  EXPECT_TRUE(scene.warnings.empty());
}

const glm::dvec3 kRed{1, 0, 0}, kGreen{0, 1, 0}, kBlue{0, 0, 1};
const double kGrey128 = std::pow((128.0 / 255.0 + 0.055) / 1.055, 2.4);  // sRGB decoded

TEST(GltfTextures, BaseColourTextureIsDecodedSharedAndSampled) {
  const Scene scene = load_gltf(kData / "textured.gltf");
  ASSERT_EQ(scene.materials.size(), 6u);
  ASSERT_EQ(scene.textures.size(), 3u);  // one image behind three distinct samplers
  const int repeat = scene.materials[0].base_color_texture;
  EXPECT_EQ(scene.materials[1].base_color_texture, repeat);
  EXPECT_EQ(scene.materials[4].emissive_texture, repeat);
  EXPECT_EQ(scene.materials[5].base_color_texture, -1);
  EXPECT_TRUE(Near(scene.materials[1].base_color, {0.5, 0.5, 0.5}));

  const Texture& texture = scene.textures.at(repeat);
  ASSERT_EQ(texture.width, 2);
  ASSERT_EQ(texture.height, 2);
  EXPECT_EQ(texture.wrap_s, WrapMode::Repeat);
  EXPECT_TRUE(Near(glm::dvec3(texture.texels[0]), kRed));
  EXPECT_NEAR(texture.texels[3].g, kGrey128, 1e-6);
  EXPECT_TRUE(Near(texture.sample({0.25, 0.25}), kRed, 1e-6));
  EXPECT_TRUE(Near(texture.sample({0.75, 0.25}), kGreen, 1e-6));
  EXPECT_TRUE(Near(texture.sample({0.25, 0.75}), kBlue, 1e-6));  // row 1 lies at v = 0.75
  EXPECT_TRUE(Near(texture.sample({0.75, 0.75}), glm::dvec3(kGrey128), 1e-6));

  const Texture& clamp = scene.textures.at(scene.materials[2].base_color_texture);
  EXPECT_EQ(clamp.wrap_s, WrapMode::ClampToEdge);
  EXPECT_EQ(clamp.wrap_t, WrapMode::ClampToEdge);
  const Texture& mirror = scene.textures.at(scene.materials[3].base_color_texture);
  EXPECT_EQ(mirror.wrap_s, WrapMode::MirroredRepeat);
  EXPECT_EQ(mirror.wrap_t, WrapMode::MirroredRepeat);
  // At u = 1.25: repeat wraps to red, clamp holds the edge (green), mirror reflects to green.
  EXPECT_TRUE(Near(texture.sample({1.25, 0.25}), kRed, 1e-6));
  EXPECT_TRUE(Near(clamp.sample({1.25, 0.25}), kGreen, 1e-6));
  EXPECT_TRUE(Near(mirror.sample({1.25, 0.25}), kGreen, 1e-6));

  // Corner UVs: TEXCOORD_0 for base colour; the emissive texture reads TEXCOORD_1 (halved).
  ASSERT_EQ(scene.corner_base_color_uv.size(), 3 * scene.triangle_count());
  ASSERT_EQ(scene.corner_emissive_uv.size(), 3 * scene.triangle_count());
  EXPECT_TRUE(Near(scene.corner_base_color_uv[2], {1, 1}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[5], {0, 1}));
  ASSERT_EQ(scene.triangle_material[8], 4u);
  EXPECT_TRUE(Near(scene.corner_emissive_uv[3 * 8 + 2], {0.5, 0.5}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[3 * 8 + 2], {0, 0}));  // no base texture there
  EXPECT_TRUE(Near(scene.corner_emissive_uv[2], {0, 0}));
}

Texture two_by_one(WrapMode wrap) {
  Texture texture;
  texture.width = 2;
  texture.height = 1;
  texture.texels = {glm::vec3(0.0f), glm::vec3(1.0f)};
  texture.wrap_s = texture.wrap_t = wrap;
  return texture;
}

TEST(TextureSample, BilinearBetweenTexelCentresWithEachWrapMode) {
  const Texture repeat = two_by_one(WrapMode::Repeat);
  EXPECT_NEAR(repeat.sample({0.25, 0.5}).x, 0.0, 1e-12);  // texel centres at (i + 0.5) / w
  EXPECT_NEAR(repeat.sample({0.75, 0.5}).x, 1.0, 1e-12);
  EXPECT_NEAR(repeat.sample({0.5, 0.5}).x, 0.5, 1e-12);
  EXPECT_NEAR(repeat.sample({0.375, 0.5}).x, 0.25, 1e-12);
  EXPECT_NEAR(repeat.sample({0.0, 0.5}).x, 0.5, 1e-12);  // halfway to the wrapped-around texel
  EXPECT_NEAR(repeat.sample({-0.75, 0.5}).x, 0.0, 1e-12);
  EXPECT_NEAR(repeat.sample({7.75, 0.5}).x, 1.0, 1e-12);

  const Texture clamp = two_by_one(WrapMode::ClampToEdge);
  EXPECT_NEAR(clamp.sample({0.0, 0.5}).x, 0.0, 1e-12);
  EXPECT_NEAR(clamp.sample({-3.0, 0.5}).x, 0.0, 1e-12);
  EXPECT_NEAR(clamp.sample({1.0, 0.5}).x, 1.0, 1e-12);
  EXPECT_NEAR(clamp.sample({0.5, 0.5}).x, 0.5, 1e-12);

  const Texture mirror = two_by_one(WrapMode::MirroredRepeat);
  EXPECT_NEAR(mirror.sample({0.0, 0.5}).x, 0.0, 1e-12);   // mirrors onto itself at the edge
  EXPECT_NEAR(mirror.sample({1.25, 0.5}).x, 1.0, 1e-12);  // first mirrored copy: 1, 0
  EXPECT_NEAR(mirror.sample({1.75, 0.5}).x, 0.0, 1e-12);
  EXPECT_NEAR(mirror.sample({-0.25, 0.5}).x, 0.0, 1e-12);
  EXPECT_NEAR(mirror.sample({2.75, 0.5}).x, 1.0, 1e-12);  // period 2

  EXPECT_NEAR(repeat.sample({std::nan(""), 0.5}).x, 0.5, 1e-12);  // no crash, a defined value
}

TEST(GltfContainers, GlbAndDataUriBuffersLoadLikeExternalFiles) {
  const Scene external = load_gltf(kData / "small_room.gltf");
  for (const char* name : {"small_room.glb", "small_room_embedded.gltf"}) {
    SCOPED_TRACE(name);
    const Scene other = load_gltf(kData / name);
    EXPECT_EQ(other.corner_position, external.corner_position);
    EXPECT_EQ(other.triangle_material, external.triangle_material);
    ASSERT_EQ(other.materials.size(), external.materials.size());
    for (std::size_t m = 0; m < other.materials.size(); ++m) {
      EXPECT_EQ(other.materials[m].name, external.materials[m].name);
      EXPECT_EQ(other.materials[m].base_color, external.materials[m].base_color);
      EXPECT_EQ(other.materials[m].emission, external.materials[m].emission);
    }
    ASSERT_EQ(other.cameras.size(), external.cameras.size());
    for (std::size_t c = 0; c < other.cameras.size(); ++c) {
      EXPECT_EQ(other.cameras[c].position, external.cameras[c].position);
      EXPECT_EQ(other.cameras[c].forward, external.cameras[c].forward);
    }
    EXPECT_EQ(other.warnings, external.warnings);
  }
  EXPECT_EQ(external.triangle_count(), 4u);
  EXPECT_TRUE(external.has_emission());
  const Bounds bounds = external.bounds();
  EXPECT_TRUE(Near(bounds.min, {-1, 0, -1}));
  EXPECT_TRUE(Near(bounds.max, {1, 2, 1}));
}

TEST(GltfContainers, ImagesInsideAGlbBufferDecodeLikeImageFiles) {
  const Scene external = load_gltf(kData / "textured.gltf");
  const Scene glb = load_gltf(kData / "textured.glb");
  ASSERT_EQ(glb.textures.size(), external.textures.size());
  for (std::size_t t = 0; t < glb.textures.size(); ++t) {
    EXPECT_EQ(glb.textures[t].texels, external.textures[t].texels);
    EXPECT_EQ(glb.textures[t].wrap_s, external.textures[t].wrap_s);
  }
  EXPECT_EQ(glb.corner_base_color_uv, external.corner_base_color_uv);
}

TEST(GltfContainers, TheContentNotTheExtensionDecidesTheFormat) {
  const Scene scene = load_gltf(kData / "json_named.glb");  // JSON text under a .glb name
  EXPECT_EQ(scene.triangle_count(), 2u);
}

TEST(GltfCameras, PerspectiveAndOrthographicCamerasOfNodesAreExtracted) {
  const Scene scene = load_gltf(kData / "small_room.gltf");
  ASSERT_EQ(scene.cameras.size(), 3u);
  const Camera& main = scene.cameras[0];  // at (0, 1, 5), turned 30 degrees about +Y
  EXPECT_EQ(main.name, "Main");
  EXPECT_TRUE(Near(main.position, {0, 1, 5}));
  EXPECT_TRUE(Near(main.forward, {-0.5, 0, -std::sqrt(0.75)}));
  EXPECT_TRUE(Near(main.up, {0, 1, 0}));
  EXPECT_DOUBLE_EQ(main.yfov, 0.7);
  EXPECT_DOUBLE_EQ(main.aspect, 1.5);
  EXPECT_DOUBLE_EQ(main.znear, 0.1);
  EXPECT_DOUBLE_EQ(main.zfar, 100.0);
  const Camera& side = scene.cameras[1];  // (0, 1, 0) under a parent at (2, 0, 0)
  EXPECT_EQ(side.name, "Side");
  EXPECT_TRUE(Near(side.position, {2, 1, 0}));
  EXPECT_TRUE(Near(side.forward, {0, 0, -1}));
  EXPECT_DOUBLE_EQ(side.yfov, 0.9);
  EXPECT_DOUBLE_EQ(side.aspect, 0.0);
  EXPECT_DOUBLE_EQ(side.zfar, 0.0);
  EXPECT_FALSE(side.orthographic);
  const Camera& top = scene.cameras[2];  // orthographic, xmag = ymag = 1, at (0, 5, 0)
  EXPECT_EQ(top.name, "Top");
  EXPECT_TRUE(top.orthographic);
  EXPECT_TRUE(Near(top.position, {0, 5, 0}));
  EXPECT_DOUBLE_EQ(top.xmag, 1.0);
  EXPECT_DOUBLE_EQ(top.ymag, 1.0);
  EXPECT_DOUBLE_EQ(top.aspect, 1.0);
  EXPECT_DOUBLE_EQ(top.znear, 0.1);
  EXPECT_DOUBLE_EQ(top.zfar, 10.0);
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(FrameScene, SeesTheWholeBoundingSphereFromFrontRightAbove) {
  const Bounds bounds{{-1, 0, -2}, {3, 2, 2}};
  const double radius = 0.5 * bounds.diagonal();
  for (double aspect : {1.5, 0.5}) {
    SCOPED_TRACE(aspect);
    const Camera camera = frame_scene(bounds, aspect);
    const glm::dvec3 to_center = bounds.center() - camera.position;
    const double distance = glm::length(to_center);
    EXPECT_TRUE(Near(camera.forward, to_center / distance));
    EXPECT_GT(camera.position.x, bounds.max.x);
    EXPECT_GT(camera.position.y, bounds.center().y);
    EXPECT_GT(camera.position.z, bounds.max.z);
    EXPECT_NEAR(glm::dot(camera.up, camera.forward), 0.0, 1e-12);
    EXPECT_GT(camera.up.y, 0.0);
    EXPECT_DOUBLE_EQ(camera.yfov, 0.8);
    const double half_horizontal = std::atan(std::tan(0.4) * aspect);
    EXPECT_GE(distance * std::sin(std::min(0.4, half_horizontal)), radius * (1 - 1e-12));
    EXPECT_GT(camera.znear, 0.0);
    EXPECT_LT(camera.znear, distance - radius);
    EXPECT_GT(camera.zfar, distance + radius);
  }
}

TEST(SceneEmission, AnAllBlackEmissiveTextureEmitsNothing) {
  Scene scene;
  scene.corner_position = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  scene.triangle_material = {0};
  Material lamp;
  lamp.emission = glm::dvec3(1.0);
  lamp.emissive_texture = 0;
  scene.materials = {lamp};
  Texture black;
  black.width = black.height = 1;
  black.texels = {glm::vec3(0.0f)};
  scene.textures = {black};
  EXPECT_FALSE(scene.has_emission());
  scene.textures[0].texels[0] = glm::vec3(0.5f);
  EXPECT_TRUE(scene.has_emission());
}

const std::filesystem::path kAssets = RADIOSITY_ASSETS_DIR;

glm::dvec3 centroid(const Scene& scene, std::size_t triangle) {
  return (corner(scene, triangle, 0) + corner(scene, triangle, 1) + corner(scene, triangle, 2)) /
         3.0;
}

double total_area(const Scene& scene) {
  double area = 0.0;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const glm::dvec3 a = corner(scene, t, 0);
    area += 0.5 * glm::length(glm::cross(corner(scene, t, 1) - a, corner(scene, t, 2) - a));
  }
  return area;
}

TEST(AnalyticScenes, ClosedCubeFacesInwardsWithFurnaceMaterial) {
  const Scene scene = load_gltf(kAssets / "closed_cube.gltf");
  ASSERT_EQ(scene.triangle_count(), 12u);
  EXPECT_NEAR(total_area(scene), 6.0, 1e-6);
  for (std::size_t t = 0; t < 12; ++t) {
    EXPECT_LT(glm::dot(front_normal(scene, t), centroid(scene, t)), -0.49) << "triangle " << t;
  }
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_TRUE(Near(scene.materials[0].base_color, glm::dvec3(0.9)));
  EXPECT_TRUE(Near(scene.materials[0].emission, glm::dvec3(1.0)));
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_LT(glm::length(scene.cameras[0].position), 0.5);
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(AnalyticScenes, SphereInteriorFacesInwardsWithAnEmissivePolarCap) {
  const Scene scene = load_gltf(kAssets / "sphere_interior.gltf");
  ASSERT_EQ(scene.materials.size(), 2u);
  const double cap_angle = glm::radians(30.0);
  std::size_t cap_triangles = 0;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const glm::dvec3 middle = centroid(scene, t);
    EXPECT_LT(glm::dot(front_normal(scene, t), middle), 0.0) << "triangle " << t;
    const bool in_cap = scene.materials[scene.triangle_material[t]].emission.x > 0.0;
    const double polar_angle = std::acos(middle.y / glm::length(middle));
    EXPECT_EQ(in_cap, polar_angle < cap_angle) << "triangle " << t;
    cap_triangles += in_cap;
  }
  EXPECT_GT(cap_triangles, 0u);
  EXPECT_LT(glm::length(scene.cameras.at(0).position), 1.0);
  for (const Material& material : scene.materials) {
    EXPECT_TRUE(Near(material.base_color, glm::dvec3(0.5)));
  }
}

TEST(AnalyticScenes, SquaresFaceEachOther) {
  const Scene parallel = load_gltf(kAssets / "parallel_squares.gltf");
  ASSERT_EQ(parallel.triangle_count(), 4u);
  for (std::size_t t = 0; t < 4; ++t) {
    EXPECT_TRUE(Near(front_normal(parallel, t), {0, 0, t < 2 ? 1.0 : -1.0}));
  }
  const Scene perpendicular = load_gltf(kAssets / "perpendicular_squares.gltf");
  ASSERT_EQ(perpendicular.triangle_count(), 4u);
  for (std::size_t t = 0; t < 4; ++t) {
    EXPECT_TRUE(
        Near(front_normal(perpendicular, t), t < 2 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0)));
  }
  for (const Scene* scene : {&parallel, &perpendicular}) {
    EXPECT_TRUE(Near(scene->bounds().max - scene->bounds().min, {1, 1, 1}));
    EXPECT_TRUE(scene->has_emission());
    const Camera& camera = scene->cameras.at(0);
    const glm::dvec3 to_center = glm::normalize(scene->bounds().center() - camera.position);
    EXPECT_GT(glm::dot(camera.forward, to_center), 0.9);
  }
}

struct BadInput {
  const char* file;
  const char* says;  // part of the message
};

class GltfBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(GltfBadInput, ThrowsOneLineInputErrorNamingTheFile) {
  const BadInput bad = GetParam();
  try {
    load_gltf(kData / "bad" / bad.file);
    FAIL() << bad.file << " loaded";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(bad.file), std::string::npos) << message;
    EXPECT_NE(message.find(bad.says), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, GltfBadInput,
    ::testing::Values(
        BadInput{"does_not_exist.gltf", "cannot open the file"},
        BadInput{"malformed_json.gltf", "cannot read this glTF file"},
        BadInput{"missing_buffer.gltf", "missing_buffer.bin"},
        BadInput{"short_buffer.gltf", "short_buffer.bin"},
        BadInput{"buffer_view_out_of_range.gltf",
                 "bufferView 0 (used by accessor 0 (POSITION of mesh \"Mesh\" primitive 0)) spans "
                 "bytes 0..100 but buffer 0 holds only 36 bytes"},
        BadInput{"accessor_out_of_range.gltf",
                 "accessor 0 (POSITION of mesh \"Mesh\" primitive 0) reads bytes 0..120 but its "
                 "bufferView 0 holds only 36 bytes"},
        BadInput{"index_out_of_range.gltf",
                 "holds index 7 at position 2 but the primitive has "
                 "only 3 vertices"},
        BadInput{"nan_position.gltf", "a NaN coordinate at vertex 1"},
        BadInput{"inf_position.gltf", "an infinite coordinate at vertex 2"},
        BadInput{"degenerate_triangles.gltf", "no triangles to light (all 3 triangles"},
        BadInput{"no_triangles.gltf", "no triangles to light (it holds only points or lines"},
        BadInput{"missing_image.gltf", "missing_image.png"},
        BadInput{"corrupt_image.gltf", "cannot be decoded"},
        BadInput{"image_view_out_of_range.glb", "image 0 \"missing_image\""},
        BadInput{"truncated.glb", "cannot read this GLB file"},
        BadInput{"unsupported_extension.gltf",
                 "requires the extension KHR_draco_mesh_compression (used by "
                 "meshes[0].primitives[0])"}),
    [](const ::testing::TestParamInfo<BadInput>& info) {
      std::string name = info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// JSON nested far past anything an exporter writes is refused before tinygltf's recursive
// parser sees it: 20,000 levels in `extras` (a 40 KB file) overflowed its stack. Brackets inside
// strings do not count, and the limit can be raised.
TEST(GltfHostile, DeepNestingIsRefusedBeforeParsing) {
  const std::filesystem::path dir = test::scratch_directory("gltf-deep");
  auto write = [&](const std::string& name, const std::string& extras) {
    const std::filesystem::path path = dir / name;
    std::ofstream(path) << R"({"asset":{"version":"2.0","extras":)" << extras << "}}";
    return path;
  };
  const std::size_t deep = 20000;
  const auto hostile = write("deep.gltf", std::string(deep, '[') + std::string(deep, ']'));
  try {
    load_gltf(hostile);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("20002 levels deep"), std::string::npos) << message;
    EXPECT_NE(message.find("--max-json-depth"), std::string::npos) << message;
  }
  // 200 levels: refused at the default, past it with a higher limit (then the file is refused
  // for having no triangles, which is tinygltf's parse done).
  const auto nested = write("nested.gltf", std::string(200, '[') + std::string(200, ']'));
  LoadOptions raised;
  raised.max_json_depth = 300;
  EXPECT_THROW(load_gltf(nested), InputError);
  try {
    load_gltf(nested, raised);
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("no triangles"), std::string::npos) << error.what();
  }
  // Brackets in a string are text, not nesting.
  const auto quoted = write("quoted.gltf", "\"" + std::string(deep, '[') + "\\\"\"");
  try {
    load_gltf(quoted);
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("no triangles"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rad
