// radiosity-bake as scripts use it: exit codes, one clear error line for bad input, no partial
// output files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/hostile_gltf.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;
using rad::test::count_lines;
using rad::test::run_command;

namespace {

const std::string kBake = RADIOSITY_BAKE_EXECUTABLE;
const fs::path kData = RADIOSITY_TEST_DATA_DIR;
const fs::path kAssets = RADIOSITY_ASSETS_DIR;

fs::path scratch_png(const std::string& name) {
  static const fs::path dir = rad::test::scratch_directory("bake-cli-test");
  const fs::path path = dir / (name + ".png");
  fs::remove(path);
  return path;
}

struct BadInput {
  std::string file;
  std::string expected_words;  // part of the message a user needs to see
  friend void PrintTo(const BadInput& input, std::ostream* os) { *os << input.file; }
};

class BakeRefusesBadInput : public testing::TestWithParam<BadInput> {};

TEST_P(BakeRefusesBadInput, OneClearLineAndExitCodeOne) {
  const BadInput& input = GetParam();
  const fs::path scene = kData / input.file;
  const fs::path png = scratch_png(fs::path(input.file).stem().string());
  const auto result = run_command(kBake + " " + scene.string() + " --out-png " + png.string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("radiosity-bake: error: "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find(scene.filename().string()), std::string::npos)
      << "the message names the file: " << result.err;
  EXPECT_NE(result.err.find(input.expected_words), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(png)) << "no picture is written for a refused scene";
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BakeRefusesBadInput,
                         testing::Values(BadInput{"bad/does_not_exist.gltf", "cannot open"},
                                         BadInput{"bad/malformed_json.gltf", "malformed_json.gltf"},
                                         BadInput{"bad/missing_buffer.gltf", "missing_buffer.gltf"},
                                         BadInput{"bad/short_buffer.gltf", "short_buffer.gltf"},
                                         BadInput{"bad/accessor_out_of_range.gltf", "accessor"},
                                         BadInput{"bad/index_out_of_range.gltf", "index"},
                                         BadInput{"bad/nan_position.gltf", "position"},
                                         BadInput{"bad/inf_position.gltf", "position"},
                                         BadInput{"bad/degenerate_triangles.gltf", "triangle"},
                                         BadInput{"bad/no_triangles.gltf", "triangle"},
                                         BadInput{"no_emitter.gltf", "emits"},
                                         BadInput{"coverage/required_texture_dds.gltf",
                                                  "MSFT_texture_dds (used by textures[0])"}),
                         [](const testing::TestParamInfo<BadInput>& info) {
                           std::string name = fs::path(info.param.file).stem().string();
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

// The summary line counts every phase, not only the shots: a scene under a sky spends most of
// its time before the first one on a large mesh, and a summary that left it out would lie.
TEST(BakeCli, SummaryTimesEveryPhaseAndCountsTheSkysHemicubes) {
  const fs::path png = scratch_png("summary");
  const auto result =
      run_command(kBake + " " + (kData / "no_emitter.gltf").string() +
                  " --sky 1,1,1 --max-shots 20 --width 32 --out-png " + png.string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string& line = result.err;
  unsigned long long shots = 0, hemicubes = 0;
  double all = 0, load = 0, mesh = 0, light = 0, solve = 0, output = 0;
  const std::size_t at = line.find(" shots, ");
  ASSERT_NE(at, std::string::npos) << line;
  const std::size_t start = line.rfind(", ", at) + 2;
  ASSERT_EQ(std::sscanf(line.c_str() + start, "%llu shots, %llu hemicubes", &shots, &hemicubes), 2)
      << line;
  const std::size_t in_all = line.find(" s in all: ");
  ASSERT_NE(in_all, std::string::npos) << line;
  const std::size_t number = line.rfind(' ', in_all - 1) + 1;
  ASSERT_EQ(std::sscanf(line.c_str() + number,
                        "%lf s in all: load %lf, mesh %lf, lights and sky %lf, solve %lf, "
                        "output %lf",
                        &all, &load, &mesh, &light, &solve, &output),
            6)
      << line;
  EXPECT_EQ(shots, 20u);
  // The lone floor's patches render a sky row each before the shots, and the solve reuses them.
  EXPECT_GE(hemicubes, shots);
  for (double phase : {load, mesh, light, solve, output}) EXPECT_GE(phase, 0.0) << line;
  EXPECT_GT(light, 0.0) << line;
  // Rounded to 0.01 s each; the wall clock holds the phases and a little more.
  EXPECT_LE(load + mesh + light + solve + output, all + 0.05) << line;
}

TEST(BakeCli, HelpDocumentsEveryFlagAndExitsZero) {
  const auto result = run_command(kBake + " --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* flag :
       {"--out-png", "--width", "--height", "--gl", "--max-edge", "--quiet", "--adaptive",
        "--element-budget", "--min-edge", "--adaptive-threshold", "--adaptive-passes",
        "--receiver-side", "--gather-patches", "--group-elements"}) {
    EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
  }
}

TEST(BakeCli, GroupElementsSwitchesTheGroupsOnAndOff) {
  // Elements larger than the Cornell box's triangles: each triangle is a whole element, and a
  // wall's two (one material, one plane, within the element size) receive as one element.
  const std::string coarse = kBake + " " + (kAssets / "cornell_box.gltf").string() +
                             " --max-edge 2000 --patch-max-edge 4000 --width 32 --out-png " +
                             scratch_png("groups").string();
  struct Case {
    const char* flags;
    const char* summary;
  };
  for (const Case& bake : {
           Case{"", "38 elements (17 groups) in 17 patches"},
           Case{" --group-elements off", "38 elements in 17 patches"},
           // Single-level, each patch is one element: a group of them, or a single triangle.
           Case{" --patch-max-edge 0",
                "38 elements (17 groups) in 17 patches, 38 shots, 17 hemicubes"},
           Case{" --patch-max-edge 0 --group-elements off", "38 elements, "},
           // The exact reference shoots from single triangles, whatever the groups' default.
           Case{" --patch-max-edge 0 --form-factors reference", "38 elements, "},
       }) {
    const auto result = run_command(coarse + bake.flags);
    ASSERT_EQ(result.exit_code, 0) << bake.flags << ": " << result.err;
    EXPECT_NE(result.err.find(bake.summary), std::string::npos) << bake.flags << ": " << result.err;
  }
}

TEST(BakeCli, BadUsageExitsTwoWithOneLine) {
  const std::string cornell = (kAssets / "cornell_box.gltf").string();
  const std::string missing = (kData / "bad/does_not_exist.gltf").string();
  for (const std::string& args :
       {std::string(""), cornell, cornell + " --out-png x.png --width 0",
        cornell + " --out-png x.png --width abc", cornell + " --out-png x.png --gl vulkan",
        cornell + " --out-png x.png --max-edge -1", cornell + " --out-png x.png --max-edge nan",
        cornell + " --out-png x.png --frobnicate", cornell + " --out-png",
        cornell + " --out-png x.png --adaptive yes",
        cornell + " --out-png x.png --adaptive-passes 0",
        cornell + " --out-png x.png --adaptive on --form-factors reference",
        cornell + " --out-png x.png --receiver-side every",
        cornell + " --out-png x.png --group-elements yes",
        cornell + " --out-png x.png --receiver-side all --form-factors reference",
        // On a missing scene, so that a value wrongly accepted ends in exit 1, not in a bake:
        // --stop-unshot 0 alone would never end.
        missing + " --out-png x.png --stop-unshot 0", missing + " --out-png x.png --exposure 1e39",
        missing + " --out-png x.png --exposure 1e-50",
        missing + " --out-png x.png --exposure automatic",
        missing + " --out-png x.png --exposure-compensation 21",
        missing + " --out-png x.png --exposure 2 --exposure-compensation 1",
        missing + " --out-png x.png --max-shots 99999999999999999999",
        missing + " --out-png x.png --width 99999999999",
        missing + " --out-png x.png --time-limit -1", missing + " --out-png - --log -",
        missing + " --out-png x.png --max-json-depth 0",
        missing + " --out-png x.png --max-json-depth 5000",
        missing + " --out-png x.png --max-image-pixels 0",
        missing + " --out-png x.png --max-image-pixels 281474976710657",
        missing + " --out-png x.png --max-accessor-bytes 0",
        missing + " --out-png x.png --max-accessor-bytes 4GiB"}) {
    const auto result = run_command(kBake + " " + args);
    EXPECT_EQ(result.exit_code, 2) << args << ": " << result.err;
    EXPECT_EQ(count_lines(result.err), 1) << args << ": " << result.err;
  }
}

// A field of the wrong JSON type, which tinygltf would read as absent (here the room's mesh, so
// the bake would light only the lamp), ends the bake with exit 1 and one line naming its path.
TEST(BakeCli, FieldOfTheWrongTypeIsRefusedByPath) {
  const fs::path dir = rad::test::scratch_directory("bake-cli-schema");
  std::string text = rad::test::read_text(kData / "small_room_embedded.gltf");
  const std::size_t mesh = text.find("\"mesh\": 0");
  ASSERT_NE(mesh, std::string::npos);
  text.replace(mesh, 10, "\"mesh\": \"0\"");
  std::ofstream(dir / "mesh_string.gltf") << text;
  const fs::path png = scratch_png("mesh-string");
  const auto result =
      run_command(kBake + " " + (dir / "mesh_string.gltf").string() + " --out-png " + png.string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("mesh_string.gltf: nodes[1].mesh must be an index, got a string; "
                            "fix the file or re-export it"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(png));
}

// A --max-edge that would make more elements than the machine's memory holds (about 4.4e8 in
// the Cornell box at 0.1) is refused before meshing in one line naming the flag and the count.
TEST(BakeCli, ElementCountPastTheMemoryCapIsRefusedBeforeMeshing) {
  const fs::path png = scratch_png("element-cap");
  const auto result = run_command(kBake + " " + (kAssets / "cornell_box.gltf").string() +
                                  " --max-edge 0.1 --out-png " + png.string());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("--max-edge 0.1 would make at least 4.4"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("e+08 elements, past the limit of "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("use a larger --max-edge (the default for this scene is 60)"),
            std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(png));
}

// Two outputs into one file would keep only the last one written: refused before any work,
// spelled the same or not, and nothing is written.
TEST(BakeCli, TwoOutputsIntoOneFileAreRefused) {
  const fs::path png = scratch_png("same");
  fs::remove(png);
  const std::string bake =
      kBake + " " + (kAssets / "cornell_box.gltf").string() + " --out-png " + png.string();
  for (const std::string& second :
       {" --out-elements " + png.string(),
        " --log " + (png.parent_path() / "." / png.filename()).string()}) {
    const auto result = run_command(bake + second);
    EXPECT_EQ(result.exit_code, 2) << second << ": " << result.err;
    EXPECT_NE(result.err.find("name the same file"), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_FALSE(fs::exists(png));
  }
}

// A value out of range is refused with the range of the type it is stored in, in short form.
TEST(BakeCli, OutOfRangeValuesNameTheRangeInShortForm) {
  const std::string bake =
      kBake + " " + (kData / "bad/does_not_exist.gltf").string() + " --out-png x.png ";
  for (const auto& [args, range] : std::vector<std::pair<std::string, std::string>>{
           {"--exposure 1e39", "between 1.17549e-38 and 3.40282e+38, got 1e39"},
           {"--patch-max-edge 1e301", "between 0 and 1e+300, got 1e301"},
           {"--width 99999999999", "between 1 and 16384, got 99999999999"},
           {"--max-shots 99999999999999999999", "between 0 and 18446744073709551615"},
           {"--max-image-pixels 0", "between 1 and 281474976710656, got 0"},
           {"--max-accessor-bytes 0", "between 1 and 18446744073709551615, got 0"}}) {
    const auto result = run_command(bake + args);
    EXPECT_EQ(result.exit_code, 2) << args << ": " << result.err;
    EXPECT_NE(result.err.find(range), std::string::npos) << args << ": " << result.err;
  }
}

// 0 is "no limit" for --max-shots and --time-limit, and --stop-unshot 0 goes with either.
TEST(BakeCli, ZeroMeansNoLimitAndStopUnshotZeroNeedsALimit) {
  const std::string bake = kBake + " " + (kAssets / "cornell_box.gltf").string() +
                           " --max-edge 150 --hemicube 32 --quiet --out-png " +
                           scratch_png("zero").string();
  for (const std::string& args : {std::string(" --stop-unshot 0 --max-shots 5"),
                                  std::string(" --stop-unshot 0 --time-limit 0.2"),
                                  std::string(" --stop-unshot 0.1 --time-limit 0 --max-shots 0")}) {
    const auto result = run_command(bake + args);
    EXPECT_EQ(result.exit_code, 0) << args << ": " << result.err;
  }
  const auto help = run_command(kBake + " --help");
  for (const char* line : {"--max-shots K           stop after K shots (default 0: no limit)",
                           "--time-limit S          stop after S seconds of solving (default 0: "
                           "no limit)"}) {
    EXPECT_NE(help.out.find(line), std::string::npos) << line;
  }
}

// The loader's bounds on work (issue #14 item 2): each hostile file is refused with exit 1 and one
// line naming the limit's flag, before the work, and no picture is written.
TEST(BakeCli, LoadLimitsRefuseWithOneLineNamingTheirFlag) {
  const fs::path dir = rad::test::scratch_directory("bake-cli-limits");
  fs::create_directories(dir / "large");
  fs::create_directories(dir / "wide");
  fs::create_directories(dir / "zeros");
  const fs::path large = rad::test::textured_scene_with_image(
      kData, dir / "large", rad::test::png_header_only(16384, 16384, 8));
  const fs::path wide = rad::test::textured_scene_with_image(
      kData, dir / "wide",
      rad::test::png_header_only(23171, 23171, 16, rad::test::PngColour::Grey));
  const fs::path zeros = dir / "zeros" / "zeros.gltf";
  std::ofstream(zeros) << rad::test::zero_accessor_gltf(std::uint64_t{1} << 24, 8);
  const fs::path png = dir / "out.png";
  for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
           {large.string(), "past the limit of 67108864; scale it down, or --max-image-pixels"},
           {wide.string() + " --max-image-pixels 1099511627776",
            "at 16 bits per channel, more than the image decoder can hold (2 GiB of pixels) "
            "whatever --max-image-pixels allows"},
           {zeros.string(), "would expand to 10.5 GiB"},
           {zeros.string(), "past the limit of 4 GiB; --max-accessor-bytes raises it"},
           {zeros.string() + " --max-accessor-bytes 1000000000", "past the limit of 954 MiB"}}) {
    // Bounded memory: the refusals come before the gigabytes were asked for.
    const auto result = run_command("sh -c 'ulimit -v 4194304 && exec " + kBake + " " + args +
                                    " --out-png " + png.string() + "'");
    EXPECT_EQ(result.exit_code, 1) << args << ": " << result.err;
    EXPECT_EQ(count_lines(result.err), 1) << args << ": " << result.err;
    EXPECT_NE(result.err.find(words), std::string::npos) << args << ": " << result.err;
    EXPECT_FALSE(fs::exists(png));
  }
}

// Issue #16: a texture with a PNG source beside MSFT_texture_dds bakes (it was refused over the
// .dds no texture reads).
TEST(BakeCli, BakesATextureWhoseDdsExtensionHasAPngSource) {
  const fs::path png = scratch_png("dds-fallback");
  const auto result = run_command(
      kBake + " " + (kData / "texture_sources/breakfast_room.gltf").string() + " --out-png " +
      png.string() + " --width 32 --height 32 --max-edge 1 --hemicube 16 --quiet");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.err.empty()) << result.err;
  EXPECT_TRUE(fs::exists(png));
}

TEST(BakeCli, UnwritableOutputIsBadInputAndLeavesNothing) {
  const fs::path png = fs::temp_directory_path() / "radiosity-no-such-dir" / "out.png";
  const auto result = run_command(kBake + " " + (kAssets / "cornell_box.gltf").string() +
                                  " --out-png " + png.string() + " --width 64");
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_EQ(count_lines(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("out.png"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(png.parent_path()));
}

// A picture baked over an old one that cannot be written whole (the disk fills, here a file
// size limit) is an error, and the old picture is left as it was, with no temporary beside it.
TEST(BakeCli, WritesThePictureAtomically) {
  const fs::path dir = rad::test::scratch_directory("bake-cli-atomic");
  const fs::path png = dir / "cornell.png";
  const std::string bake = kBake + " " + (kAssets / "cornell_box.gltf").string() + " --out-png " +
                           png.string() + " --max-edge 150 --hemicube 32 --quiet";
  const auto first = run_command(bake + " --width 64");
  EXPECT_EQ(first.exit_code, 0) << first.err;
  EXPECT_TRUE(first.err.empty()) << "--quiet prints nothing on success: " << first.err;
  ASSERT_TRUE(fs::exists(png));
  const std::string old_bytes = rad::test::read_text(png);
  ASSERT_GT(old_bytes.size(), 1000u) << "room under the limit for the error line";
  EXPECT_EQ(old_bytes.substr(0, 8), "\x89PNG\r\n\x1a\n");
  auto listing = [&] {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    return names;
  };
  EXPECT_EQ(listing(), std::vector<std::string>{"cornell.png"}) << "no temporary after success";

  // Four times as wide, the new picture is bigger than the old, and so than the limit.
  const auto failed = run_command(bake + " --width 256", old_bytes.size());
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_EQ(count_lines(failed.err), 1) << failed.err;
  EXPECT_NE(failed.err.find("radiosity-bake: error: cannot write " + png.string()),
            std::string::npos)
      << failed.err;
  const std::string now = rad::test::read_text(png);
  EXPECT_TRUE(now == old_bytes) << "the old picture is kept, byte for byte: " << old_bytes.size()
                                << " bytes, now " << now.size();
  EXPECT_EQ(listing(), std::vector<std::string>{"cornell.png"}) << "no temporary after failure";
  fs::remove_all(dir);
}

// A required extension that no object carries is a warning on the way to a picture.
TEST(BakeCli, BakesAFileRequiringAnExtensionNoObjectUses) {
  const fs::path png = scratch_png("required_unused");
  const auto result =
      run_command(kBake + " " + (kData / "coverage" / "required_unused.gltf").string() +
                  " --sky 1,1,1 --max-shots 5 --width 32 --height 32 --out-png " + png.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("radiosity-bake: warning: lists MSFT_texture_dds in "
                            "extensionsRequired, but no object in the file uses it"),
            std::string::npos)
      << result.err;
  EXPECT_TRUE(fs::exists(png));
  fs::remove(png);
}

// Elements of 600 mm: the ceiling's small triangles around the light are whole elements in
// groups. Refinement keeps the groups it leaves whole, dissolves those it refines, and every
// pass's mesh is counted with its groups.
TEST(BakeCli, AdaptiveKeepsTheElementGroupsItLeavesWhole) {
  const auto result = run_command(kBake + " " + (kAssets / "cornell_box.gltf").string() +
                                  " --max-edge 600 --adaptive on --width 32 --out-png " +
                                  scratch_png("adaptive-groups").string());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("(adaptive: 46 elements (34 groups) -> 69 elements (59 groups) -> "),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("groups) in 17 patches (adaptive"), std::string::npos) << result.err;
}

// The refinement passes run, stay within the element budget, and the outputs describe the
// refined mesh.
TEST(BakeCli, AdaptiveRefinesWithinTheBudget) {
  const fs::path csv = rad::test::scratch_directory("bake-adaptive") / "elements.csv";
  const auto result = run_command(kBake + " " + (kAssets / "cornell_box.gltf").string() +
                                  " --out-elements " + csv.string() +
                                  " --max-edge 150 --hemicube 32 --stop-unshot 0.01 --adaptive on "
                                  "--element-budget 600");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("(adaptive: 484 elements -> "), std::string::npos) << result.err;
  // The first mesh's patches (twice the max edge, the default; the blocks' small faces gathered
  // into one patch each, 130 without) shoot in every pass.
  EXPECT_NE(result.err.find("in 124 patches"), std::string::npos) << result.err;
  std::ifstream rows(csv);
  const auto lines = std::count(std::istreambuf_iterator<char>(rows), {}, '\n');
  EXPECT_GT(lines, 484 + 1);
  EXPECT_LE(lines, 600 + 1);  // with the header
  fs::remove(csv);
}

// The furnace (rho 0.9, E 1: B = 10 everywhere) at 3,072 elements in 768 patches and a hemicube
// of N = 32, as a user asks for it: by default its elements scatter by the hemicube's aliasing
// of receivers a few pixels wide; with every shot taken at the receivers, each is right.
TEST(BakeCli, ReceiverSideAllKeepsADenseFurnaceRightOnEveryElement) {
  const fs::path csv = rad::test::scratch_directory("bake-receiver-side") / "elements.csv";
  auto worst_error = [&](const std::string& shots) {
    fs::remove(csv);
    const auto result =
        run_command(kBake + " " + (kAssets / "closed_cube.gltf").string() +
                    " --max-edge 0.1 --hemicube 32 --stop-unshot 1e-4" + " --receiver-side " +
                    shots + " --out-elements " + csv.string());
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_NE(result.err.find("3072 elements in 768 patches"), std::string::npos) << result.err;
    std::ifstream rows(csv);
    std::string line;
    std::getline(rows, line);  // the header; b_r is the 15th column
    double worst = 0.0;
    int count = 0;
    while (std::getline(rows, line)) {
      std::size_t at = 0;
      for (int column = 0; column < 14; ++column) at = line.find(',', at) + 1;
      worst = std::max(worst, std::abs(std::stod(line.substr(at)) / 10.0 - 1.0));
      ++count;
    }
    EXPECT_EQ(count, 3072);
    return worst;
  };
  // Measured 8.8% and 0.08%.
  EXPECT_GT(worst_error("direct"), 0.03);
  EXPECT_LT(worst_error("all"), 5e-3);
  fs::remove(csv);
}

}  // namespace
