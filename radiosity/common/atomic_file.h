#pragma once
// Output files are written atomically: the bytes go to a temporary file beside the target, which
// is renamed over it only once complete, so a failure never leaves a half-written file behind.

#include <filesystem>
#include <string_view>

namespace rad {

// Throws InputError naming the path when the file cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Checks up front that `path` could be written (its folder exists and is writable, and it is
// not a folder itself), so a long computation does not end in a failed write. Throws
// InputError naming the path.
void check_writable(const std::filesystem::path& path);

}  // namespace rad
