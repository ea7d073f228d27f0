// The types and ranges the glTF 2.0 schema gives the fields this loader reads, checked on the
// raw JSON in one pass that lists every problem it finds in its refusal. tinygltf leaves a field of
// the wrong type at its default without a word (`"mesh": "0"` reads as no mesh, `"baseColorFactor":
// "red"` as white) and takes a negative index for "absent", so a broken file would load with parts
// silently missing.

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

using json = nlohmann::json;

std::string type_of(const json& value) {
  switch (value.type()) {
    case json::value_t::string:
      return "a string";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::null:
      return "null";
    case json::value_t::number_float:
      return "the number " + value.dump();
    default:
      return "the number " + value.dump();
  }
}

// The path of member `key` of the object at `path` ("" for the top-level object).
std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

class SchemaCheck {
 public:
  explicit SchemaCheck(const GltfFile& file) : file_(file) {}

  // Notes a problem; the check goes on past it, and done() refuses with all of them.
  void refuse(const std::string& path, const std::string& problem) const {
    problems_.push_back(path + " " + problem);
  }

  // Refuses the file in one line listing its problems (the first kListed of them), if any.
  void done() const {
    if (problems_.empty()) return;
    constexpr std::size_t kListed = 8;
    std::string line =
        problems_.size() == 1 ? std::string() : std::to_string(problems_.size()) + " problems: ";
    for (std::size_t k = 0; k < std::min(problems_.size(), kListed); ++k) {
      line += (k ? "; " : "") + problems_[k];
    }
    if (problems_.size() > kListed) {
      line += "; and " + std::to_string(problems_.size() - kListed) + " more";
    }
    file_.refuse(line + "; fix the file or re-export it");
  }

  // An index into another array: a whole number from 0 (the schema's minimum).
  void index(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found == parent.end()) return;
    const std::string where = join(path, key);
    if (!found->is_number_integer()) {
      refuse(where, "must be an index, got " + type_of(*found));
    } else if (found->get<std::int64_t>() < 0) {
      refuse(where, "must be an index from 0, got " + found->dump());
    }
  }

  void index_array(const json& parent, const char* key, const std::string& path) const {
    const json* list = array(parent, key, path);
    if (!list) return;
    for (std::size_t k = 0; k < list->size(); ++k) {
      const json& item = (*list)[k];
      const std::string where = join(path, key) + "[" + std::to_string(k) + "]";
      if (!item.is_number_integer()) {
        refuse(where, "must be an index, got " + type_of(item));
      } else if (item.get<std::int64_t>() < 0) {
        refuse(where, "must be an index from 0, got " + item.dump());
      }
    }
  }

  // An array of exactly `size` numbers (any size when 0).
  void numbers(const json& parent, const char* key, const std::string& path,
               std::size_t size) const {
    const json* list = array(parent, key, path);
    if (!list) return;
    if (size != 0 && list->size() != size) {
      refuse(join(path, key),
             "must hold " + std::to_string(size) + " numbers, got " + std::to_string(list->size()));
    }
    for (std::size_t k = 0; k < list->size(); ++k) {
      if (!(*list)[k].is_number()) {
        refuse(join(path, key) + "[" + std::to_string(k) + "]",
               "must be a number, got " + type_of((*list)[k]));
      }
    }
  }

  // A whole number of at least `least`.
  void integer(const json& parent, const char* key, const std::string& path,
               std::int64_t least) const {
    const auto found = parent.find(key);
    if (found == parent.end()) return;
    if (!found->is_number_integer()) {
      refuse(join(path, key), "must be a whole number, got " + type_of(*found));
    } else if (found->get<std::int64_t>() < least) {
      refuse(join(path, key),
             "must be at least " + std::to_string(least) + ", got " + found->dump());
    }
  }

  void string(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found != parent.end() && !found->is_string()) {
      refuse(join(path, key), "must be a string, got " + type_of(*found));
    }
  }

  // A string that is one of `allowed`.
  void one_of(const json& parent, const char* key, const std::string& path,
              std::initializer_list<std::string_view> allowed) const {
    const auto found = parent.find(key);
    if (found == parent.end()) return;
    if (!found->is_string()) {
      refuse(join(path, key), "must be a string, got " + type_of(*found));
      return;
    }
    const std::string value = found->get<std::string>();
    for (std::string_view name : allowed) {
      if (value == name) return;
    }
    std::string names;
    for (std::string_view name : allowed) {
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    refuse(join(path, key), "must be one of " + names + ", got \"" + value + "\"");
  }

  void boolean(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found != parent.end() && !found->is_boolean()) {
      refuse(join(path, key), "must be true or false, got " + type_of(*found));
    }
  }

  void number(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found != parent.end() && !found->is_number()) {
      refuse(join(path, key), "must be a number, got " + type_of(*found));
    }
  }

  // The member `key` of `parent` when it is an object; nullptr when absent.
  const json* object(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found == parent.end()) return nullptr;
    if (!found->is_object()) {
      refuse(join(path, key), "must be an object, got " + type_of(*found));
      return nullptr;
    }
    return &*found;
  }

  const json* array(const json& parent, const char* key, const std::string& path) const {
    const auto found = parent.find(key);
    if (found == parent.end()) return nullptr;
    if (!found->is_array()) {
      refuse(join(path, key), "must be an array, got " + type_of(*found));
      return nullptr;
    }
    return &*found;
  }

  // Calls `check(element, "key[k]")` for each element of top-level array `key`, each an object.
  template <typename Check>
  void each(const json& root, const char* key, Check check) const {
    const json* list = array(root, key, "");
    if (!list) return;
    for (std::size_t k = 0; k < list->size(); ++k) {
      const std::string path = std::string(key) + "[" + std::to_string(k) + "]";
      if (!(*list)[k].is_object()) {
        refuse(path, "must be an object, got " + type_of((*list)[k]));
        continue;
      }
      check((*list)[k], path);
    }
  }

  void texture_reference(const json& parent, const char* key, const std::string& path) const {
    const json* texture = object(parent, key, path);
    if (!texture) return;
    index(*texture, "index", join(path, key));
    index(*texture, "texCoord", join(path, key));
  }

 private:
  const GltfFile& file_;
  mutable std::vector<std::string> problems_;
};

