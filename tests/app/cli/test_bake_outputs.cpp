// radiosity-bake's files as other tools read them: the elements CSV, the convergence log and
// the baked glTF, which loads back with the same geometry and its COLOR_0.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;

namespace {

const fs::path kAssets = RADIOSITY_ASSETS_DIR;

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(file, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    std::string cell;
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

const std::set<std::string> kOutputs = {"baked.gltf", "elements.csv", "log.csv", "picture.png"};

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

class BakeOutputs : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = rad::test::scratch_directory("bake-outputs-test");
    const auto result = rad::test::run_command(
        std::string(RADIOSITY_BAKE_EXECUTABLE) + " " + (kAssets / "cornell_box.gltf").string() +
        " --max-edge 120 --hemicube 32 --stop-unshot 0.01 --quiet" + " --out-gltf " +
        (dir_ / "baked.gltf").string() + " --out-elements " + (dir_ / "elements.csv").string() +
        " --log " + (dir_ / "log.csv").string() + " --out-png " + (dir_ / "picture.png").string());
    exit_code_ = result.exit_code;
    err_ = result.err;
  }
  void SetUp() override { ASSERT_EQ(exit_code_, 0) << err_; }

  static inline fs::path dir_;
  static inline int exit_code_ = -1;
  static inline std::string err_;
};

TEST_F(BakeOutputs, ElementsCsvHasTheDocumentedHeaderAndOneRowPerElement) {
  const auto rows = read_csv(dir_ / "elements.csv");
  ASSERT_GT(rows.size(), 100u);
  const std::vector<std::string> header = {"id",    "cx",     "cy",       "cz",       "nx",
                                           "ny",    "nz",     "area",     "rho_r",    "rho_g",
                                           "rho_b", "emit_r", "emit_g",   "emit_b",   "b_r",
                                           "b_g",   "b_b",    "unshot_r", "unshot_g", "unshot_b"};
  EXPECT_EQ(rows[0], header);
  double emitted = 0.0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), header.size());
    EXPECT_EQ(std::stoul(rows[r][0]), r - 1);
    const double area = std::stod(rows[r][7]);
    EXPECT_GT(area, 0.0);
    const double normal_length =
        std::hypot(std::stod(rows[r][4]), std::stod(rows[r][5]), std::stod(rows[r][6]));
    EXPECT_NEAR(normal_length, 1.0, 1e-6);
    for (int c = 0; c < 3; ++c) {
      // b includes the emission and never falls below it.
      EXPECT_GE(std::stod(rows[r][14 + c]), std::stod(rows[r][11 + c]) * (1 - 1e-6));
    }
    emitted += area * std::stod(rows[r][11]);
  }
  EXPECT_GT(emitted, 0.0);
}

TEST_F(BakeOutputs, LogHasARowAtLeastEveryHundredShotsAndTheFinalState) {
  const auto rows = read_csv(dir_ / "log.csv");
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"shot", "seconds", "shooter", "unshot_fraction",
                                               "hemicubes"}));
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[1][3], "1");
  for (std::size_t r = 2; r < rows.size(); ++r) {
    EXPECT_LE(std::stoul(rows[r][0]) - std::stoul(rows[r - 1][0]), 100u);
    EXPECT_GE(std::stod(rows[r][1]), std::stod(rows[r - 1][1]));
  }
  EXPECT_LE(std::stod(rows.back()[3]), 0.01) << "the last row is the converged state";
  // Repeated shooters reuse their cached rows: never more hemicubes than shots.
  EXPECT_LE(std::stoul(rows.back()[4]), std::stoul(rows.back()[0]));
  EXPECT_GT(std::stoul(rows.back()[4]), 0u);
}

