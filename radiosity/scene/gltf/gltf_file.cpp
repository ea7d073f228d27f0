#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "radiosity/common/errors.h"
#include "radiosity/scene/gltf/gltf_external_files.h"
#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

// tinygltf's errors span several lines and may quote a whole data URI; a user needs one short line.
std::string one_line(const std::string& text) {
  constexpr std::size_t kLongest = 300;
  std::string line;
  for (char c : text) {
    if (c == '\n' || c == '\r') {
      if (!line.empty() && line.back() != ' ') line += "; ";
    } else {
      line += c;
    }
  }
  while (!line.empty() && (line.back() == ' ' || line.back() == ';' || line.back() == '.')) {
    line.pop_back();
  }
  if (line.size() > kLongest) line = line.substr(0, kLongest) + "...";
  return line.empty() ? "no reason given" : line;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    if (!line.empty()) lines.push_back(one_line(line));
  }
  return lines;
}

// How deeply the JSON's objects and arrays nest (strings skipped, escapes included), counted
// without parsing: tinygltf's parser recurses once a level, and a small file nested some ten
// thousand levels deep overflows the stack before any check of ours could run.
std::size_t json_depth(std::string_view json) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < json.size(); ++k) {
    const char c = json[k];
    if (in_string) {
      if (c == '\\') {
        ++k;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

// The JSON of the file: all of a .gltf, or a GLB's first chunk (after the 12-byte header and the
// chunk's length and type) where its length fits the file; empty where it does not, which
// tinygltf then refuses. Safe before tinygltf has checked anything.
std::string_view json_of(const std::vector<unsigned char>& bytes, bool is_glb) {
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!is_glb) return all;
  if (bytes.size() < 20) return {};
  const std::size_t length = std::size_t{bytes[12]} | std::size_t{bytes[13]} << 8 |
                             std::size_t{bytes[14]} << 16 | std::size_t{bytes[15]} << 24;
  return length <= bytes.size() - 20 ? all.substr(20, length) : std::string_view{};
}

}  // namespace

void GltfFile::refuse(const std::string& problem) const {
  throw InputError(name + ": " + problem);
}

GltfFile parse_gltf(const std::filesystem::path& path, const LoadOptions& options) {
  GltfFile file;
  file.name = path.string();
  file.options = options;
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    file.refuse("is a directory, not a glTF file; give the path of a .gltf or .glb file");
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    file.refuse(std::string("cannot open the file (") + std::strerror(errno) + "); check the path");
  }
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(stream)),
                                         std::istreambuf_iterator<char>());
  if (stream.bad()) file.refuse("cannot read the file; check that it is readable");
  if (bytes.size() > UINT_MAX) file.refuse("is larger than the 4 GiB glTF allows");

  tinygltf::TinyGLTF reader;
  file.external = std::make_unique<ExternalFiles>(path, options.files_anywhere);
  ExternalFiles& external = *file.external;
  ImageCapture capture{&external, &file.image_sources};
  reader.SetImageLoader(&capture_image, &capture);
  reader.SetFsCallbacks(external.callbacks());
  std::string error;
  std::string warning;
  const std::string base_dir = path.parent_path().string();
  const auto size = static_cast<unsigned int>(bytes.size());
  // Choose by content: files named .glb that hold JSON (and the reverse) are common enough.
  const bool is_glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const std::string_view json = json_of(bytes, is_glb);
  if (const std::size_t depth = json_depth(json); depth > options.max_json_depth) {
    file.refuse("nests its JSON " + std::to_string(depth) + " levels deep, past the limit of " +
                std::to_string(options.max_json_depth) +
                " (no exporter writes that; --max-json-depth raises the limit)");
  }
  if (is_glb && bytes.size() >= 8) {
    const std::uint32_t version = std::uint32_t{bytes[4]} | std::uint32_t{bytes[5]} << 8 |
                                  std::uint32_t{bytes[6]} << 16 | std::uint32_t{bytes[7]} << 24;
    if (version != 2) {
      file.refuse("is a GLB file of version " + std::to_string(version) +
                  ", but this loader reads GLB version 2 (glTF 2.0) only; re-export the file");
    }
  }
  check_schema(file, json);
  // Image files wait until a material of the scene needs them (most files name none, and then
  // pay for no scan).
  if (json.find("\"images\"") != std::string_view::npos) {
    external.defer(image_file_paths(json, base_dir));
  }
  const bool loaded =
      is_glb
          ? reader.LoadBinaryFromMemory(&file.model, &error, &warning, bytes.data(), size, base_dir)
          : reader.LoadASCIIFromString(&file.model, &error, &warning,
                                       reinterpret_cast<const char*>(bytes.data()), size, base_dir);
  if (!loaded) {
    if (!external.refusal().empty()) file.refuse(external.refusal());
    // Compressed meshes leave accessors without data or buffers shorter than declared, which
    // tinygltf reports as a broken file before any extension could be checked; name the
    // compression instead, as the user must re-export without it.
    for (const char* compression :
         {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"}) {
      const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      if (text.find(compression) != std::string_view::npos) {
        file.refuse(std::string("uses the extension ") + compression +
                    " (compressed meshes), which this loader does not decode; re-export "
                    "without mesh compression");
      }
    }
    const bool file_missing = error.find("File not found") != std::string::npos;
    file.refuse(
        std::string(is_glb ? "cannot read this GLB file: " : "cannot read this glTF file: ") +
        one_line(error) +
        (file_missing ? "; put the missing file next to the glTF file or re-export with "
                        "embedded buffers"
                      : "; check it with the Khronos glTF validator or re-export it"));
  }
  file.parser_warnings = split_lines(warning);
  // Only a file requiring an extension this loader does not follow needs to know which objects
  // carry it, so only such a file (refused outright before the scan existed) pays for a second
  // pass over its JSON: on 100 MB files up to a third of tinygltf's parse time, and no memory
  // beyond the parse's peak.
  if (requires_unsupported_extension(file.model)) {
    file.extension_carriers = extension_carriers(json);
  }
  file.image_sources.resize(file.model.images.size());
  return file;
}

std::string describe_primitive(const GltfFile& file, int mesh, int primitive) {
  const std::string& name = file.model.meshes.at(static_cast<std::size_t>(mesh)).name;
  const std::string mesh_text =
      name.empty() ? "mesh " + std::to_string(mesh) : "mesh \"" + name + "\"";
  return mesh_text + " primitive " + std::to_string(primitive);
}

}  // namespace rad::gltf