void check_asset(const SchemaCheck& check, const json& root, const GltfFile& file) {
  const json* asset = check.object(root, "asset", "");
  if (!asset) {
    check.done();
    file.refuse("has no asset object, which glTF 2.0 requires; re-export the file");
  }
  const auto version = asset->find("version");
  if (version == asset->end() || !version->is_string()) {
    check.refuse("asset.version", "must be a string such as \"2.0\"");
    return;
  }
  const std::string text = version->get<std::string>();
  if (text.rfind("2.", 0) != 0) {
    file.refuse("asset.version is \"" + text +
                "\", but this loader reads glTF 2.0 only; convert the file to glTF 2.0 (e.g. "
                "with Blender's importer and exporter)");
  }
}

// The JSON with the contents of every string longer than 256 bytes left out (each becomes ""):
// no field checked here is a long string, and the long ones (base64 buffers and images, the bulk
// of a file with embedded data) would cost the parse far more than the structure does. Found
// with json_string_end, as gltf_images.cpp finds image URIs; JSON that is not valid stays
// invalid.
std::string without_long_strings(std::string_view text) {
  constexpr std::size_t kLongest = 256;
  std::string kept;
  std::size_t from = 0;
  for (std::size_t open = text.find('"'); open != std::string_view::npos;
       open = text.find('"', from)) {
    const std::size_t close = json_string_end(text, open);
    if (close == std::string_view::npos) break;
    if (close - open - 1 > kLongest) {
      kept.append(text.substr(from, open - from)).append("\"\"");
    } else {
      kept.append(text.substr(from, close + 1 - from));
    }
    from = close + 1;
  }
  return kept.append(text.substr(from));
}

}  // namespace