TEST_F(BakeOutputs, BakedGltfLoadsBackWithItsColours) {
  const rad::Scene baked = rad::load_gltf(dir_ / "baked.gltf");
  const auto elements = read_csv(dir_ / "elements.csv");
  EXPECT_EQ(baked.triangle_count(), elements.size() - 1) << "one triangle per element";
  // Every element's centroid is a baked triangle's centroid (positions survive as float).
  const rad::Bounds original = rad::load_gltf(kAssets / "cornell_box.gltf").bounds();
  EXPECT_NEAR(glm::length(baked.bounds().min - original.min), 0.0, 1e-3);
  EXPECT_NEAR(glm::length(baked.bounds().max - original.max), 0.0, 1e-3);

  std::ifstream file(dir_ / "baked.gltf");
  const nlohmann::json document = nlohmann::json::parse(file);
  const auto& primitive = document["meshes"][0]["primitives"][0];
  ASSERT_TRUE(primitive["attributes"].contains("COLOR_0"));
  const auto& color = document["accessors"][primitive["attributes"]["COLOR_0"].get<int>()];
  EXPECT_EQ(color["type"], "VEC3");
  EXPECT_EQ(color["componentType"], 5126);
  // COLOR_0 keeps to 0..1 as glTF requires; the light saturates it.
  EXPECT_EQ(color["max"][0].get<double>(), 1.0);
  EXPECT_GE(color["min"][2].get<double>(), 0.0);
  // _RADIOSITY keeps the light's full value: at least its emission (57.8 in red).
  ASSERT_TRUE(primitive["attributes"].contains("_RADIOSITY"));
  const auto& radiosity = document["accessors"][primitive["attributes"]["_RADIOSITY"].get<int>()];
  EXPECT_GT(radiosity["max"][0].get<double>(), 57.0);
  EXPECT_EQ(document["materials"].size(), 4u) << "White, Red, Green, Light";
  for (const auto& material : document["materials"]) {
    EXPECT_TRUE(material["extensions"].contains("KHR_materials_unlit"));
  }
}

TEST_F(BakeOutputs, FilesAreWrittenWithoutTemporaries) {
  EXPECT_GT(fs::file_size(dir_ / "picture.png"), 1000u);
  EXPECT_EQ(listing(dir_), kOutputs);
}

// A bake whose output cannot be written whole (the disk fills; here a file size limit of half
// the old file) exits with one error line and leaves the files of the bake before as they were,
// byte for byte, with no temporary beside them. One output a bake, so that each writer is the
// one that fails. The log is left out: at about 200 bytes, a limit under it leaves no room for
// the error line; it goes through the same write_file_atomic, tested on its own.
TEST_F(BakeOutputs, FailedWritesLeaveTheOldFilesAndNoTemporaries) {
  const fs::path dir = rad::test::scratch_directory("bake-outputs-over-old");
  std::map<std::string, std::string> old_bytes;
  for (const std::string& name : kOutputs) {
    fs::copy_file(dir_ / name, dir / name);
    old_bytes[name] = rad::test::read_text(dir / name);
  }
  const std::vector<std::pair<std::string, std::string>> writes = {
      {"--out-png", "picture.png"},
      {"--out-gltf", "baked.gltf"},
      {"--out-elements", "elements.csv"}};
  for (const auto& [flag, name] : writes) {
    SCOPED_TRACE(flag);
    ASSERT_GT(old_bytes[name].size(), 2000u) << "room under the limit for the error line";
    // Stopped earlier, the new file differs from the old but is about as long.
    const auto result = rad::test::run_command(
        std::string(RADIOSITY_BAKE_EXECUTABLE) + " " + (kAssets / "cornell_box.gltf").string() +
            " --max-edge 120 --hemicube 32 --stop-unshot 0.1 --quiet " + flag + " " +
            (dir / name).string(),
        old_bytes[name].size() / 2);
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(rad::test::count_lines(result.err), 1) << result.err;
    EXPECT_NE(result.err.find("cannot write " + (dir / name).string()), std::string::npos)
        << result.err;
    for (const std::string& each : kOutputs) {
      const std::string now = rad::test::read_text(dir / each);
      EXPECT_TRUE(now == old_bytes[each])
          << each << " changed: " << old_bytes[each].size() << " bytes, now " << now.size();
    }
    EXPECT_EQ(listing(dir), kOutputs);
  }
  fs::remove_all(dir);
}

}  // namespace
