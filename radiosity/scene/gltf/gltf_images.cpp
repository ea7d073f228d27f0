// glTF images: where parsing leaves each one (gltf_reading.h's ImageSource), and their decoding,
// which happens only for images a material of the scene uses, after the header has told their
// size. tinygltf's own loader decodes every image of the file while parsing (refusing a file
// over an unused .dds) and trusts each image's dimensions, which stb_image's 16-bit path does
// not survive past 2 GiB of pixels.

#include <climits>
#include <cstdint>
#include <optional>

#include <stb_image.h>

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

// A JSON string's text from its contents between the quotes, escapes decoded; nothing for a
// malformed escape (the image is then read while parsing, as before: correct, only not lazy).
std::optional<std::string> json_string(std::string_view raw) {
  std::string text;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\') {
      text += raw[i];
      continue;
    }
    if (++i == raw.size()) return std::nullopt;
    switch (raw[i]) {
      case '"':
      case '\\':
      case '/':
        text += raw[i];
        break;
      case 'b':
        text += '\b';
        break;
      case 'f':
        text += '\f';
        break;
      case 'n':
        text += '\n';
        break;
      case 'r':
        text += '\r';
        break;
      case 't':
        text += '\t';
        break;
      case 'u': {
        // As UTF-8; a surrogate pair makes one code point.
        const auto hex4 = [&](std::size_t at) -> std::optional<unsigned> {
          if (at + 4 > raw.size()) return std::nullopt;
          unsigned value = 0;
          for (std::size_t k = at; k < at + 4; ++k) {
            const char h = raw[k];
            const int digit = h >= '0' && h <= '9'   ? h - '0'
                              : h >= 'a' && h <= 'f' ? h - 'a' + 10
                              : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                     : -1;
            if (digit < 0) return std::nullopt;
            value = value * 16 + static_cast<unsigned>(digit);
          }
          return value;
        };
        std::optional<unsigned> code = hex4(i + 1);
        if (!code) return std::nullopt;
        i += 4;
        if (*code >= 0xD800 && *code < 0xDC00) {
          const std::optional<unsigned> low =
              i + 2 < raw.size() && raw[i + 1] == '\\' && raw[i + 2] == 'u' ? hex4(i + 3)
                                                                            : std::nullopt;
          if (!low || *low < 0xDC00 || *low >= 0xE000) return std::nullopt;
          code = 0x10000 + ((*code - 0xD800) << 10) + (*low - 0xDC00);
          i += 6;
        }
        if (*code < 0x80) {
          text += static_cast<char>(*code);
        } else if (*code < 0x800) {
          text += static_cast<char>(0xC0 | *code >> 6);
          text += static_cast<char>(0x80 | (*code & 0x3F));
        } else if (*code < 0x10000) {
          text += static_cast<char>(0xE0 | *code >> 12);
          text += static_cast<char>(0x80 | (*code >> 6 & 0x3F));
          text += static_cast<char>(0x80 | (*code & 0x3F));
        } else {
          text += static_cast<char>(0xF0 | *code >> 18);
          text += static_cast<char>(0x80 | (*code >> 12 & 0x3F));
          text += static_cast<char>(0x80 | (*code >> 6 & 0x3F));
          text += static_cast<char>(0x80 | (*code & 0x3F));
        }
        break;
      }
      default:
        return std::nullopt;
    }
  }
  return text;
}

// The `uri` of each element of the top-level `images` and `buffers` arrays, data URIs left out.
// One pass over the bytes that follows nesting and member names, not a parse: nlohmann's SAX
// parser took about 2 s over a .gltf holding 64 MB of base64 buffers, as long as tinygltf's
// whole load; this pass skips through strings by memchr. A file tinygltf then fails
// to parse makes no difference, and one this pass misreads only has its images read eagerly.
struct TopLevelUris {
  std::vector<std::string> images;
  std::vector<std::string> buffers;
};

TopLevelUris top_level_uris(std::string_view json) {
  TopLevelUris uris;
  std::vector<bool> is_array;  // per open level
  std::string section;         // the top-level member being read
  std::string member;          // the member being read at depth 3 (an element's)
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '{' || c == '[') {
      is_array.push_back(c == '[');
    } else if ((c == '}' || c == ']') && !is_array.empty()) {
      is_array.pop_back();
    } else if (c == '"') {
      const std::size_t end = json_string_end(json, i);
      if (end == std::string_view::npos) break;
      const std::string_view raw = json.substr(i + 1, end - i - 1);
      i = end;
      const std::size_t depth = is_array.size();
      if ((depth != 1 && depth != 3) || is_array.back()) continue;
      const std::size_t next = json.find_first_not_of(" \t\n\r", end + 1);
      const bool is_key = next != std::string_view::npos && json[next] == ':';
      if (is_key) {
        (depth == 1 ? section : member) = json_string(raw).value_or("");
      } else if (depth == 3 && member == "uri" && raw.rfind("data:", 0) != 0 &&
                 (section == "images" || section == "buffers")) {
        if (std::optional<std::string> uri = json_string(raw)) {
          (section == "images" ? uris.images : uris.buffers).push_back(std::move(*uri));
        }
      }
    }
  }
  return uris;
}

}  // namespace

std::size_t json_string_end(std::string_view json, std::size_t open) {
  std::size_t end = open;
  for (;;) {
    end = json.find('"', end + 1);
    if (end == std::string_view::npos) return end;
    std::size_t backslashes = 0;
    while (json[end - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 0) return end;
  }
}

std::string joined(const std::string& base_dir, const std::string& file) {
  if (base_dir.empty()) return file;
  return base_dir.back() == '/' ? base_dir + file : base_dir + "/" + file;
}

std::set<std::string> image_file_paths(std::string_view json, const std::string& base_dir) {
  const TopLevelUris scan = top_level_uris(json);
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