void check_schema(const GltfFile& file, std::string_view text) {
  const json root = json::parse(without_long_strings(text), nullptr, false);
  if (!root.is_object()) return;
  const SchemaCheck check(file);
  check_asset(check, root, file);
  check.index(root, "scene", "");
  check.each(root, "scenes", [&](const json& scene, const std::string& path) {
    check.index_array(scene, "nodes", path);
  });
  check.each(root, "nodes", [&](const json& node, const std::string& path) {
    for (const char* key : {"mesh", "camera", "skin"}) check.index(node, key, path);
    check.index_array(node, "children", path);
    check.numbers(node, "matrix", path, 16);
    check.numbers(node, "translation", path, 3);
    check.numbers(node, "rotation", path, 4);
    check.numbers(node, "scale", path, 3);
    if (const json* extensions = check.object(node, "extensions", path)) {
      if (const json* light =
              check.object(*extensions, "KHR_lights_punctual", path + ".extensions")) {
        check.index(*light, "light", path + ".extensions.KHR_lights_punctual");
      }
    }
  });
  check.each(root, "meshes", [&](const json& mesh, const std::string& path) {
    const json* primitives = check.array(mesh, "primitives", path);
    if (!primitives) return;
    for (std::size_t k = 0; k < primitives->size(); ++k) {
      const json& primitive = (*primitives)[k];
      const std::string where = path + ".primitives[" + std::to_string(k) + "]";
      if (!primitive.is_object()) {
        check.refuse(where, "must be an object");
        continue;
      }
      if (const json* attributes = check.object(primitive, "attributes", where)) {
        for (const auto& [name, value] : attributes->items()) {
          check.index(*attributes, name.c_str(), where + ".attributes");
        }
      }
      check.index(primitive, "indices", where);
      check.index(primitive, "material", where);
      check.index(primitive, "mode", where);
    }
  });
  check.each(root, "materials", [&](const json& material, const std::string& path) {
    if (const json* pbr = check.object(material, "pbrMetallicRoughness", path)) {
      const std::string where = path + ".pbrMetallicRoughness";
      check.numbers(*pbr, "baseColorFactor", where, 4);
      check.number(*pbr, "metallicFactor", where);
      check.number(*pbr, "roughnessFactor", where);
      check.texture_reference(*pbr, "baseColorTexture", where);
      check.texture_reference(*pbr, "metallicRoughnessTexture", where);
    }
    check.numbers(material, "emissiveFactor", path, 3);
    check.number(material, "alphaCutoff", path);
    check.one_of(material, "alphaMode", path, {"OPAQUE", "MASK", "BLEND"});
    check.boolean(material, "doubleSided", path);
    if (const json* extensions = check.object(material, "extensions", path)) {
      if (const json* strength =
              check.object(*extensions, "KHR_materials_emissive_strength", path + ".extensions")) {
        check.number(*strength, "emissiveStrength",
                     path + ".extensions.KHR_materials_emissive_strength");
      }
      if (const json* transmission =
              check.object(*extensions, "KHR_materials_transmission", path + ".extensions")) {
        const std::string where = path + ".extensions.KHR_materials_transmission";
        check.number(*transmission, "transmissionFactor", where);
        check.texture_reference(*transmission, "transmissionTexture", where);
      }
    }
    for (const char* key : {"emissiveTexture", "normalTexture", "occlusionTexture"}) {
      check.texture_reference(material, key, path);
    }
  });
  check.each(root, "textures", [&](const json& texture, const std::string& path) {
    check.index(texture, "source", path);
    check.index(texture, "sampler", path);
  });
  check.each(root, "samplers", [&](const json& sampler, const std::string& path) {
    for (const char* key : {"magFilter", "minFilter", "wrapS", "wrapT"}) {
      check.integer(sampler, key, path, 0);
    }
  });
  check.each(root, "images", [&](const json& image, const std::string& path) {
    check.string(image, "uri", path);
    check.string(image, "mimeType", path);
    check.index(image, "bufferView", path);
  });
  check.each(root, "accessors", [&](const json& accessor, const std::string& path) {
    check.index(accessor, "bufferView", path);
    check.integer(accessor, "byteOffset", path, 0);
    check.integer(accessor, "componentType", path, 0);
    check.integer(accessor, "count", path, 1);
    check.one_of(accessor, "type", path,
                 {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"});
    check.boolean(accessor, "normalized", path);
    check.numbers(accessor, "min", path, 0);
    check.numbers(accessor, "max", path, 0);
  });
  check.each(root, "bufferViews", [&](const json& view, const std::string& path) {
    check.index(view, "buffer", path);
    check.integer(view, "byteOffset", path, 0);
    check.integer(view, "byteLength", path, 1);
    check.integer(view, "byteStride", path, 4);
  });
  check.each(root, "buffers", [&](const json& buffer, const std::string& path) {
    check.string(buffer, "uri", path);
    check.integer(buffer, "byteLength", path, 1);
  });
  check.each(root, "cameras", [&](const json& camera, const std::string& path) {
    check.one_of(camera, "type", path, {"perspective", "orthographic"});
    if (const json* lens = check.object(camera, "perspective", path)) {
      for (const char* key : {"yfov", "znear", "zfar", "aspectRatio"}) {
        check.number(*lens, key, path + ".perspective");
      }
    }
    if (const json* lens = check.object(camera, "orthographic", path)) {
      for (const char* key : {"xmag", "ymag", "znear", "zfar"}) {
        check.number(*lens, key, path + ".orthographic");
      }
    }
  });
  if (const json* extensions = check.object(root, "extensions", "")) {
    if (const json* punctual = check.object(*extensions, "KHR_lights_punctual", "extensions")) {
      check.each(*punctual, "lights", [&](const json& light, const std::string& path) {
        const std::string where = "extensions.KHR_lights_punctual." + path;
        check.one_of(light, "type", where, {"directional", "point", "spot"});
        check.numbers(light, "color", where, 3);
        check.number(light, "intensity", where);
        check.number(light, "range", where);
        if (const json* spot = check.object(light, "spot", where)) {
          check.number(*spot, "innerConeAngle", where + ".spot");
          check.number(*spot, "outerConeAngle", where + ".spot");
        }
      });
    }
  }
  check.done();
}

}  // namespace rad::gltf
