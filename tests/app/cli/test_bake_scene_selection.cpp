// radiosity-bake's --scene and --camera on the coverage fixtures (scripts/make_coverage_data.py):
// a missing one is one line and exit 1, and an orthographic camera frames exactly what it should.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

#include <glm/glm.hpp>

#include "radiosity/output/png_io.h"
#include "tests/support/run_command.h"

namespace rad {
namespace {

const std::filesystem::path kCoverage = std::filesystem::path(RADIOSITY_TEST_DATA_DIR) / "coverage";
const std::string kBake = RADIOSITY_BAKE_EXECUTABLE;

TEST(BakeSceneAndCamera, AMissingSceneOrCameraIsOneLineAndExitOne) {
  const std::string scene = (kCoverage / "two_scenes.gltf").string();
  const std::filesystem::path dir = test::scratch_directory("gltf-coverage");
  for (const auto& [flag, words] :
       {std::pair<std::string, std::string>{"--scene 5", "it has 2 scenes"},
        {"--camera Nope", "has no camera \"Nope\""}}) {
    const auto result = test::run_command(kBake + " " + scene + " " + flag + " --out-png " +
                                          (dir / "never.png").string());
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(test::count_lines(result.err), 1) << result.err;
    EXPECT_NE(result.err.find(words), std::string::npos) << result.err;
  }
  const auto chosen = test::run_command(kBake + " " + scene + " --scene 0 --quiet --out-elements " +
                                        (dir / "small.csv").string());
  EXPECT_EQ(chosen.exit_code, 0) << chosen.err;
  // The small scene is one triangle: header plus its elements, fewer than the quad's.
  const auto large = test::run_command(kBake + " " + scene + " --quiet --out-elements " +
                                       (dir / "large.csv").string());
  EXPECT_EQ(large.exit_code, 0) << large.err;
  EXPECT_LT(test::count_lines(test::read_text(dir / "small.csv")),
            test::count_lines(test::read_text(dir / "large.csv")));
}

TEST(BakeSceneAndCamera, OrthographicCameraFramesExactlyTheFloor) {
  const std::filesystem::path dir = test::scratch_directory("gltf-coverage-ortho");
  const std::string scene = (kCoverage / "orthographic.gltf").string();
  auto bake = [&](const std::string& camera) {
    const std::filesystem::path png = dir / (camera + ".png");
    const auto result = test::run_command(kBake + " " + scene + " --camera " + camera +
                                          " --quiet --width 64 --out-png " + png.string());
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return read_png(png);
  };
  auto pixel = [](const Image& image, int x, int y) {
    const std::size_t at = 4 * (static_cast<std::size_t>(y) * image.width + x);
    return glm::ivec3(image.rgba[at], image.rgba[at + 1], image.rgba[at + 2]);
  };
  const Image plan = bake("Plan");
  ASSERT_EQ(plan.width, 64);
  ASSERT_EQ(plan.height, 32);  // xmag / ymag = 2
  const glm::ivec3 centre = pixel(plan, 32, 16);
  EXPECT_GT(centre.r, 50);
  for (const auto& [x, y] : {std::pair{0, 0}, {63, 0}, {0, 31}, {63, 31}}) {
    EXPECT_EQ(pixel(plan, x, y), centre) << "the floor fills the view to pixel " << x << ", " << y;
  }
  // The perspective camera at the same place sees past the floor's edges.
  const Image persp = bake("1");
  EXPECT_NE(pixel(persp, 0, 0), pixel(persp, 32, 16));
}

}  // namespace
}  // namespace rad
