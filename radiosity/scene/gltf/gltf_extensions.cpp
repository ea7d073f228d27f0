// Which glTF extensions this loader follows, which objects in a file carry an extension, and the
// decision a file's extensionsRequired and extensionsUsed lead to.

#include <algorithm>
#include <array>
#include <string_view>

#include <nlohmann/json.hpp>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

// Extensions this loader follows. A file may require them; every other required one changes
// the meaning of the data (compression, instancing, texture formats) in ways this loader does
// not follow, and an optional one is ignored with a warning.
constexpr std::array<std::string_view, 6> kUnderstoodExtensions = {
    "KHR_materials_emissive_strength",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
    "KHR_materials_unlit",
    "KHR_lights_punctual",
    "KHR_materials_transmission"};

// Why a raw scan of the JSON and not tinygltf's ExtensionMaps: tinygltf fills those on most
// objects but not on all (an accessor's `sparse` and its `indices` and `values`, for one), and an
// object nested inside an extension's own value (a texture reference inside
// KHR_materials_clearcoat, say) is only a generic Value there; a walk over the Model would have
// to know every place, now and in later tinygltf versions. The JSON names every carrier. An
// "extensions" member inside `extras` counts too: the doubt refuses the file, as before.
//
// Why SAX: tinygltf's document is gone by now, and a second document would cost as much memory
// as the first. nlohmann's SAX parser is iterative (no recursion, so no depth limit is needed
// for the stack), builds nothing, and the handler keeps three bytes per open object or array
// (and the names of the first few levels, for the message). It is the parser tinygltf used on the
// same bytes, so it accepts exactly what tinygltf accepted, and it decodes member names spelled
// with JSON escapes, which a plain search of the bytes for the extension's name would miss.
class CarrierScan {
 public:
  using json = nlohmann::json;

  // Extension name -> the first object carrying it.
  std::map<std::string, std::string> carriers;

  bool null() { return value_done(); }
  bool boolean(bool) { return value_done(); }
  bool number_integer(json::number_integer_t) { return value_done(); }
  bool number_unsigned(json::number_unsigned_t) { return value_done(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value_done(); }
  bool string(json::string_t&) { return value_done(); }
  bool binary(json::binary_t&) { return value_done(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& name) {
    Frame& top = frames_.back();
    if (top.holds_extensions && carriers.find(name) == carriers.end()) {
      carriers.emplace(name, carrier_path());
    }
    top.reading_extensions = name == "extensions";
    if (frames_.size() == steps_.size()) steps_.back().key = name;
    return true;
  }

  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    return false;
  }

 private:
  // A message shows fewer levels than this (each adds at least one character to the path).
  static constexpr std::size_t kPathLevels = 128;
  static constexpr std::size_t kLongestPath = 120;

  // One per open object or array, three bytes, so that deep nesting costs little.
  struct Frame {
    bool is_array = false;
    bool holds_extensions = false;    // the object is the value of an "extensions" member
    bool reading_extensions = false;  // the member being read is "extensions"
  };
  // Where in its parent the value being read sits; kept for the first kPathLevels frames only.
  struct Step {
    std::size_t index = 0;  // arrays: the element being read
    std::string key;        // objects: the member being read
  };

  bool open(bool is_array) {
    const bool holds_extensions = !is_array && !frames_.empty() && !frames_.back().is_array &&
                                  frames_.back().reading_extensions;
    frames_.push_back({is_array, holds_extensions, false});
    if (steps_.size() < kPathLevels) steps_.emplace_back();
    return true;
  }

  bool close() {
    if (frames_.size() == steps_.size()) steps_.pop_back();
    frames_.pop_back();
    return value_done();
  }

  bool value_done() {
    if (!frames_.empty() && frames_.back().is_array && frames_.size() == steps_.size()) {
      ++steps_.back().index;
    }
    return true;
  }

  // The object holding the open "extensions" object, as `materials[0].pbrMetallicRoughness`.
  std::string carrier_path() const {
    // The last two frames are the carrier itself and its extensions object.
    const std::size_t levels = frames_.size() - 2;
    if (levels == 0) return "the top-level object";
    std::string path;
    for (std::size_t i = 0; i < levels && i < steps_.size() && path.size() <= kLongestPath; ++i) {
      if (frames_[i].is_array) {
        path += "[" + std::to_string(steps_[i].index) + "]";
      } else {
        if (!path.empty()) path += '.';
        path += steps_[i].key;
      }
    }
    // Member names are the file's own and may hold line breaks; a message is one line.
    for (char& c : path) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    if (path.size() > kLongestPath || levels > steps_.size()) {
      path = path.substr(0, kLongestPath) + "...";
    }
    return path;
  }

  std::vector<Frame> frames_;
  std::vector<Step> steps_;
};

bool required(const GltfFile& file, const std::string& extension) {
  const auto& list = file.model.extensionsRequired;
  return std::find(list.begin(), list.end(), extension) != list.end();
}

std::string unsupported_message(const std::string& extension, const std::string* carrier) {
  return "requires the extension " + extension +
         (carrier != nullptr ? " (used by " + *carrier + ")" : "") +
         ", which this loader does not support; re-export without it";
}

}  // namespace

bool understood_extension(const std::string& name) {
  return std::find(kUnderstoodExtensions.begin(), kUnderstoodExtensions.end(), name) !=
         kUnderstoodExtensions.end();
}

bool requires_unsupported_extension(const tinygltf::Model& model) {
  return std::any_of(model.extensionsRequired.begin(), model.extensionsRequired.end(),
                     [](const std::string& name) { return !understood_extension(name); });
}

std::optional<std::map<std::string, std::string>> extension_carriers(std::string_view json) {
  CarrierScan scan;
  if (!nlohmann::json::sax_parse(json.begin(), json.end(), &scan)) return std::nullopt;
  return std::move(scan.carriers);
}

void check_extensions(const GltfFile& file, std::vector<std::string>& warnings) {
  for (const std::string& extension : file.model.extensionsRequired) {
    if (understood_extension(extension)) continue;
    // Without a scan nobody knows whether an object carries it: refuse, as the file asks.
    if (!file.extension_carriers) file.refuse(unsupported_message(extension, nullptr));
    const auto carrier = file.extension_carriers->find(extension);
    if (carrier != file.extension_carriers->end()) {
      file.refuse(unsupported_message(extension, &carrier->second));
    }
    // The spec requires a loader to refuse a file whose data it cannot read; with no object
    // carrying the extension there is no such data (exporters list extensions they did not use).
    warnings.push_back("lists " + extension +
                       " in extensionsRequired, but no object in the file uses it; the scene is "
                       "read without it");
  }
  for (const std::string& extension : file.model.extensionsUsed) {
    if (!understood_extension(extension) && !required(file, extension)) {
      warnings.push_back("ignores the optional extension " + extension +
                         " (not supported); the scene is read without it");
    }
  }
}

}  // namespace rad::gltf
