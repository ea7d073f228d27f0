// The glTF features real exporters write, one fixture each from scripts/make_coverage_data.py
// (whose comments give the values asserted here): sparse, quantized and interleaved accessors,
// vertex colours, UV sets, texture transforms, wrap modes, morph targets, skins, scenes,
// orthographic cameras, extensions and alpha modes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <ostream>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"
#include "tests/support/vector_match.h"

namespace rad {
namespace {

const std::filesystem::path kCoverage = std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "coverage";

using test::Near;

void expect_triangle(const Scene& scene, std::size_t t, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  ASSERT_LT(t, scene.triangle_count());
  EXPECT_TRUE(Near(scene.corner_position[3 * t], a)) << "triangle " << t << " corner 0";
  EXPECT_TRUE(Near(scene.corner_position[3 * t + 1], b)) << "triangle " << t << " corner 1";
  EXPECT_TRUE(Near(scene.corner_position[3 * t + 2], c)) << "triangle " << t << " corner 2";
}

// One element per triangle, so that each element's reflectance is its whole triangle's.
ElementMesh one_element_per_triangle(const Scene& scene) {
  MeshingOptions options;
  options.max_edge = 100.0;
  return mesh_scene(scene, options);
}

// The area-weighted mean reflectance of the elements cut from source triangle `t`.
glm::dvec3 mean_reflectance(const ElementMesh& mesh, std::size_t t) {
  glm::dvec3 sum(0.0);
  double area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_source_triangle[e] != t) continue;
    sum += mesh.area[e] * mesh.reflectance[e];
    area += mesh.area[e];
  }
  return sum / area;
}

bool any_warning_mentions(const Scene& scene, const std::string& words) {
  return std::any_of(scene.warnings.begin(), scene.warnings.end(),
                     [&](const std::string& w) { return w.find(words) != std::string::npos; });
}

