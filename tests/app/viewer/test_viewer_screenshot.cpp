// The viewer as a script uses it: under Xvfb, --screenshot saves the window once the solver has
// converged, and the picture in the middle of the window is the bake's picture.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "radiosity/output/png_io.h"
#include "tests/support/image_compare.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;

namespace {

const std::string kSettings = " --max-edge 100 --hemicube 64";

// The square of `size` pixels around the centre of an image.
rad::Image centre(const rad::Image& image, int size) {
  rad::Image part{size, size, std::vector<std::uint8_t>(std::size_t(size) * size * 4)};
  const int x0 = image.width / 2 - size / 2, y0 = image.height / 2 - size / 2;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      for (int c = 0; c < 4; ++c) {
        part.rgba[4 * (y * size + x) + c] = image.rgba[4 * ((y0 + y) * image.width + x0 + x) + c];
      }
    }
  }
  return part;
}

// The viewer's window (1280 x 800) once it has converged on the bundled box with `settings`,
// and the bake's 800 x 800 picture of it with the same settings.
struct WindowAndBake {
  rad::Image window, baked;
  std::string viewer_err;
};
WindowAndBake window_and_bake(const std::string& settings, const std::string& scratch,
                              const std::string& viewer_flags = "") {
  const fs::path dir = rad::test::scratch_directory(scratch);
  const fs::path shot = dir / "viewer.png", baked = dir / "bake.png";
  const auto viewer =
      rad::test::run_command(std::string(RADIOSITY_XVFB_RUN) + " -a -s '-screen 0 1400x900x24' " +
                             RADIOSITY_VIEWER_EXECUTABLE + settings + viewer_flags +
                             " --width 1280 --height 800 --screenshot " + shot.string());
  EXPECT_EQ(viewer.exit_code, 0) << viewer.err;
  const auto bake = rad::test::run_command(
      std::string(RADIOSITY_BAKE_EXECUTABLE) + " " + RADIOSITY_ASSETS_DIR "/cornell_box.gltf" +
      settings + " --width 800 --height 800 --quiet --out-png " + baked.string());
  EXPECT_EQ(bake.exit_code, 0) << bake.err;
  if (viewer.exit_code != 0 || bake.exit_code != 0) return {};
  return {rad::read_png(shot), rad::read_png(baked), viewer.err};
}

TEST(ViewerScreenshot, ShowsTheConvergedBakeUnderXvfb) {
  const auto [window, baked, err] = window_and_bake(kSettings, "viewer-test");
  ASSERT_EQ(window.width, 1280);
  ASSERT_EQ(window.height, 800);
  EXPECT_GT(rad::test::mean_channel(window, 0), 40.0) << "not black";
  // Same camera, same vertical field of view, same height: the middle of the window shows
  // what the middle of the bake shows (the back wall and the blocks), pixel for pixel but for
  // anti-aliasing on edges (the bake multisamples).
  const auto difference = rad::test::compare_images(centre(window, 300), centre(baked, 300), 12);
  ASSERT_TRUE(difference.same_size);
  EXPECT_LT(difference.mean_abs, 2.0);
  EXPECT_LT(difference.fraction_over, 0.02);
}

TEST(ViewerScreenshot, ADenseMeshDrawnInPartsEndsAsTheBakesPicture) {
  // 27,760 elements: on llvmpipe the window draws this mesh's first picture, and its new
  // colours, a part per frame, and the screenshot waits for the last colours drawn whole. The
  // picture of the colours before them, which a screenshot taken at once shows, is 1.5 to 2.7
  // levels off on average, a third of its pixels by more than 3; this one 0.17, and 0.6% (the
  // edges, which the bake multisamples).
  const auto [window, baked, err] =
      window_and_bake(" --max-edge 20 --patch-max-edge 200 --hemicube 32 --stop-unshot 0.2",
                      "viewer-parts-test", " --frame-stats");
  ASSERT_EQ(window.width, 1280);
  // Every picture drawn in parts, the first one too, took several frames: the first had taken a
  // single frame of 30 to 100 ms on llvmpipe, which its estimate of the cost had ruled out.
  // (Under Xvfb, llvmpipe draws each of the later colours in parts too; a GPU would draw those
  // at once.)
  unsigned long long whole = 0, in_parts = 0, fewest = 0, most = 0;
  const std::size_t counts = err.find("scene pictures: ");
  ASSERT_NE(counts, std::string::npos) << err;
  ASSERT_EQ(std::sscanf(err.c_str() + counts,
                        "scene pictures: %llu drawn at once, %llu over %llu to %llu", &whole,
                        &in_parts, &fewest, &most),
            4)
      << err;
  EXPECT_GE(in_parts, 1u) << err;
  EXPECT_GE(fewest, 2u) << err;
  const auto difference = rad::test::compare_images(centre(window, 300), centre(baked, 300), 3);
  ASSERT_TRUE(difference.same_size);
  EXPECT_LT(difference.mean_abs, 0.5);
  EXPECT_LT(difference.fraction_over, 0.02);
}

