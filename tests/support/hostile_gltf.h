#pragma once
// Small hostile glTF inputs written at test time: PNG headers that claim huge images (the header
// is all a loader may read before refusing them), and accessors without a buffer view whose
// counts ask for gigabytes from a file of a kilobyte or two.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace rad::test {

namespace detail {

inline std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline std::string big_endian(std::uint32_t value) {
  return {static_cast<char>(value >> 24), static_cast<char>(value >> 16),
          static_cast<char>(value >> 8), static_cast<char>(value)};
}

inline std::string png_chunk(const std::string& kind, const std::string& data) {
  return big_endian(static_cast<std::uint32_t>(data.size())) + kind + data +
         big_endian(crc32(kind + data));
}

}  // namespace detail

// A PNG of `width` x `height` pixels at `bits` (8 or 16) per channel, RGBA or grey, as far as
// its header goes: no pixel data follows, so decoding it would fail, but its size is read
// without decoding.
enum class PngColour : char { Grey = 0, Rgba = 6 };
inline std::string png_header_only(std::uint32_t width, std::uint32_t height, int bits,
                                   PngColour colour = PngColour::Rgba) {
  const std::string header =
      detail::big_endian(width) + detail::big_endian(height) +
      std::string{static_cast<char>(bits), static_cast<char>(colour), 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + detail::png_chunk("IHDR", header) +
         detail::png_chunk("IEND", "");
}

// tests/data/textured.gltf (one textured quad) copied into `dir` with `png` as its only image.
inline std::filesystem::path textured_scene_with_image(const std::filesystem::path& data,
                                                       const std::filesystem::path& dir,
                                                       const std::string& png) {
  for (const char* name : {"textured.gltf", "textured.bin"}) {
    std::filesystem::copy_file(data / name, dir / name,
                               std::filesystem::copy_options::overwrite_existing);
  }
  std::ofstream(dir / "checker_2x2.png", std::ios::binary) << png;
  return dir / "textured.gltf";
}

// A mesh of `primitives` triangle primitives without indices (tinygltf wants a buffer view for
// those) sharing a POSITION accessor of `count` elements without a buffer view: zeros, which
// cost nothing in the file.
inline std::string zero_accessor_gltf(std::uint64_t count, int primitives) {
  std::string list;
  for (int p = 0; p < primitives; ++p) {
    list += std::string(p ? "," : "") + R"({"attributes":{"POSITION":0}})";
  }
  const std::string n = std::to_string(count);
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
         R"("accessors":[{"componentType":5126,"count":)" +
         n + R"(,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}],"meshes":[{"primitives":[)" + list +
         "]}]}";
}

}  // namespace rad::test
