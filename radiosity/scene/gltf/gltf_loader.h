#pragma once
// glTF 2.0 in, Scene out: the only way into the pipeline from a file (.gltf with external or
// embedded buffers, or .glb). tinygltf parses; the rest of this folder checks every index,
// offset and count against the file before using it.

#include <filesystem>

#include "radiosity/scene/scene.h"

namespace rad {

struct LoadOptions {
  int scene = -1;  // the glTF scene to load; -1: the file's `scene`, else scene 0
  // Read buffers and images that the file's URIs place outside its folder (`..`, links out).
  bool files_anywhere = false;
};

// Loads a .gltf (external or embedded buffers) or .glb file. Throws InputError with a one-line
// message naming the file and the problem for anything unreadable, inconsistent or unusable.
Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace rad
