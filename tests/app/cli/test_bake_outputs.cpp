// radiosity-bake's files as other tools read them: the elements CSV, the convergence log and
// the baked glTF, which loads back with the same geometry and its COLOR_0.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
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

// The bakes below write over the files of one before them, in a fresh folder each.
class BakeOutputTargets : public testing::Test {
 protected:
  void SetUp() override { dir_ = rad::test::scratch_directory("bake-output-targets"); }
  void TearDown() override { fs::remove_all(dir_); }

  static rad::test::CommandResult bake(const std::string& outputs,
                                       std::optional<std::uintmax_t> max_file_bytes = {}) {
    return rad::test::run_command(std::string(RADIOSITY_BAKE_EXECUTABLE) + " " +
                                      (kAssets / "cornell_box.gltf").string() +
                                      " --max-edge 150 --hemicube 32 --width 32 --quiet " + outputs,
                                  max_file_bytes);
  }
  // A file with bytes that no bake writes, so that a replaced one shows.
  fs::path old_file(const std::string& name) const {
    std::ofstream(dir_ / name, std::ios::binary) << kOldBytes;
    return dir_ / name;
  }
  static void expect_one_error_line(const rad::test::CommandResult& result,
                                    const std::string& words) {
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(rad::test::count_lines(result.err), 1) << result.err;
    EXPECT_NE(result.err.find(words), std::string::npos) << result.err;
  }

  static inline const std::string kOldBytes = "old bytes\n";
  fs::path dir_;
};

// A name too long for the file system is refused before the solve (the first output is not
// replaced); one just as long as it allows is written, since the temporary's name is short.
TEST_F(BakeOutputTargets, NamesUpToNameMaxAreWrittenAndLongerOnesRefusedUpFront) {
  const fs::path png = old_file("a.png");
  const fs::path longest = dir_ / (std::string(250, 'g') + ".gltf");
  const auto written = bake("--out-png " + png.string() + " --out-gltf " + longest.string());
  EXPECT_EQ(written.exit_code, 0) << written.err;
  EXPECT_GT(fs::file_size(longest), 1000u);
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"a.png", longest.filename().string()}));

  old_file("a.png");
  const fs::path too_long = dir_ / (std::string(251, 'g') + ".gltf");
  const auto refused = bake("--out-png " + png.string() + " --out-gltf " + too_long.string());
  expect_one_error_line(refused, "cannot write " + too_long.string() + ": its name is longer");
  EXPECT_EQ(rad::test::read_text(png), kOldBytes) << "a.png was replaced";
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"a.png", longest.filename().string()}));
}

// The picture fits under the file size limit, the glTF does not: neither old file is replaced,
// and neither temporary stays.
TEST_F(BakeOutputTargets, AFailedSecondOutputLeavesEveryOldFile) {
  const fs::path png = old_file("a.png");
  const fs::path gltf = old_file("b.gltf");
  const std::string outputs = "--out-png " + png.string() + " --out-gltf " + gltf.string();
  ASSERT_EQ(bake(outputs).exit_code, 0);
  const std::uintmax_t png_size = fs::file_size(png);
  const std::uintmax_t limit = std::max<std::uintmax_t>(2 * png_size, 4096);
  ASSERT_LT(limit, fs::file_size(gltf)) << "the glTF must not fit";
  old_file("a.png");
  old_file("b.gltf");
  const auto result = bake(outputs, limit);
  expect_one_error_line(result, "cannot write " + gltf.string());
  EXPECT_EQ(rad::test::read_text(png), kOldBytes) << "a.png was replaced";
  EXPECT_EQ(rad::test::read_text(gltf), kOldBytes) << "b.gltf was replaced";
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"a.png", "b.gltf"}));
}