TEST(GltfSparse, SubstitutesIntoABufferViewAndIntoZeros) {
  const Scene scene = load_gltf(kCoverage / "sparse.gltf");
  ASSERT_EQ(scene.triangle_count(), 3u);
  expect_triangle(scene, 0, {0, 0, 0}, {1, 0, 0}, {2, 2, 0});
  expect_triangle(scene, 1, {0, 0, 0}, {2, 2, 0}, {0, 1, 0});
  expect_triangle(scene, 2, {0, 0, 5}, {1, 0, 5}, {0, 1, 5});
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(GltfInterleaved, StridedPositionsColoursAndNormalizedUvs) {
  const Scene scene = load_gltf(kCoverage / "interleaved.gltf");
  ASSERT_EQ(scene.triangle_count(), 2u);
  expect_triangle(scene, 1, {0, 0, 0}, {1, 1, 0}, {0, 1, 0});
  ASSERT_EQ(scene.corner_base_color_uv.size(), 6u);
  EXPECT_TRUE(Near(scene.corner_base_color_uv[1], {1, 0}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[5], {0, 32768.0 / 65535.0}));
  ASSERT_EQ(scene.corner_color.size(), 6u);
  EXPECT_TRUE(Near(scene.corner_color[4], {0, 0, 1}));  // vertex 2, blue
  const ElementMesh mesh = one_element_per_triangle(scene);
  ASSERT_EQ(mesh.element_count(), 2u);
  // A white texture: the reflectance is the mean of the corner colours.
  EXPECT_TRUE(Near(mesh.reflectance[0], glm::dvec3(1.0 / 3.0), 1e-6));
  EXPECT_TRUE(Near(mesh.reflectance[1], {2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0}, 1e-6));
}

TEST(GltfQuantization, IntegerPositionsAndUvsDequantizeThroughTheNodeTransform) {
  const Scene scene = load_gltf(kCoverage / "quantized.gltf");  // requires KHR_mesh_quantization
  ASSERT_EQ(scene.triangle_count(), 4u);
  expect_triangle(scene, 0, {0, 0, 0}, {1, 0, 0}, {1, 1, 0});
  expect_triangle(scene, 1, {0, 0, 0}, {1, 1, 0}, {0, 1, 0});
  expect_triangle(scene, 2, {3, 0, 0}, {4, 0, 0}, {3, 1, 0});
  expect_triangle(scene, 3, {3, 0, 0}, {3, 0, -1}, {4, 0, 0});
  EXPECT_TRUE(Near(scene.corner_base_color_uv[2], {1, 1}));   // normalized u16 65535
  EXPECT_TRUE(Near(scene.corner_base_color_uv[10], {2, 2}));  // plain u8, vertex 3
  const ElementMesh mesh = one_element_per_triangle(scene);
  EXPECT_NEAR(mesh.area[0] + mesh.area[1], 1.0, 1e-12);
  EXPECT_NEAR(mesh.area[3], 0.5, 1e-12);
}

TEST(GltfVertexColours, MultiplyTheBaseColourExceptUnderUnlit) {
  const Scene scene = load_gltf(kCoverage / "vertex_colours.gltf");
  ASSERT_EQ(scene.triangle_count(), 4u);
  const ElementMesh mesh = one_element_per_triangle(scene);
  ASSERT_EQ(mesh.element_count(), 4u);
  const glm::dvec3 base(0.9, 0.6, 0.3);
  EXPECT_TRUE(Near(mesh.reflectance[0], base / 3.0, 1e-6));  // u8 red, green, blue corners
  EXPECT_TRUE(Near(mesh.reflectance[1], base * glm::dvec3(1, 0.5, 0.25), 1e-6));  // float RGB
  EXPECT_TRUE(Near(mesh.reflectance[2], base, 1e-12));                            // no COLOR_0
  EXPECT_TRUE(Near(mesh.reflectance[3], base, 1e-12));  // unlit: COLOR_0 is baked light
  // Finer elements each take the mean of their own part; together they keep the triangle's.
  MeshingOptions fine;
  fine.max_edge = 0.1;
  const ElementMesh finer = mesh_scene(scene, fine);
  EXPECT_GT(finer.element_count(), 100u);
  EXPECT_TRUE(Near(mean_reflectance(finer, 0), base / 3.0, 1e-12));
}

TEST(GltfTexcoords, TheTexturesTexCoordChoosesTheSet) {
  const Scene scene = load_gltf(kCoverage / "two_uv_sets.gltf");
  ASSERT_EQ(scene.corner_base_color_uv.size(), 6u);
  EXPECT_TRUE(Near(scene.corner_base_color_uv[0], {0.25, 0}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[1], {0.75, 0}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[2], {0.75, 0.5}));
}

TEST(GltfTextureTransform, OffsetRotationScaleAndTexCoordOverride) {
  const Scene scene = load_gltf(kCoverage / "texture_transform.gltf");
  EXPECT_FALSE(any_warning_mentions(scene, "KHR_texture_transform"));
  ASSERT_EQ(scene.corner_base_color_uv.size(), 6u);
  // (u, v) from TEXCOORD_1 becomes (3 v + 0.5, -2 u + 0.25).
  EXPECT_TRUE(Near(scene.corner_base_color_uv[0], {0.5, 0.25}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[1], {0.5, -1.75}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[2], {3.5, -1.75}));
  EXPECT_TRUE(Near(scene.corner_base_color_uv[5], {3.5, 0.25}));
  ASSERT_EQ(scene.corner_emissive_uv.size(), 6u);  // untransformed TEXCOORD_0: zeros
  EXPECT_TRUE(Near(scene.corner_emissive_uv[2], {0, 0}));
}

TEST(GltfWrapModes, RepeatClampAndMirrorDifferBeyondTheImage) {
  const Scene scene = load_gltf(kCoverage / "wrap_modes.gltf");
  ASSERT_EQ(scene.textures.size(), 3u);
  EXPECT_EQ(scene.textures[0].wrap_s, WrapMode::Repeat);
  EXPECT_EQ(scene.textures[1].wrap_s, WrapMode::ClampToEdge);
  EXPECT_EQ(scene.textures[2].wrap_s, WrapMode::MirroredRepeat);
  // At u = 1.6: repeat reads u = 0.6, clamp u = 1, mirror u = 0.4 (texel centres 0.25, 0.75).
  EXPECT_NEAR(scene.textures[0].sample({1.6, 0.5}).x, 0.7, 1e-6);
  EXPECT_NEAR(scene.textures[1].sample({1.6, 0.5}).x, 1.0, 1e-6);
  EXPECT_NEAR(scene.textures[2].sample({1.6, 0.5}).x, 0.3, 1e-6);
  // The elements' means over u in [1, 1.5] (the stratified mean is a midpoint rule: 1e-2).
  MeshingOptions options;
  options.max_edge = 0.25;
  const ElementMesh mesh = mesh_scene(scene, options);
  const double expected[] = {0.25, 1.0, 0.875};
  for (std::size_t quad = 0; quad < 3; ++quad) {
    const glm::dvec3 mean =
        0.5 * (mean_reflectance(mesh, 2 * quad) + mean_reflectance(mesh, 2 * quad + 1));
    EXPECT_NEAR(mean.x, expected[quad], 1e-2) << "quad " << quad;
  }
}

TEST(GltfMorphTargets, RestPoseUsesTheMeshOrNodeWeights) {
  const Scene scene = load_gltf(kCoverage / "morph_target.gltf");
  ASSERT_EQ(scene.triangle_count(), 2u);
  expect_triangle(scene, 0, {0, 0, 0}, {1, 0, 0}, {0, 1, 1});  // mesh weight 0.5
  expect_triangle(scene, 1, {5, 0, 0}, {6, 0, 0}, {5, 1, 2});  // node weight 1
  const ElementMesh mesh = one_element_per_triangle(scene);
  EXPECT_NEAR(mesh.area[0], std::sqrt(0.5), 1e-12);  // edges (1, 0, 0) and (0, 1, 1)
}

TEST(GltfSkins, DrawnWithTheNodesTransformAndOneWarning) {
  const Scene scene = load_gltf(kCoverage / "skinned.gltf");
  ASSERT_EQ(scene.triangle_count(), 1u);
  expect_triangle(scene, 0, {0, 0, 3}, {1, 0, 3}, {0, 1, 3});
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("skinned"), std::string::npos) << scene.warnings[0];
  EXPECT_NE(scene.warnings[0].find("joints are ignored"), std::string::npos);
}

