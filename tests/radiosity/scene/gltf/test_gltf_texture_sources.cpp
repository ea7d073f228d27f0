// Which images the glTF loader decodes: only those a material of the chosen scene reads through
// a texture's `source`, each once. Fixtures from scripts/make_texture_source_data.py, whose
// comments give the colours asserted here; a uniform PNG's texture mean over any triangle is its
// colour, sRGB-decoded.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "radiosity/common/errors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/gltf/gltf_reading.h"
#include "radiosity/scene/texture_mean.h"
#include "tests/support/vector_match.h"

namespace rad {
namespace {

const std::filesystem::path kSources =
    std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "texture_sources";

using test::Near;

// glTF's sRGB transfer function, for 8-bit values.
double linear(int byte) {
  const double encoded = byte / 255.0;
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

glm::dvec3 linear(int r, int g, int b) {
  return {linear(r), linear(g), linear(b)};
}

// The mean of triangle `t`'s base colour texture over the triangle.
glm::dvec3 base_color_mean(const Scene& scene, std::size_t t) {
  const Material& material = scene.materials.at(scene.triangle_material.at(t));
  const Texture& texture = scene.textures.at(static_cast<std::size_t>(material.base_color_texture));
  const std::array<glm::dvec2, 3> uv = {scene.corner_base_color_uv[3 * t],
                                        scene.corner_base_color_uv[3 * t + 1],
                                        scene.corner_base_color_uv[3 * t + 2]};
  return texture_mean(texture, uv);
}

std::string all(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

std::size_t warnings_with(const Scene& scene, const std::string& words) {
  return static_cast<std::size_t>(
      std::count_if(scene.warnings.begin(), scene.warnings.end(),
                    [&](const std::string& w) { return w.find(words) != std::string::npos; }));
}

// MSFT_texture_dds beside a PNG `source`, as exporters write it: the PNG is read, the .dds (no
// format stb_image decodes) never, and whether it exists does not matter: nothing looks for it.
TEST(GltfTextureSources, DdsExtensionBesideAPngSourceReadsThePng) {
  for (const char* file : {"dds_fallback.gltf", "dds_missing.gltf"}) {
    SCOPED_TRACE(file);
    const Scene scene = load_gltf(kSources / file);
    ASSERT_EQ(scene.triangle_count(), 2u);
    EXPECT_EQ(scene.decoded_images, 1u);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].name, "marble");
    for (std::size_t t = 0; t < 2; ++t) {
      EXPECT_TRUE(Near(base_color_mean(scene, t), linear(255, 128, 0), 1e-6));
    }
    ASSERT_EQ(scene.warnings.size(), 1u) << all(scene.warnings);
    EXPECT_NE(scene.warnings[0].find("optional extension MSFT_texture_dds"), std::string::npos)
        << scene.warnings[0];
  }
}

TEST(GltfTextureSources, WebpExtensionInAGlbBufferViewIsNotDecoded) {
  const Scene scene = load_gltf(kSources / "webp_fallback.glb");
  EXPECT_EQ(scene.decoded_images, 1u);
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_TRUE(Near(base_color_mean(scene, 0), linear(0, 255, 128), 1e-6));
  EXPECT_EQ(warnings_with(scene, "EXT_texture_webp"), 1u);
}

// Damaged images that no material of the chosen scene reads are never decoded: one no texture
// names, one behind an unused material, one behind a material only scene 1 draws. Choosing
// scene 1 shows that the damage is real.
TEST(GltfTextureSources, DamagedImagesNoMaterialOfTheSceneUsesAreNotDecoded) {
  const Scene scene = load_gltf(kSources / "unused_damaged.gltf");
  EXPECT_EQ(scene.decoded_images, 1u);
  ASSERT_EQ(scene.textures.size(), 1u);
  EXPECT_TRUE(Near(base_color_mean(scene, 0), linear(0, 0, 255), 1e-6));
  ASSERT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.materials[1].name, "Unused");
  EXPECT_EQ(scene.materials[1].base_color_texture, -1);
  EXPECT_EQ(scene.materials[2].base_color_texture, -1);
  EXPECT_TRUE(scene.warnings.empty()) << all(scene.warnings);

  LoadOptions other;
  other.scene = 1;
  try {
    load_gltf(kSources / "unused_damaged.gltf", other);
    ADD_FAILURE() << "loaded a damaged image";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("image 3 \"other\" (other.png) cannot be decoded"), std::string::npos)
        << message;
  }
}

