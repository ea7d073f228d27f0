// What write_file_atomic promises: a write that fails part-way, or a process killed while
// writing, leaves the old file byte for byte, and a reader never sees a file half replaced. The
// failures are made with RLIMIT_FSIZE, which stops root too and needs no privileges: past the
// limit a write fails with EFBIG when SIGXFSZ is ignored, and the process is killed otherwise.
#include "radiosity/common/atomic_file.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include "radiosity/common/errors.h"
#include "tests/support/run_command.h"

namespace fs = std::filesystem;
using rad::test::read_text;

namespace {

constexpr rlim_t kLimit = 4096;

// Bigger than kLimit, and different from the old bytes from the first byte on.
const std::string kNewBytes = std::string(64 * 1024, 'n');
const std::string kOldBytes = "old contents\n" + std::string(10000, 'o');

class AtomicFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = rad::test::scratch_directory("atomic-file-test");
    target_ = dir_ / "picture.png";
    std::ofstream(target_, std::ios::binary) << kOldBytes;
    ASSERT_TRUE(read_text(target_) == kOldBytes);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Every name in the folder but the target's.
  std::set<std::string> others() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (entry.path() != target_) names.insert(entry.path().filename().string());
    }
    return names;
  }

  std::string old_file_changed() const {
    std::error_code missing;
    return "the old file changed: now " + std::to_string(fs::file_size(target_, missing)) +
           " bytes";
  }

  fs::path dir_;
  fs::path target_;
};

// Runs in the death test's child, so that the limit and the signal disposition stay there.
[[noreturn]] void write_under_the_limit(const fs::path& target, bool ignore_sigxfsz) {
  const rlimit limit{kLimit, kLimit};
  const rlimit no_core{0, 0};  // SIGXFSZ dumps core by default
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0 || ::setrlimit(RLIMIT_CORE, &no_core) != 0) {
    ::_exit(3);
  }
  if (ignore_sigxfsz) std::signal(SIGXFSZ, SIG_IGN);
  try {
    rad::write_file_atomic(target, kNewBytes);
  } catch (const rad::InputError& error) {
    std::fprintf(stderr, "%s\n", error.what());
    ::_exit(0);
  } catch (...) {
    ::_exit(2);
  }
  ::_exit(1);  // the write claimed to succeed
}

TEST_F(AtomicFile, ReplacesTheFileWhileAnOpenReaderKeepsTheOldBytes) {
  // A reader that opened the file before the write goes on reading the old file whole: the new
  // bytes arrive by rename, never by rewriting the file it has open.
  std::ifstream reader(target_, std::ios::binary);
  ASSERT_TRUE(reader);
  rad::write_file_atomic(target_, kNewBytes);
  EXPECT_TRUE(read_text(target_) == kNewBytes);
  const std::string seen{std::istreambuf_iterator<char>(reader), {}};
  EXPECT_TRUE(seen == kOldBytes) << "the reader saw " << seen.size() << " bytes";
  EXPECT_EQ(others(), std::set<std::string>{});
}

TEST_F(AtomicFile, FailedWriteThrowsAndLeavesTheOldFileAndNoTemporary) {
  EXPECT_EXIT(write_under_the_limit(target_, true), testing::ExitedWithCode(0),
              "cannot write .*picture\\.png: writing failed \\(File too large\\)");
  EXPECT_TRUE(read_text(target_) == kOldBytes) << old_file_changed();
  EXPECT_EQ(others(), std::set<std::string>{});
}

// A process killed mid-write has no chance to remove its temporary file. That is accepted: it
// is named .radiosity-<pid>-<n>.tmp, hidden, which nothing that opens the target or globs its
// extension will read, and the target itself still holds the old bytes.
TEST_F(AtomicFile, KilledWriteLeavesTheOldFileAndAtMostANamedTemporary) {
  EXPECT_EXIT(write_under_the_limit(target_, false), testing::KilledBySignal(SIGXFSZ), "");
  EXPECT_TRUE(read_text(target_) == kOldBytes) << old_file_changed();
  const std::set<std::string> left = others();
  EXPECT_LE(left.size(), 1u);
  for (const std::string& name : left) {
    EXPECT_TRUE(std::regex_match(name, std::regex(R"(\.radiosity-[0-9]+-[0-9]+\.tmp)"))) << name;
  }
}

// The temporary's name is short whatever the target's: a name of NAME_MAX characters is written.
TEST_F(AtomicFile, WritesATargetWhoseNameIsAsLongAsTheFileSystemAllows) {
  const fs::path target = dir_ / std::string(255, 'n');
  rad::write_file_atomic(target, kNewBytes);
  EXPECT_TRUE(read_text(target) == kNewBytes);
  EXPECT_EQ(others(), std::set<std::string>{target.filename().string()});
}

TEST_F(AtomicFile, MissingFolderThrowsNamingThePath) {
  const fs::path path = dir_ / "no-such-folder" / "out.png";
  try {
    rad::write_file_atomic(path, kNewBytes);
    ADD_FAILURE() << "writing into a missing folder did not throw";
  } catch (const rad::InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(path.parent_path()));
  EXPECT_EQ(others(), std::set<std::string>{});
}

}  // namespace