TEST(GltfScenes, DefaultSceneChosenSceneAndAMissingOne) {
  const Scene large = load_gltf(kCoverage / "two_scenes.gltf");  // the file's `scene`: 1
  ASSERT_EQ(large.triangle_count(), 2u);
  EXPECT_DOUBLE_EQ(large.corner_position[0].z, 1.0);
  const Scene small = load_gltf(kCoverage / "two_scenes.gltf", LoadOptions{0});
  ASSERT_EQ(small.triangle_count(), 1u);
  expect_triangle(small, 0, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  try {
    load_gltf(kCoverage / "two_scenes.gltf", LoadOptions{2});
    FAIL() << "scene 2 does not exist";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("two_scenes.gltf"), std::string::npos) << message;
    EXPECT_NE(message.find("it has 2 scenes"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST(GltfCameras, OrthographicCameraAndItsProjection) {
  const Scene scene = load_gltf(kCoverage / "orthographic.gltf");
  ASSERT_EQ(scene.cameras.size(), 2u);
  const Camera& plan = scene.cameras[0];
  EXPECT_EQ(plan.name, "Plan");
  EXPECT_TRUE(plan.orthographic);
  EXPECT_DOUBLE_EQ(plan.xmag, 2.0);
  EXPECT_DOUBLE_EQ(plan.ymag, 1.0);
  EXPECT_DOUBLE_EQ(plan.aspect, 2.0);
  EXPECT_TRUE(Near(plan.forward, {0, -1, 0}, 1e-9));
  EXPECT_TRUE(Near(plan.up, {0, 0, -1}, 1e-9));
  EXPECT_EQ(find_camera(scene, "Persp"), 1u);
  EXPECT_EQ(find_camera(scene, "0"), 0u);
  EXPECT_THROW(find_camera(scene, "2"), InputError);
  EXPECT_THROW(find_camera(scene, "Nope"), InputError);

  // The floor's corners land on the corners of the orthographic view, whatever their depth.
  const View view = initial_view(scene, 2.0, 0);
  EXPECT_TRUE(view.orthographic);
  const glm::mat4 clip = view_projection(view, 2.0, glm::dvec3(0.0));
  const glm::vec4 far_right = clip * glm::vec4(2, 0, -1, 1);
  EXPECT_NEAR(far_right.x / far_right.w, 1.0, 1e-6);
  EXPECT_NEAR(far_right.y / far_right.w, 1.0, 1e-6);
  const glm::vec4 near_left = clip * glm::vec4(-2, 0, 1, 1);
  EXPECT_NEAR(near_left.x / near_left.w, -1.0, 1e-6);
  EXPECT_NEAR(near_left.y / near_left.w, -1.0, 1e-6);
  EXPECT_FALSE(initial_view(scene, 2.0, 1).orthographic);
}

struct RequiredExtension {
  const char* file;
  const char* says;  // the extension and the object that carries it
  friend void PrintTo(const RequiredExtension& input, std::ostream* os) { *os << input.file; }
};

class GltfRequiredAndCarried : public testing::TestWithParam<RequiredExtension> {};

// A required extension that some object carries changes data this loader would misread.
TEST_P(GltfRequiredAndCarried, IsRefusedNamingTheExtensionAndItsCarrier) {
  const RequiredExtension& input = GetParam();
  try {
    load_gltf(kCoverage / input.file);
    FAIL() << input.file << " requires an unsupported extension that an object carries";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(input.file), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("requires the extension ") + input.says), std::string::npos)
        << message;
    EXPECT_NE(message.find("which this loader does not support"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, GltfRequiredAndCarried,
    testing::Values(
        RequiredExtension{"required_unsupported.gltf",
                          "EXT_mesh_gpu_instancing (used by nodes[0])"},
        // The scan reads a GLB's JSON chunk.
        RequiredExtension{"required_unsupported.glb", "EXT_mesh_gpu_instancing (used by nodes[0])"},
        RequiredExtension{"required_texture_dds.gltf", "MSFT_texture_dds (used by textures[0])"},
        // Below the top-level arrays, where a check of the top-level objects alone would miss it.
        RequiredExtension{"required_nested.gltf",
                          "EXT_made_up_texture_info (used by "
                          "materials[0].pbrMetallicRoughness.baseColorTexture)"}),
    [](const testing::TestParamInfo<RequiredExtension>& info) {
      std::string name = info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

class GltfRequiredButCarriedByNothing : public testing::TestWithParam<const char*> {};

// Exporters list extensions they did not use; with nothing to misread, the file loads.
TEST_P(GltfRequiredButCarriedByNothing, LoadsWithOneWarningNamingTheExtension) {
  const Scene scene = load_gltf(kCoverage / GetParam());
  EXPECT_EQ(scene.triangle_count(), 1u);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("MSFT_texture_dds"), std::string::npos) << scene.warnings[0];
  EXPECT_NE(scene.warnings[0].find("no object in the file uses it"), std::string::npos)
      << scene.warnings[0];
}

INSTANTIATE_TEST_SUITE_P(Fixtures, GltfRequiredButCarriedByNothing,
                         testing::Values("required_unused.gltf", "required_unused.glb"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param).find(".glb") != std::string::npos
                                      ? "Glb"
                                      : "Gltf";
                         });

TEST(GltfExtensions, OptionalUnknownOnesAreWarnedAboutOnceEach) {
  const Scene scene = load_gltf(kCoverage / "optional_unknown.gltf");
  ASSERT_EQ(scene.warnings.size(), 2u);
  EXPECT_NE(scene.warnings[0].find("EXT_made_up_extension"), std::string::npos);
  EXPECT_NE(scene.warnings[1].find("KHR_materials_specular"), std::string::npos);
  EXPECT_EQ(scene.triangle_count(), 1u);
}

TEST(GltfAlphaModes, MaskLeavesOutTrianglesBelowTheCutoffBlendPassesOneMinusAlpha) {
  const Scene scene = load_gltf(kCoverage / "alpha_modes.gltf");
  // Kept: the opaque half of the cutout texture (x = 2), "Solid" (x = 6), "Glass" (x = 8).
  ASSERT_EQ(scene.triangle_count(), 3u);
  EXPECT_DOUBLE_EQ(scene.corner_position[0].x, 2.0);
  EXPECT_DOUBLE_EQ(scene.corner_position[3].x, 6.0);
  EXPECT_DOUBLE_EQ(scene.corner_position[6].x, 8.0);
  EXPECT_TRUE(any_warning_mentions(scene, "left out 3 triangle(s)"));
  EXPECT_EQ(scene.warnings.size(), 1u);
  // BLEND's alpha is coverage: "Glass" (alpha 0.2) lets 0.8 of the light through as it is and
  // reflects 0.2 of its white.
  const Material& glass = scene.materials[scene.triangle_material[2]];
  EXPECT_EQ(glass.name, "Glass");
  EXPECT_EQ(glass.coverage, 0.2);
  EXPECT_EQ(scene.materials[scene.triangle_material[1]].coverage, 1.0);
  const ElementMesh mesh = mesh_scene(scene);
  ASSERT_EQ(mesh.transmittance.size(), mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const bool blended = mesh.element_material[e] == scene.triangle_material[2];
    EXPECT_EQ(mesh.transmittance[e], glm::dvec3(blended ? 0.8 : 0.0));
    if (blended) {
      EXPECT_EQ(mesh.reflectance[e], glm::dvec3(0.2));
    }
  }
}

TEST(GltfAlphaModes, BlendReadsItsTexturesAlphaAsCoverage) {
  // alpha_modes.gltf's cutout under BLEND: its texture is transparent on the left, opaque on the
  // right; the triangle that MASK keeps (mean alpha above 0.5, at x = 2) passes less than half
  // of the light, the one it leaves out more, and each element of white passes what it does not
  // reflect.
  const Scene scene =
      load_gltf(std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "glass" / "blend_texture.gltf");
  const Material& cutout = scene.materials[0];
  ASSERT_GE(cutout.coverage_texture, 0);
  const Texture& alpha = scene.textures[static_cast<std::size_t>(cutout.coverage_texture)];
  ASSERT_EQ(alpha.texels.size(), 2u);
  EXPECT_EQ(alpha.texels[0], glm::vec3(0.0f));
  EXPECT_EQ(alpha.texels[1], glm::vec3(1.0f));
  const ElementMesh mesh = mesh_scene(scene);
  std::size_t kept = 0, left_out = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 0) continue;
    const double passed = mesh.transmittance[e].x;
    EXPECT_NEAR(passed + mesh.reflectance[e].x, 1.0, 1e-12);
    const bool masked_in = scene.corner_position[3 * mesh.element_source_triangle[e]].x == 2.0;
    EXPECT_EQ(passed < 0.5, masked_in) << "element " << e;
    ++(masked_in ? kept : left_out);
  }
  EXPECT_GT(kept, 0u);
  EXPECT_GT(left_out, 0u);
}

TEST(GltfAlphaModes, BlendMultipliesItsCoverageByTheVertexAlpha) {
  // blend_vertex_alpha.gltf (scripts/make_test_data.py): "Veil" (BLEND, alpha 0.5) over z = 1
  // with COLOR_0's alpha going from 0 at x = 0 to 1 at x = 1, RGBA unsigned short as Blender
  // writes it: affine, so over an element its mean is its value at the centroid, and the
  // element is covered by 0.5 x. Over z = 2 the veil has no COLOR_0: covered 0.5. "Wall"
  // (opaque) at z = 0 has vertex alpha 0.5, which only BLEND reads.
  const Scene scene = load_gltf(std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "glass" /
                                "blend_vertex_alpha.gltf");
  EXPECT_TRUE(scene.warnings.empty());
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_TRUE(scene.materials[0].corner_coverage);
  EXPECT_FALSE(scene.materials[1].corner_coverage);
  ASSERT_EQ(scene.corner_alpha.size(), scene.corner_position.size());
  const ElementMesh mesh = mesh_scene(scene);
  ASSERT_EQ(mesh.transmittance.size(), mesh.element_count());
  std::size_t graded = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const glm::dvec3 c = mesh.centroid[e];
    const double covered = c.z == 0.0 ? 1.0 : c.z == 1.0 ? 0.5 * c.x : 0.5;
    EXPECT_NEAR(mesh.transmittance[e].x, 1.0 - covered, 1e-12) << "element " << e;
    EXPECT_NEAR(mesh.reflectance[e].x, covered, 1e-12) << "element " << e;
    graded += c.z == 1.0;
  }
  EXPECT_GT(graded, 4u);  // several elements on the graded veil, each with its own coverage
}

TEST(GltfTransmission, GlassPassesTTimesItsBaseColourAndReflectsTheRest) {
  const Scene scene =
      load_gltf(std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "glass" / "transmission.gltf");
  EXPECT_TRUE(scene.warnings.empty());
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].transmission, 0.75);
  EXPECT_EQ(scene.materials[1].transmission, 0.5);
  EXPECT_EQ(scene.materials[1].coverage, 0.5);
  const ElementMesh mesh = mesh_scene(scene);
  ASSERT_EQ(mesh.transmittance.size(), mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] == 0) {
      // t x the base colour (0.5, 1, 1) passes, (1 - t) x it reflects.
      EXPECT_EQ(mesh.transmittance[e], glm::dvec3(0.375, 0.75, 0.75));
      EXPECT_EQ(mesh.reflectance[e], glm::dvec3(0.125, 0.25, 0.25));
    } else {
      // Half uncovered passes all; the glass covering the other half passes half of it.
      EXPECT_EQ(mesh.transmittance[e], glm::dvec3(0.75));
      EXPECT_EQ(mesh.reflectance[e], glm::dvec3(0.25));
    }
  }
  // Without such materials the mesh carries no transmittance at all.
  EXPECT_TRUE(mesh_scene(load_gltf(kCoverage / "two_scenes.gltf")).transmittance.empty());
}

