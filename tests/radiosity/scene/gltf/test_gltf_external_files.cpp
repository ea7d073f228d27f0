// Buffers and images named by URI are read only from the scene's folder, and only when they are
// regular files: `..`, its percent-encoded spelling, links out of the folder and names found
// only in the current directory are refused with one line naming the flag that allows them;
// FIFOs and folders are refused without being opened (a FIFO would block the loader).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "tests/support/run_command.h"

namespace rad {
namespace {

namespace fs = std::filesystem;
const fs::path kTestData = RADIOSITY_TEST_DATA_DIR;

// A copy of small_room.gltf in `folder` whose buffer URI is `uri`.
fs::path room_with_buffer(const fs::path& folder, const std::string& uri) {
  std::ifstream in(kTestData / "small_room.gltf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string original = "\"uri\": \"small_room.bin\"";
  const std::size_t at = text.find(original);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, original.size(), "\"uri\": \"" + uri + "\"");
  fs::create_directories(folder);
  const fs::path path = folder / "room.gltf";
  std::ofstream(path) << text;
  return path;
}

// The message load_gltf refuses `path` with ("" when it loads).
std::string refusal(const fs::path& path, bool anywhere = false) {
  LoadOptions options;
  options.files_anywhere = anywhere;
  try {
    load_gltf(path, options);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

class ExternalFiles : public testing::Test {
 protected:
  void SetUp() override {
    root_ = test::scratch_directory("gltf-external") / "root";
    fs::remove_all(root_);
    scene_ = root_ / "scene";
    fs::create_directories(scene_);
    fs::copy_file(kTestData / "small_room.bin", root_ / "outside.bin");  // the canary
  }
  fs::path root_, scene_;
};

TEST_F(ExternalFiles, AFileBesideTheSceneIsRead) {
  fs::copy_file(kTestData / "small_room.bin", scene_ / "inside.bin");
  EXPECT_EQ(refusal(room_with_buffer(scene_, "inside.bin")), "");
  fs::create_directories(scene_ / "data");
  fs::copy_file(kTestData / "small_room.bin", scene_ / "data" / "below.bin");
  EXPECT_EQ(refusal(room_with_buffer(scene_, "data/below.bin")), "") << "folders below are in";
}

TEST_F(ExternalFiles, EscapesFromTheFolderAreRefusedNamingTheFlag) {
  for (const std::string uri :
       {"../outside.bin", "%2e%2e%2foutside.bin", "data/../../outside.bin"}) {
    const std::string message = refusal(room_with_buffer(scene_, uri));
    EXPECT_NE(message.find("outside the scene's folder"), std::string::npos)
        << uri << ": " << message;
    EXPECT_NE(message.find("--allow-outside-files"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(refusal(room_with_buffer(scene_, uri), /*anywhere=*/true), "") << uri;
  }
  // A link inside the folder that points out of it is outside too.
  fs::create_symlink(root_ / "outside.bin", scene_ / "link.bin");
  EXPECT_NE(refusal(room_with_buffer(scene_, "link.bin")).find("outside the scene's folder"),
            std::string::npos);
}

TEST_F(ExternalFiles, FileUrisAreRefusedNamingTheFlagAndReadOnlyWithIt) {
  const std::string outside = (root_ / "outside.bin").string();
  for (const std::string& uri :
       {"file://" + outside, "file:" + outside, "file://localhost" + outside}) {
    const std::string message = refusal(room_with_buffer(scene_, uri));
    EXPECT_NE(message.find("file URI"), std::string::npos) << uri << ": " << message;
    EXPECT_NE(message.find("--allow-outside-files"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(refusal(room_with_buffer(scene_, uri), /*anywhere=*/true), "") << uri;
  }
}

TEST_F(ExternalFiles, AnAbsoluteUriIsRelativeToTheScene) {
  // tinygltf joins it to the scene's folder: /outside.bin is scene/outside.bin, which is absent.
  const std::string message = refusal(room_with_buffer(scene_, (root_ / "outside.bin").string()));
  EXPECT_NE(message, "");
  EXPECT_EQ(message.find("small_room"), std::string::npos);
}

TEST_F(ExternalFiles, TheCurrentDirectoryIsNotSearched) {
  const fs::path previous = fs::current_path();
  fs::current_path(root_);  // outside.bin is in the current directory, not beside the scene
  const std::string message = refusal(room_with_buffer(scene_, "outside.bin"));
  fs::current_path(previous);
  EXPECT_NE(message, "");
  EXPECT_NE(message.find("outside the scene's folder"), std::string::npos) << message;
}

TEST_F(ExternalFiles, FifosAndFoldersAreRefusedWithoutOpeningThem) {
  ASSERT_EQ(::mkfifo((scene_ / "pipe.bin").c_str(), 0600), 0);
  // Opening the FIFO for reading would block this test forever (no writer): it must not be.
  const std::string fifo = refusal(room_with_buffer(scene_, "pipe.bin"));
  EXPECT_NE(fifo.find("not a regular file"), std::string::npos) << fifo;
  fs::create_directories(scene_ / "folder.bin");
  const std::string folder = refusal(room_with_buffer(scene_, "folder.bin"));
  EXPECT_NE(folder.find("not a regular file"), std::string::npos) << folder;
}

}  // namespace
}  // namespace rad
