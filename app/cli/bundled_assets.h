#pragma once
// Where the bundled scenes are: share/radiosity/assets beside the executable's bin/ folder, in
// the build tree and under an install prefix alike (nothing of the source tree is compiled in).

#include <filesystem>
#include <string_view>

namespace rad::app {

// The path of the bundled scene `name` (for example "cornell_box.gltf"). Throws InputError
// naming the place it looked when the file is not there.
std::filesystem::path bundled_asset(std::string_view name);

}  // namespace rad::app