TEST(GltfTransmission, TheTexturesRedTimesTheFactorIsEachElementsT) {
  // A unit quad twice. transmission_texture.png's red is 0, 0.4 / 0.2, 0.6 stored linearly (as
  // sRGB they would decode to 0, 0.133 / 0.033, 0.319), its green and blue 1. Both materials
  // read it through TEXCOORD_1; TEXCOORD_0 is (0.75, 0.75) everywhere, where red is 0.6.
  // "Patterned window" maps the quad's (x, y) to 0.25 + 0.5 (x, y), between the texel centres,
  // where the bilinear red is 0.4 x + 0.2 y: affine, so its mean over an element is its value at
  // the element's centroid, and t = 0.5 x that.
  const Scene scene = load_gltf(std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "glass" /
                                "transmission_texture.gltf");
  EXPECT_TRUE(scene.warnings.empty());
  EXPECT_EQ(scene.decoded_images, 1u);  // one image for both materials
  ASSERT_EQ(scene.materials.size(), 2u);
  const int red = scene.materials[0].transmission_texture;
  ASSERT_GE(red, 0);
  EXPECT_EQ(scene.materials[1].transmission_texture, red);
  const Texture& texture = scene.textures[static_cast<std::size_t>(red)];
  ASSERT_EQ(texture.texels.size(), 4u);
  EXPECT_EQ(texture.texels[1], glm::vec3(102.0f / 255.0f));
  const ElementMesh mesh = mesh_scene(scene);
  ASSERT_EQ(mesh.transmittance.size(), mesh.element_count());
  double passed = 0.0, area = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 0) continue;
    const glm::dvec3 c = mesh.centroid[e];
    const double t = 0.5 * (0.4 * c.x + 0.2 * c.y);
    EXPECT_NEAR(mesh.transmittance[e].x, t, 1e-6) << "element " << e;
    EXPECT_NEAR(mesh.reflectance[e].x, 1.0 - t, 1e-6) << "element " << e;
    EXPECT_EQ(mesh.transmittance[e].y, mesh.transmittance[e].x);
    passed += mesh.area[e] * mesh.transmittance[e].x;
    area += mesh.area[e];
  }
  // Over the whole quad red means 0.3, so the window passes 0.15 of the light that arrives.
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_NEAR(passed / area, 0.15, 1e-6);
  EXPECT_GT(mesh.element_count(), 4u);  // several elements, each with its own t
}

TEST(GltfTransmission, ATextureRedOfZeroMakesTheSurfaceOpaque) {
  // "Window on black" has transmissionFactor 1, but its TEXCOORD_1 spans [0, 0.25]^2, where the
  // clamped texture is its red-0 texel: it passes nothing and reflects all of its base colour.
  const Scene scene = load_gltf(std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "glass" /
                                "transmission_texture.gltf");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[1].transmission, 1.0);
  const ElementMesh mesh = mesh_scene(scene);
  ASSERT_EQ(mesh.transmittance.size(), mesh.element_count());
  std::size_t opaque = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != 1) continue;
    EXPECT_EQ(mesh.transmittance[e], glm::dvec3(0.0)) << "element " << e;
    EXPECT_EQ(mesh.reflectance[e], glm::dvec3(0.5, 1.0, 1.0)) << "element " << e;
    ++opaque;
  }
  EXPECT_GT(opaque, 0u);
}

}  // namespace
}  // namespace rad
