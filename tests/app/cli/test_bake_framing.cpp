// issue #13's target: a room exported the way Blender does it (doubleSided, metres, +Y up, lit
// by an emissive plane of emission 1), baked with no flags, with or without a camera, gives a
// picture of its lit inside with a mean between 0.2 and 0.8 (sRGB-encoded values, 0..1).
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "radiosity/output/png_io.h"
#include "tests/support/blender_room.h"
#include "tests/support/image_compare.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;

namespace {

struct Bake {
  rad::test::CommandResult result;
  rad::Image image;
};

Bake bake(const fs::path& scene, const std::string& flags = "") {
  const fs::path out =
      scene.parent_path() /
      (scene.stem().string() + std::to_string(std::hash<std::string>()(flags)) + ".png");
  Bake bake;
  bake.result = rad::test::run_command(std::string(RADIOSITY_BAKE_EXECUTABLE) + " " +
                                       scene.string() + " --out-png " + out.string() + flags);
  if (bake.result.exit_code == 0) bake.image = rad::read_png(out);
  return bake;
}

// The mean over the pixels and the colour channels, 0..1.
double mean(const rad::Image& image) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) sum += rad::test::mean_channel(image, c);
  return sum / (3.0 * 255.0);
}

// The share of pixels where no surface was drawn (the bake's background is black) or that show
// a surface's unlit back: from inside a closed room, next to none.
double black_fraction(const rad::Image& image) {
  std::size_t black = 0;
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    const auto* rgb = &image.rgba[4 * p];
    black += rgb[0] <= 2 && rgb[1] <= 2 && rgb[2] <= 2;
  }
  return static_cast<double>(black) / pixels;
}

class BlenderRoom : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = rad::test::scratch_directory("bake-framing-test");
    no_camera_ = rad::test::write_blender_room(folder_, "room");
    with_camera_ = rad::test::write_blender_room(
        folder_, "room_camera", {.camera = true, .emissive_strength_extension = true});
  }
  static inline fs::path folder_, no_camera_, with_camera_;
};

TEST_F(BlenderRoom, WithoutACameraNoFlagsShowItsLitInside) {
  const Bake result = bake(no_camera_);
  ASSERT_EQ(result.result.exit_code, 0) << result.result.err;
  EXPECT_NE(result.result.err.find("(automatic)"), std::string::npos) << result.result.err;
  EXPECT_EQ(result.image.width, 512);
  EXPECT_EQ(result.image.height, 512);
  EXPECT_GT(mean(result.image), 0.2);
  EXPECT_LT(mean(result.image), 0.8);
  EXPECT_LT(black_fraction(result.image), 0.01);
  // From inside, along the longest extent (x) towards -x: the red wall is in the middle.
  const auto* middle = &result.image.rgba[4 * (256 * 512 + 256)];
  EXPECT_GT(middle[0], 2 * middle[1]) << "the red wall faces the eye";
  EXPECT_GT(middle[0], 100);
}

TEST_F(BlenderRoom, WithItsCameraNoFlagsShowItsLitInside) {
  const Bake result = bake(with_camera_);
  ASSERT_EQ(result.result.exit_code, 0) << result.result.err;
  EXPECT_EQ(result.image.height, 288) << "the camera's 16:9";
  EXPECT_GT(mean(result.image), 0.2);
  EXPECT_LT(mean(result.image), 0.8);
  EXPECT_LT(black_fraction(result.image), 0.01);
}

TEST_F(BlenderRoom, FixedExposureOneIsTheOldDarkPicture) {
  // What the bake did before it chose the exposure: emission 1 lights a room of 75 m^2 of walls
  // to a few hundredths.
  const Bake fixed = bake(no_camera_, " --exposure 1 --width 64");
  ASSERT_EQ(fixed.result.exit_code, 0) << fixed.result.err;
  EXPECT_NE(fixed.result.err.find("exposure 1 (as given)"), std::string::npos) << fixed.result.err;
  EXPECT_LT(mean(fixed.image), 0.2);
}

TEST_F(BlenderRoom, ExposureAutoIsTheDefaultAndAFixedOneExcludesCompensation) {
  const Bake automatic = bake(no_camera_, " --width 64 --exposure auto --quiet");
  const Bake by_default = bake(no_camera_, " --width 64 --quiet --exposure-compensation 0");
  ASSERT_EQ(automatic.result.exit_code, 0) << automatic.result.err;
  ASSERT_EQ(by_default.result.exit_code, 0) << by_default.result.err;
  EXPECT_EQ(automatic.image.rgba, by_default.image.rgba);
  const Bake both = bake(no_camera_, " --exposure 2 --exposure-compensation 1");
  EXPECT_EQ(both.result.exit_code, 2);
  EXPECT_NE(both.result.err.find("--exposure-compensation adjusts --exposure auto"),
            std::string::npos)
      << both.result.err;
}

TEST_F(BlenderRoom, CompensationBrightensTheAutomaticExposure) {
  const Bake automatic = bake(no_camera_, " --width 64");
  const Bake brighter = bake(no_camera_, " --width 64 --exposure-compensation 1");
  ASSERT_EQ(automatic.result.exit_code, 0) << automatic.result.err;
  ASSERT_EQ(brighter.result.exit_code, 0) << brighter.result.err;
  EXPECT_GT(mean(brighter.image), mean(automatic.image) + 0.05);
}

}  // namespace