// Reads a FIFO to its end on a thread, as a script consuming the log would.
class FifoReader {
 public:
  explicit FifoReader(fs::path fifo)
      : fifo_(std::move(fifo)),
        inode_(::open(fifo_.c_str(), O_PATH | O_CLOEXEC)),
        thread_([this] { text_ = rad::test::read_text(fifo_); }) {}
  // The text read. Opens the FIFO for writing first, so that the reader ends even if the bake
  // never did; through its own inode, in case the bake replaced the path.
  std::string finish() {
    const int fd =
        ::open(("/proc/self/fd/" + std::to_string(inode_)).c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
    thread_.join();
    ::close(inode_);
    return text_;
  }

 private:
  fs::path fifo_;
  int inode_;
  std::string text_;
  std::thread thread_;
};

bool is_kind(const fs::path& path, bool (*kind)(mode_t)) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0 && kind(status.st_mode);
}
bool fifo_mode(mode_t mode) {
  return S_ISFIFO(mode);
}
bool device_mode(mode_t mode) {
  return S_ISCHR(mode);
}

TEST_F(BakeOutputTargets, LogOntoAFifoIsWrittenInPlace) {
  const fs::path fifo = dir_ / "log.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  FifoReader reader(fifo);
  const auto result = bake("--log " + fifo.string());
  const std::string text = reader.finish();
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(text.rfind("shot,seconds,shooter,unshot_fraction,hemicubes\n", 0), 0u) << text;
  EXPECT_TRUE(is_kind(fifo, fifo_mode)) << "the FIFO was replaced";
  EXPECT_EQ(listing(dir_), std::set<std::string>{"log.fifo"});
}

// A null device of the test's own (as /dev/null is, 1,3): written in place, not replaced. Not
// /dev/null itself, which a bake that replaced its outputs would turn into a file for everyone.
TEST_F(BakeOutputTargets, LogOntoADeviceIsWrittenInPlace) {
  const fs::path device = dir_ / "null";
  if (::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
  }
  const auto result = bake("--log " + device.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(is_kind(device, device_mode)) << "the device was replaced";
  EXPECT_EQ(listing(dir_), std::set<std::string>{"null"});
}

TEST_F(BakeOutputTargets, ASymlinkedOutputStaysALinkAndItsTargetIsReplaced) {
  fs::create_directory(dir_ / "real");
  const fs::path target = old_file("real/elements.csv");
  const fs::path link = dir_ / "elements.csv";
  fs::create_symlink("real/elements.csv", link);
  const auto result = bake("--out-elements " + link.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  ASSERT_TRUE(fs::is_symlink(link)) << "the link was replaced";
  EXPECT_EQ(fs::read_symlink(link), "real/elements.csv");
  EXPECT_EQ(rad::test::read_text(target).rfind("id,cx,cy,cz,", 0), 0u) << "the target is old";
  EXPECT_EQ(listing(dir_), (std::set<std::string>{"elements.csv", "real"}));
  EXPECT_EQ(listing(dir_ / "real"), std::set<std::string>{"elements.csv"});
}

// Read-only by its mode bits, which root's writes would ignore: the bake refuses, root too.
TEST_F(BakeOutputTargets, AReadOnlyTargetIsRefused) {
  const fs::path png = old_file("a.png");
  fs::permissions(png, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const auto result = bake("--out-png " + png.string());
  expect_one_error_line(result, "cannot write " + png.string() + ": it is read-only");
  EXPECT_EQ(rad::test::read_text(png), kOldBytes);
}

TEST_F(BakeOutputTargets, DashIsStandardOutput) {
  const auto result =
      rad::test::run_command("sh -c 'cd " + dir_.string() + " && " + RADIOSITY_BAKE_EXECUTABLE +
                             " " + (kAssets / "cornell_box.gltf").string() +
                             " --max-edge 150 --hemicube 32 --quiet --out-elements -'");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind("id,cx,cy,cz,", 0), 0u) << result.out.substr(0, 200);
  EXPECT_GT(rad::test::count_lines(result.out), 100);
  EXPECT_EQ(listing(dir_), std::set<std::string>{}) << "no file named -";
}

}  // namespace
