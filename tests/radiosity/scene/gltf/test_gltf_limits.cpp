// The loader's bounds on work a small file can ask for, checked before the work: image sizes
// from their headers before decoding (--max-image-pixels, and stb_image's 16-bit path), and the
// bytes the scene's accessors expand to before any is read (--max-accessor-bytes).

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/resource.h>

#include "radiosity/common/errors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "tests/support/hostile_gltf.h"
#include "tests/support/run_command.h"

namespace rad {
namespace {

const std::filesystem::path kData = RADIOSITY_TEST_DATA_DIR;

// The message load_gltf refuses `path` with; a failure if it loads.
std::string refusal(const std::filesystem::path& path, const LoadOptions& options = {}) {
  try {
    load_gltf(path, options);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << path << " loaded";
  return {};
}

bool contains(const std::string& text, const std::string& words) {
  return text.find(words) != std::string::npos;
}

// The most memory this process has held, in bytes.
std::uint64_t peak_memory() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;
}

// A 16k x 16k PNG of a few hundred bytes (its header) is refused from the header, naming the
// limit and its flag; a higher limit lets the loader go on to decode it (and find no pixels).
TEST(GltfLimits, ImageOverThePixelLimitIsRefusedFromItsHeader) {
  const auto dir = test::scratch_directory("gltf-image-limit");
  const auto scene =
      test::textured_scene_with_image(kData, dir, test::png_header_only(16384, 16384, 8));
  const std::string message = refusal(scene);
  EXPECT_TRUE(contains(message,
                       "image 0 \"checker\" (checker_2x2.png) is 16384 x 16384 = "
                       "268435456 pixels, past the limit of 67108864"))
      << message;
  EXPECT_TRUE(contains(message, "--max-image-pixels")) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;

  LoadOptions raised;
  raised.max_image_pixels = 16384 * 16384;
  EXPECT_TRUE(contains(refusal(scene, raised), "cannot be decoded")) << refusal(scene, raised);
}

// The limit is exact: the 2 x 2 checker passes at 4 pixels and is refused at 3.
TEST(GltfLimits, PixelLimitIsExact) {
  LoadOptions four;
  four.max_image_pixels = 4;
  EXPECT_EQ(load_gltf(kData / "textured.gltf", four).decoded_images, 1u);
  LoadOptions three;
  three.max_image_pixels = 3;
  EXPECT_TRUE(contains(refusal(kData / "textured.gltf", three), "past the limit of 3"));
}

// Issue #14's first row: a 23171 x 23171 16-bit grey PNG overflowed stb_image's 16-bit
// conversion to the 4 channels tinygltf asked for (4 x 2 x pixels wraps in 32 bits). The pixel
// limit refuses it first; raised past it, the 16-bit bound still does, before decoding, whatever
// the flag allows. (stb_image's own header check already turns away RGBA at that size.)
TEST(GltfLimits, SixteenBitImageStbCannotHoldIsRefusedBeforeDecoding) {
  const auto dir = test::scratch_directory("gltf-16-bit");
  const auto scene = test::textured_scene_with_image(
      kData, dir, test::png_header_only(23171, 23171, 16, test::PngColour::Grey));
  EXPECT_TRUE(contains(refusal(scene), "--max-image-pixels")) << refusal(scene);
  LoadOptions raised;
  raised.max_image_pixels = std::uint64_t{1} << 40;
  const std::string message = refusal(scene, raised);
  EXPECT_TRUE(contains(message,
                       "is 23171 x 23171 at 16 bits per channel, more than the image "
                       "decoder can hold (2 GiB of pixels) whatever --max-image-pixels "
                       "allows"))
      << message;
  // At 8 bits, one pixel less a side fits the bound (4 x 23170^2 < 2^31): it is decoded (and
  // found to have no pixels).
  const auto eight_bit = test::textured_scene_with_image(
      kData, test::scratch_directory("gltf-8-bit"),
      test::png_header_only(23170, 23170, 8, test::PngColour::Grey));
  EXPECT_TRUE(contains(refusal(eight_bit, raised), "cannot be decoded")) << refusal(eight_bit);
}

// An image no material uses is not looked at, however large its header says it is.
TEST(GltfLimits, UnusedHugeImageIsNotLookedAt) {
  const auto dir = test::scratch_directory("gltf-unused-huge");
  std::ifstream in(kData / "textured.gltf");
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string images = "\"images\": [";
  json.insert(json.find(images) + images.size(), R"({"name":"huge","uri":"huge.png"},)");
  // The used image is now image 1.
  for (std::size_t at; (at = json.find("\"source\": 0")) != std::string::npos;) {
    json.replace(at, 11, "\"source\": 1");
  }
  std::ofstream(dir / "textured.gltf") << json;
  std::filesystem::copy_file(kData / "textured.bin", dir / "textured.bin");
  std::filesystem::copy_file(kData / "checker_2x2.png", dir / "checker_2x2.png");
  std::ofstream(dir / "huge.png", std::ios::binary)
      << test::png_header_only(1u << 20, 1u << 20, 16);
  const Scene scene = load_gltf(dir / "textured.gltf");
  EXPECT_EQ(scene.decoded_images, 1u);
  EXPECT_EQ(scene.textures.at(0).width, 2);
}

// Issue #14's accessor row: accessors without a buffer view, 2^24 elements, shared by 8
// primitives: 8.1 GB before an out-of-memory error that blamed --max-edge. Refused before any
// accessor is read: 8 uses x 2^24 x (24 bytes a position, 4 an index of the implicit list, 56 a
// corner) = 10.5 GiB, in well under a second and without the memory.
TEST(GltfLimits, AccessorsExpandingPastTheLimitAreRefusedBeforeReading) {
  const auto dir = test::scratch_directory("gltf-accessor-limit");
  const auto path = dir / "zeros.gltf";
  std::ofstream(path) << test::zero_accessor_gltf(std::uint64_t{1} << 24, 8);
  const auto start = std::chrono::steady_clock::now();
  const std::string message = refusal(path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(message, path.string() +
                         ": its accessors would expand to 10.5 GiB as the scene reads them "
                         "(values and triangle corners, a shared accessor once per use), past "
                         "the limit of 4 GiB; --max-accessor-bytes raises it");
  EXPECT_LT(seconds, 1.0);
  EXPECT_LT(peak_memory(), std::uint64_t{512} << 20);
}

// The count is exact: 2 primitives sharing 3-element accessors expand to 2 x 3 x 84 = 504
// bytes. At 503 they are refused; at 504 the loader reads them (and then finds the zeros
// degenerate).
TEST(GltfLimits, AccessorLimitIsExact) {
  const auto dir = test::scratch_directory("gltf-accessor-exact");
  const auto path = dir / "small.gltf";
  std::ofstream(path) << test::zero_accessor_gltf(3, 2);
  LoadOptions limit;
  limit.max_accessor_bytes = 503;
  EXPECT_TRUE(contains(refusal(path, limit), "expand to 504 bytes")) << refusal(path, limit);
  limit.max_accessor_bytes = 504;
  EXPECT_TRUE(contains(refusal(path, limit), "degenerate")) << refusal(path, limit);
}

}  // namespace
}  // namespace rad
