#pragma once
// 8-bit RGBA images and PNG files (stb_image / stb_image_write). PNGs are written atomically.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rad {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // top row first
};

// The PNG file's bytes. Throws rad::InputError when the image cannot be encoded.
std::string encode_png(const Image& image);
// Throws rad::InputError naming the path when it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);
// Throws rad::InputError naming the path when it cannot be read or decoded.
Image read_png(const std::filesystem::path& path);

}  // namespace rad
