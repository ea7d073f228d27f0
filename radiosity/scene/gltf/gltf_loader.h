#pragma once
// glTF 2.0 in, Scene out: the only way into the pipeline from a file (.gltf with external or
// embedded buffers, or .glb). tinygltf parses; the rest of this folder checks every index,
// offset and count against the file before using it.

#include <cstddef>
#include <filesystem>

#include "radiosity/scene/scene.h"

namespace rad {

inline constexpr std::size_t kDefaultMaxJsonDepth = 128;

struct LoadOptions {
  int scene = -1;  // the glTF scene to load; -1: the file's `scene`, else scene 0
  // Read buffers and images that the file's URIs place outside its folder (`..`, links out).
  bool files_anywhere = false;
  // Refuse JSON whose objects and arrays nest deeper than this: tinygltf's parser recurses per
  // level (real files stay below 20; about 20,000 levels overflowed its stack).
  std::size_t max_json_depth = kDefaultMaxJsonDepth;
};

// Loads a .gltf (external or embedded buffers) or .glb file. Throws InputError with a one-line
// message naming the file and the problem for anything unreadable, inconsistent or unusable.
Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace rad
