// glTF images: where parsing leaves each one (gltf_reading.h's ImageSource), and their decoding,
// which happens only for images a material of the scene uses, after the header has told their
// size. tinygltf's own loader decodes every image of the file while parsing (refusing a file
// over an unused .dds) and trusts each image's dimensions, which stb_image's 16-bit path does
// not survive past 2 GiB of pixels.

#include <climits>
#include <cstdint>

#include <stb_image.h>

#include <nlohmann/json.hpp>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

std::string describe_image(const tinygltf::Image& image, int index) {
  std::string text = "image " + std::to_string(index);
  if (!image.name.empty()) text += " \"" + image.name + "\"";
  if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) text += " (" + image.uri + ")";
  return text;
}

// As tinygltf decodes a URI before it asks for the file (its dlib::urldecode, `+` included), so
// that the paths compare equal.
std::string percent_decoded(const std::string& uri) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string decoded;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      decoded += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      decoded += static_cast<char>(hex(uri[i + 1]) << 4 | hex(uri[i + 2]));
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  return decoded;
}

// The `uri` of each element of the top-level `images` and `buffers` arrays. SAX, for the reasons
// gltf_extensions.cpp gives (iterative, builds nothing); it is the parser tinygltf uses, so it
// reads the same strings.
class UriScan {
 public:
  using json = nlohmann::json;

  std::vector<std::string> images;
  std::vector<std::string> buffers;

  bool null() { return value_done(); }
  bool boolean(bool) { return value_done(); }
  bool number_integer(json::number_integer_t) { return value_done(); }
  bool number_unsigned(json::number_unsigned_t) { return value_done(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value_done(); }
  bool binary(json::binary_t&) { return value_done(); }
  bool string(json::string_t& text) {
    if (uri_next_ && depth_ == 3) {
      if (section_ == "images") images.push_back(text);
      if (section_ == "buffers") buffers.push_back(text);
    }
    return value_done();
  }
  bool start_object(std::size_t) { return open(); }
  bool start_array(std::size_t) { return open(); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& name) {
    if (depth_ == 1) section_ = name;
    uri_next_ = depth_ == 3 && name == "uri";
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    return false;
  }

 private:
  bool open() {
    ++depth_;
    uri_next_ = false;
    return true;
  }
  bool close() {
    --depth_;
    return value_done();
  }
  bool value_done() {
    uri_next_ = false;
    return true;
  }

  int depth_ = 0;  // 1 inside the top-level object, 3 inside an element of its arrays
  std::string section_;
  bool uri_next_ = false;
};

// tinygltf's JoinPath: the scene's folder, a slash unless it ends in one, the file name.
std::string joined(const std::string& base_dir, const std::string& file) {
  if (base_dir.empty()) return file;
  return base_dir.back() == '/' ? base_dir + file : base_dir + "/" + file;
}

}  // namespace

std::set<std::string> image_file_paths(std::string_view json, const std::string& base_dir) {
  UriScan scan;
  if (!nlohmann::json::sax_parse(json.begin(), json.end(), &scan)) return {};
  std::set<std::string> paths;
  for (const std::string& uri : scan.images) paths.insert(joined(base_dir, percent_decoded(uri)));
  // A file that is also a buffer is read while parsing, as buffers must be.
  for (const std::string& uri : scan.buffers) paths.erase(joined(base_dir, percent_decoded(uri)));
  return paths;
}

bool capture_image(tinygltf::Image* image, int index, std::string*, std::string*, int, int,
                   const unsigned char* bytes, int size, void* user_data) {
  const ImageCapture& capture = *static_cast<const ImageCapture*>(user_data);
  if (index < 0) return false;
  if (capture.sources->size() <= static_cast<std::size_t>(index)) {
    capture.sources->resize(static_cast<std::size_t>(index) + 1);
  }
  ImageSource& source = (*capture.sources)[static_cast<std::size_t>(index)];
  // A buffer view's range is checked by checked_buffer_view() before its bytes are decoded.
  if (image->bufferView >= 0) return true;
  source.path = capture.files->take_deferred();
  // A data URI (or a file read while parsing, which no deferral named): keep the encoded bytes.
  if (source.path.empty() && bytes != nullptr && size > 0) source.bytes.assign(bytes, bytes + size);
  return true;
}

