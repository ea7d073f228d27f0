#include "radiosity/common/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "radiosity/common/errors.h"

namespace fs = std::filesystem;

namespace rad {
namespace {

constexpr int kMaxLinks = 40;  // the kernel's own limit before ELOOP

[[noreturn]] void refuse(const fs::path& path, const std::string& why) {
  throw InputError("cannot write " + path.string() + ": " + why);
}

[[noreturn]] void refuse_with_errno(const fs::path& path, const std::string& what) {
  refuse(path, what + " (" + std::strerror(errno) + ")");
}

fs::path folder_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path(".");
}

// The file that `path` names once its symbolic links are followed; it may not exist yet (a
// dangling link is written through too).
fs::path follow_links(const fs::path& path) {
  fs::path target = path;
  for (int hop = 0; hop < kMaxLinks; ++hop) {
    struct stat status {};
    if (::lstat(target.c_str(), &status) != 0 || !S_ISLNK(status.st_mode)) return target;
    const fs::path link = fs::read_symlink(target);
    target = link.is_absolute() ? link : folder_of(target) / link;
  }
  refuse(path, "too many levels of symbolic links");
}

// A short name, so that no target name can push it past NAME_MAX; hidden, and with an extension
// that nothing opening or globbing the target will read. The process id and a counter keep two
// bakes, and two outputs of one bake, apart.
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return folder_of(target) /
         (".radiosity-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp");
}

int create_temporary(const fs::path& temporary) {
  // O_NOFOLLOW: a link planted under the temporary's name must not redirect the write.
  return ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
}

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
  return true;
}

// The existing target's kind: what may be written and how. Returns true for a device or a FIFO,
// written in place.
bool check_existing_target(const fs::path& path, const fs::path& target) {
  struct stat status {};
  if (::stat(target.c_str(), &status) != 0) {
    if (errno == ENAMETOOLONG) refuse(path, "its name is longer than the file system allows");
    if (errno != ENOENT) refuse_with_errno(path, "cannot look it up");
    std::error_code error;
    if (!fs::is_directory(folder_of(target), error)) {
      refuse(path, "the folder " + folder_of(target).string() +
                       " does not exist; create it or choose another path");
    }
    return false;
  }
  if (S_ISDIR(status.st_mode)) refuse(path, "it is a folder; give a file name");
  if (S_ISCHR(status.st_mode) || S_ISBLK(status.st_mode) || S_ISFIFO(status.st_mode)) return true;
  if (!S_ISREG(status.st_mode)) refuse(path, "it is not a regular file, a device or a FIFO");
  // The mode bits, not access(): root may write anything, yet a file made read-only says that
  // it is not to be replaced.
  if ((status.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0) {
    refuse(path, "it is read-only; make it writable or choose another path");
  }
  return false;
}

// The mode of the file the temporary replaces, so that a rewrite keeps its permissions.
void keep_mode(int fd, const fs::path& target) {
  struct stat status {};
  if (::stat(target.c_str(), &status) == 0) ::fchmod(fd, status.st_mode & 07777);
}

// Standard output, or the device or FIFO that `target` is: opened for writing, never replaced.
void write_in_place(const fs::path& path, const fs::path& target, std::string_view bytes) {
  const bool is_stdout = path == "-";
  if (is_stdout) std::fflush(stdout);  // nothing printed before may come after the bytes
  const int fd =
      is_stdout ? STDOUT_FILENO : ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) refuse_with_errno(path, "cannot open it");
  const bool written = write_all(fd, bytes);
  const bool closed = is_stdout || ::close(fd) == 0;
  if (!written || !closed) refuse_with_errno(path, "writing failed");
}

}  // namespace

OutputFiles::~OutputFiles() {
  remove_temporaries();
}

void OutputFiles::add(const fs::path& path) {
  Output output;
  output.path = path;
  output.target = path;
  output.in_place = path == "-";
  if (!output.in_place) {
    output.target = follow_links(path);
    output.in_place = check_existing_target(path, output.target);
  }
  if (!output.in_place) {
    output.temporary = temporary_beside(output.target);
    const int probe = create_temporary(output.temporary);
    if (probe < 0) {
      refuse_with_errno(path,
                        "cannot create a temporary file in " + folder_of(output.target).string());
    }
    ::close(probe);
    ::unlink(output.temporary.c_str());
  }
  outputs_.push_back(std::move(output));
}

OutputFiles::Output& OutputFiles::find(const fs::path& path) {
  for (Output& output : outputs_) {
    if (output.path == path) return output;
  }
  throw std::logic_error("OutputFiles::write: " + path.string() + " was not added");
}

void OutputFiles::write(const fs::path& path, std::string_view bytes) {
  Output& output = find(path);
  if (output.in_place) {
    output.bytes = bytes;
    output.staged = true;
    return;
  }
  const int fd = create_temporary(output.temporary);
  if (fd < 0) refuse_with_errno(path, "cannot create a temporary file beside it");
  output.staged = true;  // from here on the destructor removes the temporary
  keep_mode(fd, output.target);
  const bool written = write_all(fd, bytes);
  const int write_error = errno;
  const bool synced = written && ::fsync(fd) == 0;
  if (::close(fd) != 0 || !synced) {
    if (!written) errno = write_error;
    refuse_with_errno(path, "writing failed");
  }
}

void OutputFiles::commit() {
  // In place first: if one fails, no old file has been replaced yet.
  for (Output& output : outputs_) {
    if (!output.in_place || !output.staged) continue;
    write_in_place(output.path, output.target, output.bytes);
    output.staged = false;
  }
  for (Output& output : outputs_) {
    if (output.in_place || !output.staged) continue;
    if (std::rename(output.temporary.c_str(), output.target.c_str()) != 0) {
      refuse_with_errno(output.path, "cannot rename the temporary file over it");
    }
    output.staged = false;
  }
}

void OutputFiles::remove_temporaries() {
  for (const Output& output : outputs_) {
    if (!output.in_place && output.staged) ::unlink(output.temporary.c_str());
  }
}

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  OutputFiles files;
  files.add(path);
  files.write(path, bytes);
  files.commit();
}

void check_writable(const fs::path& path) {
  OutputFiles files;
  files.add(path);
}

}  // namespace rad
