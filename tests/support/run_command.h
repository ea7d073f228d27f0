#pragma once
// Runs a shell command for end-to-end tests and captures its exit code, stdout and stderr.

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace rad::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A fresh scratch directory of this test process. CTest runs each test case as its own process,
// several at once, so a directory shared by name between processes would race.
inline std::filesystem::path scratch_directory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("radiosity-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `max_file_bytes`, when given, limits every file the command writes (RLIMIT_FSIZE) with
// SIGXFSZ ignored, so that a write past it fails with EFBIG as on a full disk, and the command
// carries on to report it. Unlike a small filesystem this needs no privileges, and unlike
// permission bits it holds for root. The captured stdout and stderr are files too: the limit
// must leave room for what the command prints.
inline CommandResult run_command(const std::string& command,
                                 std::optional<std::uintmax_t> max_file_bytes = std::nullopt) {
  static int counter = 0;
  const auto base =
      std::filesystem::temp_directory_path() /
      ("radiosity-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const std::string out_path = base.string() + ".out";
  const std::string err_path = base.string() + ".err";
  const std::string full = "timeout 300 " + command + " </dev/null >" + out_path + " 2>" + err_path;
  int status = -1;
  if (!max_file_bytes) {
    status = std::system(full.c_str());
  } else if (const pid_t child = ::fork(); child == 0) {
    // An ignored signal stays ignored across exec, and the limit is inherited.
    const rlimit limit{*max_file_bytes, *max_file_bytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    std::signal(SIGXFSZ, SIG_IGN);
    ::execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  } else if (child > 0) {
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  }
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  result.out = read_text(out_path);
  result.err = read_text(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

inline int count_lines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  if (!text.empty() && text.back() != '\n') ++lines;
  return lines;
}

}  // namespace rad::test
