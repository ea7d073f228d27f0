#include "app/cli/bundled_assets.h"

#include <string>
#include <system_error>

#include "radiosity/common/errors.h"

namespace rad::app {

std::filesystem::path bundled_asset(std::string_view name) {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    throw InputError("cannot find the bundled scenes: /proc/self/exe is unreadable (" +
                     error.message() + "); give a scene file");
  }
  const std::filesystem::path path =
      (executable.parent_path() / RADIOSITY_ASSETS_FROM_BIN / name).lexically_normal();
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError("the bundled scene " + path.string() +
                     " is missing (build or install the project whole); give a scene file");
  }
  return path;
}

}  // namespace rad::app
