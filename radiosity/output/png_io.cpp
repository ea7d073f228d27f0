#include "radiosity/output/png_io.h"

#include <string>

#include <stb_image.h>
#include <stb_image_write.h>

#include "radiosity/common/atomic_file.h"
#include "radiosity/common/errors.h"

namespace rad {

std::string encode_png(const Image& image) {
  std::string encoded;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
  };
  if (!stbi_write_png_to_func(append, &encoded, image.width, image.height, 4, image.rgba.data(),
                              image.width * 4)) {
    throw InputError("cannot encode a " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " image as PNG");
  }
  return encoded;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  write_file_atomic(path, encode_png(image));
}

Image read_png(const std::filesystem::path& path) {
  int width = 0;
  int height = 0;
  int channels = 0;
  stbi_uc* pixels = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!pixels) {
    throw InputError("cannot read " + path.string() + " as an image: " + stbi_failure_reason());
  }
  Image image{width, height, std::vector<std::uint8_t>(pixels, pixels + width * height * 4)};
  stbi_image_free(pixels);
  return image;
}

}  // namespace rad
