// radiosity-bake on scenes that bring no light of their own: refused with one line that names
// the ways to light them, solved exactly under --sky, and lit by the file's punctual lights.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_command.h"

namespace {

const std::filesystem::path kTestData = RADIOSITY_TEST_DATA_DIR;
const std::string kBake = RADIOSITY_BAKE_EXECUTABLE;

TEST(LightsBake, RefusesASceneWithoutAnyLightNamingTheWaysToLightIt) {
  const auto dir = rad::test::scratch_directory("lights-bake");
  const auto result =
      rad::test::run_command(kBake + " " + (kTestData / "no_emitter.gltf").string() +
                             " --out-png " + (dir / "x.png").string());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find("--sky"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("KHR_lights_punctual"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(LightsBake, SolvesUnderASkyAndUnderTheFilesLights) {
  const auto dir = rad::test::scratch_directory("lights-bake");
  const auto sky = rad::test::run_command(kBake + " " + (kTestData / "no_emitter.gltf").string() +
                                          " --quiet --sky 1,0.5,0.25 --out-elements " +
                                          (dir / "sky.csv").string());
  ASSERT_EQ(sky.exit_code, 0) << sky.err;
  // A lone floor sees the whole sky: B = rho S = 0.5 S on every element (columns b_r..b_b).
  std::istringstream csv(rad::test::read_text(dir / "sky.csv"));
  std::string line;
  std::getline(csv, line);  // the header
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> values;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    ASSERT_EQ(values.size(), 20u) << line;
    EXPECT_NEAR(values[14], 0.5, 1e-9) << line;
    EXPECT_NEAR(values[15], 0.25, 1e-9) << line;
    EXPECT_NEAR(values[16], 0.125, 1e-9) << line;
    ++rows;
  }
  EXPECT_GT(rows, 0);
  const auto lit = rad::test::run_command(kBake + " " + (kTestData / "lights.gltf").string() +
                                          " --quiet --out-png " + (dir / "lights.png").string());
  EXPECT_EQ(lit.exit_code, 0) << lit.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "lights.png"));
  for (const char* bad : {"1,2", "1,2,x", "1,-1,1", "1,2,3,4"}) {
    const auto usage =
        rad::test::run_command(kBake + " " + (kTestData / "no_emitter.gltf").string() + " --sky " +
                               bad + " --out-png " + (dir / "bad.png").string());
    EXPECT_EQ(usage.exit_code, 2) << bad << ": " << usage.err;
  }
}

}  // namespace
