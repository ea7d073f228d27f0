#include "radiosity/common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <unistd.h>

#include "radiosity/common/errors.h"

namespace rad {

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  // The temporary name carries the process id so that two bakes writing the same target do not
  // clobber each other's partial files.
  std::filesystem::path temporary = path;
  temporary += ".tmp" + std::to_string(::getpid());
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw InputError("cannot write " + path.string() + ": " + what + " (" + reason +
                     "); check that the folder exists and is writable");
  };
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) fail("cannot create a temporary file beside it");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("writing failed");
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file");
}

void check_writable(const std::filesystem::path& path) {
  const std::filesystem::path folder =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    throw InputError("cannot write " + path.string() + ": the folder " + folder.string() +
                     " does not exist; create it or choose another path");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw InputError("cannot write " + path.string() + ": the folder " + folder.string() +
                     " is not writable; choose another path");
  }
  if (std::filesystem::is_directory(path, error)) {
    throw InputError("cannot write " + path.string() + ": it is a folder; give a file name");
  }
}

}  // namespace rad