DecodedImage decode_image(GltfFile& file, int index) {
  const tinygltf::Image& image = file.model.images.at(static_cast<std::size_t>(index));
  const std::string what = describe_image(image, index);
  if (file.image_sources.size() < file.model.images.size()) {
    file.image_sources.resize(file.model.images.size());
  }
  ImageSource& source = file.image_sources[static_cast<std::size_t>(index)];
  std::vector<unsigned char> read;
  std::span<const unsigned char> bytes = source.bytes;
  if (image.bufferView >= 0) {
    bytes = checked_buffer_view(file, image.bufferView, what);
  } else if (!source.path.empty()) {
    if (!file.external->read_now(source.path, read) && !file.external->refusal().empty()) {
      file.refuse(file.external->refusal());
    }
    bytes = read;
  }
  if (bytes.empty()) {
    file.refuse(what +
                " could not be loaded (missing or unreadable file); put it next to the glTF "
                "file or re-export with embedded textures");
  }
  const std::string where =
      image.bufferView >= 0 ? what + " in bufferView " + std::to_string(image.bufferView) : what;
  const auto undecodable = [&] {
    file.refuse(where + " cannot be decoded (not a PNG or JPEG, or damaged); replace it or " +
                "re-export the file");
  };
  if (bytes.size() > INT_MAX) undecodable();
  const int size = static_cast<int>(bytes.size());
  int width = 0, height = 0, channels = 0;
  // The header alone: the size is known before a pixel is decoded.
  if (!stbi_info_from_memory(bytes.data(), size, &width, &height, &channels) || width < 1 ||
      height < 1) {
    undecodable();
  }
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  if (pixels > file.options.max_image_pixels) {
    file.refuse(where + " is " + std::to_string(width) + " x " + std::to_string(height) + " = " +
                std::to_string(pixels) + " pixels, past the limit of " +
                std::to_string(file.options.max_image_pixels) +
                "; scale it down, or --max-image-pixels raises the limit");
  }
  const bool wide = stbi_is_16_bit_from_memory(bytes.data(), size) != 0;
  // stb_image sizes its buffers in int: at 16 bits its conversions work on 4 channels of 2
  // bytes, and 4 x 2 x pixels past INT_MAX wraps (a 23171 x 23171 PNG overflowed the heap).
  constexpr std::uint64_t kMostDecodedBytes = INT_MAX;
  if (pixels * (wide ? 8 : 4) > kMostDecodedBytes) {
    file.refuse(where + " is " + std::to_string(width) + " x " + std::to_string(height) +
                (wide ? " at 16 bits per channel" : "") +
                ", more than the image decoder can hold (2 GiB of pixels) whatever "
                "--max-image-pixels allows; scale it down" +
                (wide ? " or save it at 8 bits per channel" : ""));
  }
  DecodedImage decoded;
  decoded.bits = wide ? 16 : 8;
  void* data =
      wide ? static_cast<void*>(stbi_load_16_from_memory(bytes.data(), size, &decoded.width,
                                                         &decoded.height, &decoded.channels, 0))
           : static_cast<void*>(stbi_load_from_memory(bytes.data(), size, &decoded.width,
                                                      &decoded.height, &decoded.channels, 0));
  decoded.pixels = {static_cast<unsigned char*>(data), &stbi_image_free};
  if (!decoded.pixels || decoded.width != width || decoded.height != height) undecodable();
  ++file.decoded_images;
  std::vector<unsigned char>().swap(source.bytes);  // decoded once: the encoded bytes go
  return decoded;
}

}  // namespace rad::gltf