// A texture whose only image is a .dds behind MSFT_texture_dds (no `source`): one warning for
// the texture, though two materials use it, and each material keeps its factor alone (so no
// texture coordinates are needed either).
TEST(GltfTextureSources, TextureWithoutFallbackWarnsOnceAndTheFactorStandsAlone) {
  const Scene scene = load_gltf(kSources / "no_fallback.gltf");
  EXPECT_EQ(scene.decoded_images, 0u);
  EXPECT_TRUE(scene.textures.empty());
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_TRUE(Near(scene.materials[0].base_color, {0.5, 0.25, 1.0}));
  EXPECT_EQ(scene.materials[0].base_color_texture, -1);
  EXPECT_TRUE(Near(scene.materials[1].emission, {1.0, 0.5, 0.0}));
  EXPECT_EQ(scene.materials[1].emissive_texture, -1);
  EXPECT_TRUE(scene.corner_base_color_uv.empty());
  EXPECT_TRUE(scene.corner_emissive_uv.empty());
  EXPECT_EQ(warnings_with(scene, "texture 0 "), 1u);
  EXPECT_EQ(warnings_with(scene,
                          "has no PNG or JPEG image (no `source`; only MSFT_texture_dds, "
                          "which this loader does not read); the material's factor is "
                          "used alone"),
            1u);
}

// One image behind three textures (two repeat, one clamps), each with a material: decoded once,
// two scene textures with the same texels.
TEST(GltfTextureSources, ImageSharedByTexturesIsDecodedOnce) {
  const Scene scene = load_gltf(kSources / "shared_image.gltf");
  EXPECT_EQ(scene.decoded_images, 1u);
  ASSERT_EQ(scene.textures.size(), 2u);
  ASSERT_EQ(scene.materials.size(), 3u);
  EXPECT_EQ(scene.materials[0].base_color_texture, scene.materials[2].base_color_texture);
  EXPECT_NE(scene.materials[0].base_color_texture, scene.materials[1].base_color_texture);
  EXPECT_EQ(scene.textures[0].wrap_s, WrapMode::Repeat);
  EXPECT_EQ(scene.textures[1].wrap_s, WrapMode::ClampToEdge);
  EXPECT_EQ(scene.textures[0].texels, scene.textures[1].texels);
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    EXPECT_TRUE(Near(base_color_mean(scene, t), linear(255, 255, 0), 1e-6)) << t;
  }
}

// The breakfast room's shape (issue #16's target): 14 materials, 6 images of which 3 are .dds
// behind MSFT_texture_dds beside PNG sources. It loads with the one warning about the optional
// extension, decodes the three PNGs, and each textured material sees its PNG's colour.
TEST(GltfTextureSources, BreakfastRoomShapeLoadsWithCorrectTextureMeans) {
  const Scene scene = load_gltf(kSources / "breakfast_room.gltf");
  ASSERT_EQ(scene.materials.size(), 14u);
  ASSERT_EQ(scene.triangle_count(), 28u);
  EXPECT_EQ(scene.decoded_images, 3u);
  ASSERT_EQ(scene.textures.size(), 3u);
  ASSERT_EQ(scene.warnings.size(), 1u) << all(scene.warnings);
  const std::array<glm::dvec3, 3> colours = {linear(255, 128, 0), linear(64, 255, 192),
                                             linear(192, 64, 128)};
  for (std::size_t m = 0; m < 3; ++m) {
    SCOPED_TRACE("material " + std::to_string(m));
    EXPECT_EQ(scene.materials[m].base_color_texture, static_cast<int>(m));
    EXPECT_TRUE(Near(base_color_mean(scene, 2 * m), colours[m], 1e-6));
    EXPECT_TRUE(Near(base_color_mean(scene, 2 * m + 1), colours[m], 1e-6));
  }
  EXPECT_EQ(scene.materials[3].base_color_texture, 0);
  EXPECT_TRUE(Near(scene.materials[3].base_color, glm::dvec3(0.5)));
  for (std::size_t m = 4; m < 14; ++m) {
    EXPECT_EQ(scene.materials[m].base_color_texture, -1);
    EXPECT_TRUE(Near(scene.materials[m].base_color, glm::dvec3(m / 16.0))) << m;
  }
  EXPECT_TRUE(Near(scene.materials[13].emission, glm::dvec3(1.0)));
}

// The image files parsing leaves unopened, found in the JSON by a pass over its bytes: as
// tinygltf names them (the folder joined with the percent-decoded URI, JSON escapes decoded),
// without data URIs, without a file a buffer also names, and only from the top-level arrays.
TEST(GltfTextureSources, ImageFilesAreNamedAsTinygltfAsksForThem) {
  const std::string json = R"({"asset":{"version":"2.0","extras":{"images":[{"uri":"no.png"}]}},
    "buffers":[{"byteLength":4,"uri":"shared.bin"},{"uri":"data:application/octet-stream;base64,AAAA"}],
    "images":[{"name":"a \"quoted\" \\ name","uri":"tex\/a%20b.png"},
              {"uri":"data:image/png;base64,iVBORw0KGgo="},
              {"extras":{"uri":"nested.png"},"uri":"caf\u00e9+1.png"},
              {"uri":"shared.bin"}]})";
  const std::set<std::string> paths = gltf::image_file_paths(json, "scene");
  EXPECT_EQ(paths, (std::set<std::string>{"scene/tex/a b.png", "scene/caf\xc3\xa9 1.png"}));
  EXPECT_EQ(gltf::image_file_paths(json, ""),
            (std::set<std::string>{"tex/a b.png", "caf\xc3\xa9 1.png"}));
}

}  // namespace
}  // namespace rad
