#pragma once
// glTF 2.0 in, Scene out: the only way into the pipeline from a file (.gltf with external or
// embedded buffers, or .glb). tinygltf parses; the rest of this folder checks every index,
// offset and count against the file before using it.

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "radiosity/scene/scene.h"

namespace rad {

inline constexpr std::size_t kDefaultMaxJsonDepth = 128;
inline constexpr std::uint64_t kDefaultMaxImagePixels = std::uint64_t{8192} * 8192;
inline constexpr std::uint64_t kDefaultMaxAccessorBytes = std::uint64_t{4} << 30;

struct LoadOptions {
  int scene = -1;  // the glTF scene to load; -1: the file's `scene`, else scene 0
  // Read buffers and images that the file's URIs place outside its folder (`..`, links out).
  bool files_anywhere = false;
  // Refuse JSON whose objects and arrays nest deeper than this: tinygltf's parser recurses per
  // level (real files stay below 20; about 20,000 levels overflowed its stack).
  std::size_t max_json_depth = kDefaultMaxJsonDepth;
  // Refuse an image of more pixels than this, read from its header before it is decoded (a PNG
  // of a few hundred KB can hold 16k x 16k pixels: 4 GB and over a minute to decode).
  std::uint64_t max_image_pixels = kDefaultMaxImagePixels;
  // Refuse a scene whose accessors would expand to more bytes than this as the loader reads
  // them (gltf_reading.h's check_accessor_budget), checked before any is read: accessors without
  // a buffer view cost nothing in the file. A fixed default rather than a share of the
  // machine's memory, so that a file loads or is refused the same everywhere.
  std::uint64_t max_accessor_bytes = kDefaultMaxAccessorBytes;
};

// Loads a .gltf (external or embedded buffers) or .glb file. Throws InputError with a one-line
// message naming the file and the problem for anything unreadable, inconsistent or unusable.
Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace rad