TEST(ViewerScreenshot, StartsFromTheChosenOrthographicCamera) {
  // tests/data/coverage/orthographic.gltf: the "Plan" camera's orthographic view is exactly the
  // floor (2:1, as the window), so it fills the window to its edges; the perspective camera at
  // the same place sees past the floor's edges.
  const fs::path dir = rad::test::scratch_directory("viewer-camera-test");
  const std::string scene = RADIOSITY_TEST_DATA_DIR "/coverage/orthographic.gltf";
  auto shoot = [&](const std::string& camera) {
    const fs::path shot = dir / (camera + ".png");
    const auto viewer = rad::test::run_command(
        std::string(RADIOSITY_XVFB_RUN) + " -a -s '-screen 0 1400x900x24' " +
        RADIOSITY_VIEWER_EXECUTABLE + " " + scene + " --camera " + camera + " --max-edge 0.5" +
        " --width 1000 --height 500 --screenshot " + shot.string());
    EXPECT_EQ(viewer.exit_code, 0) << viewer.err;
    EXPECT_EQ(viewer.err.find("camera"), std::string::npos) << viewer.err;
    return rad::read_png(shot);
  };
  auto pixel = [](const rad::Image& image, int x, int y) {
    const std::size_t at = 4 * (static_cast<std::size_t>(y) * image.width + x);
    return std::array<int, 3>{image.rgba[at], image.rgba[at + 1], image.rgba[at + 2]};
  };
  // Below the panel's title bar, the window's right-hand column: the floor from top to bottom
  // through the orthographic camera; the background there through the perspective one.
  const rad::Image plan = shoot("Plan");
  const rad::Image persp = shoot("Persp");
  ASSERT_EQ(plan.width, 1000);
  const auto floor = pixel(plan, 995, 250);
  for (int y : {40, 498}) EXPECT_EQ(pixel(plan, 995, y), floor) << y;
  const auto background = pixel(persp, 995, 250);
  for (int y : {40, 498}) EXPECT_EQ(pixel(persp, 995, y), background) << y;
  EXPECT_GT(floor[0], background[0] + 5) << "the floor is lit, the background is not";
}

TEST(ViewerScreenshot, AFailureInsideTheFrameLoopStillShutsDownAndSaysWhy) {
  // The file fails to load once the window and ImGui are up; the scripted run then throws from
  // inside the frame loop, and the guards shut down the worker, ImGui and GLFW on the way out.
  const fs::path dir = rad::test::scratch_directory("viewer-failure-test");
  const auto result = rad::test::run_command(
      std::string(RADIOSITY_XVFB_RUN) + " -a " + RADIOSITY_VIEWER_EXECUTABLE + " " +
      RADIOSITY_TEST_DATA_DIR "/bad/malformed_json.gltf --screenshot " +
      (dir / "never.png").string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(rad::test::count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("malformed_json.gltf"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(dir / "never.png"));
}

TEST(ViewerScreenshot, FrameStatsAreReportedWhenAskedFor) {
  const fs::path dir = rad::test::scratch_directory("viewer-stats-test");
  auto run = [&](const std::string& flags) {
    return rad::test::run_command(std::string(RADIOSITY_XVFB_RUN) + " -a " +
                                  RADIOSITY_VIEWER_EXECUTABLE + kSettings + " --frames 5" + flags +
                                  " --screenshot " + (dir / "shot.png").string());
  };
  const auto with = run(" --frame-stats");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.err.find("UI time per frame"), std::string::npos) << with.err;
  const auto without = run("");
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_EQ(without.err.find("UI time per frame"), std::string::npos) << without.err;
}

TEST(ViewerScreenshot, NoDisplayGivesOneClearLine) {
  const auto result = rad::test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " +
                                             std::string(RADIOSITY_VIEWER_EXECUTABLE) +
                                             " --screenshot /tmp/radiosity-never.png");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(rad::test::count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("radiosity-bake"), std::string::npos) << result.err;
}

TEST(ViewerScreenshot, BadUsageExitsTwoWithOneLine) {
  for (const std::string args :
       {"--hemicube", "--hemicube 8", "--view bogus", "--frames 3", "--stop-unshot 2",
        "--frobnicate", "a.gltf b.gltf", "--scene x", "--camera", "--adaptive-resolution maybe"}) {
    const auto result =
        rad::test::run_command(std::string(RADIOSITY_VIEWER_EXECUTABLE) + " " + args);
    EXPECT_EQ(result.exit_code, 2) << args << ": " << result.err;
    EXPECT_EQ(rad::test::count_lines(result.err), 1) << args << ": " << result.err;
  }
  const auto help = rad::test::run_command(std::string(RADIOSITY_VIEWER_EXECUTABLE) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--screenshot", "--frames", "--view", "--max-edge", "--hemicube",
                           "--adaptive-resolution"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
