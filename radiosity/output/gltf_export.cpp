#include "radiosity/output/gltf_export.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "radiosity/common/atomic_file.h"

namespace rad {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    std::uint32_t chunk = std::uint8_t(bytes[i]) << 16;
    if (left > 1) chunk |= std::uint8_t(bytes[i + 1]) << 8;
    if (left > 2) chunk |= std::uint8_t(bytes[i + 2]);
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += left > 1 ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += left > 2 ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

class BufferBuilder {
 public:
  // Appends `bytes` as a new bufferView (4-byte aligned) and returns its index.
  int add_view(const void* data, std::size_t size, int target, json& views) {
    while (bytes_.size() % 4) bytes_.push_back('\0');
    const std::size_t offset = bytes_.size();
    bytes_.append(static_cast<const char*>(data), size);
    views.push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}, {"target", target}});
    return static_cast<int>(views.size()) - 1;
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

json vec3_accessor(int view, std::span<const glm::vec3> values) {
  glm::vec3 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
  for (const glm::vec3& v : values) {
    low = glm::min(low, v);
    high = glm::max(high, v);
  }
  return {{"bufferView", view}, {"componentType", kFloat},      {"count", values.size()},
          {"type", "VEC3"},     {"min", {low.x, low.y, low.z}}, {"max", {high.x, high.y, high.z}}};
}

std::string glb_container(const std::string& json_text, const std::string& binary) {
  auto padded = [](std::string chunk, char pad) {
    while (chunk.size() % 4) chunk.push_back(pad);
    return chunk;
  };
  const std::string json_chunk = padded(json_text, ' ');
  const std::string binary_chunk = padded(binary, '\0');
  std::string out;
  auto put32 = [&](std::uint32_t value) { out.append(reinterpret_cast<const char*>(&value), 4); };
  put32(0x46546C67);  // "glTF", little-endian like the rest of the container
  put32(2);
  put32(static_cast<std::uint32_t>(12 + 8 + json_chunk.size() + 8 + binary_chunk.size()));
  put32(static_cast<std::uint32_t>(json_chunk.size()));
  put32(0x4E4F534A);  // "JSON"
  out += json_chunk;
  put32(static_cast<std::uint32_t>(binary_chunk.size()));
  put32(0x004E4942);  // "BIN\0"
  out += binary_chunk;
  return out;
}

}  // namespace

std::string encode_baked_gltf(const std::filesystem::path& path, const Scene& scene,
                              const ElementMesh& mesh, std::span<const glm::vec3> vertex_radiosity,
                              float exposure) {
  // A vertex carries one colour in glTF: a two-sided mesh's backs (vertex_colors.h) stay behind.
  vertex_radiosity = vertex_radiosity.first(std::min(vertex_radiosity.size(), mesh.vertex_count()));
  // Positions are stored as float in world units; for scenes far from the origin a node
  // translation keeps them precise.
  glm::dvec3 low(std::numeric_limits<double>::max()), high(std::numeric_limits<double>::lowest());
  for (const glm::dvec3& p : mesh.vertex_position) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  const glm::dvec3 origin = mesh.vertex_count() ? 0.5 * (low + high) : glm::dvec3(0.0);
  std::vector<glm::vec3> positions(mesh.vertex_count());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    positions[v] = glm::vec3(mesh.vertex_position[v] - origin);
  }

  json document;
  document["asset"] = {{"version", "2.0"}, {"generator", "radiosity-bake"}};
  document["extensionsUsed"] = {"KHR_materials_unlit"};
  json views = json::array();
  json accessors = json::array();
  BufferBuilder buffer;
  const int position_view =
      buffer.add_view(positions.data(), positions.size() * sizeof(glm::vec3), kArrayBuffer, views);
  accessors.push_back(vec3_accessor(position_view, positions));
  std::vector<glm::vec3> colors(vertex_radiosity.size());
  for (std::size_t v = 0; v < colors.size(); ++v) {
    colors[v] = glm::clamp(vertex_radiosity[v] * exposure, 0.0f, 1.0f);
  }
  const int color_view =
      buffer.add_view(colors.data(), colors.size() * sizeof(glm::vec3), kArrayBuffer, views);
  accessors.push_back(vec3_accessor(color_view, colors));
  const int radiosity_view =
      buffer.add_view(vertex_radiosity.data(), vertex_radiosity.size_bytes(), kArrayBuffer, views);
  accessors.push_back(vec3_accessor(radiosity_view, vertex_radiosity));

  // One primitive per material, so the file keeps which surface is which.
  std::map<std::uint32_t, std::vector<std::uint32_t>> indices_by_material;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    auto& indices = indices_by_material[mesh.element_material[e]];
    indices.insert(indices.end(), mesh.element_vertices[e].begin(), mesh.element_vertices[e].end());
  }
  json primitives = json::array();
  json materials = json::array();
  for (const auto& [material_index, indices] : indices_by_material) {
    const int view = buffer.add_view(indices.data(), indices.size() * sizeof(std::uint32_t),
                                     kElementArrayBuffer, views);
    const auto [min_index, max_index] = std::minmax_element(indices.begin(), indices.end());
    accessors.push_back({{"bufferView", view},
                         {"componentType", kUnsignedInt},
                         {"count", indices.size()},
                         {"type", "SCALAR"},
                         {"min", {*min_index}},
                         {"max", {*max_index}}});
    const Material source =
        material_index < scene.materials.size() ? scene.materials[material_index] : Material{};
    materials.push_back(
        {{"name", source.name.empty() ? "material" + std::to_string(material_index) : source.name},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
           {"metallicFactor", 0.0},
           {"roughnessFactor", 1.0}}},
         {"extensions", {{"KHR_materials_unlit", json::object()}}},
         {"extras",
          {{"radiosity",
            {{"reflectance", {source.base_color.r, source.base_color.g, source.base_color.b}},
             {"emission", {source.emission.r, source.emission.g, source.emission.b}}}}}}});
    primitives.push_back({{"attributes", {{"POSITION", 0}, {"COLOR_0", 1}, {"_RADIOSITY", 2}}},
                          {"indices", static_cast<int>(accessors.size()) - 1},
                          {"material", static_cast<int>(materials.size()) - 1},
                          {"mode", 4}});
  }

  document["meshes"] = {{{"name", "radiosity"}, {"primitives", primitives}}};
  document["materials"] = materials;
  document["nodes"] = {
      {{"name", "radiosity"}, {"mesh", 0}, {"translation", {origin.x, origin.y, origin.z}}}};
  document["scenes"] = {{{"nodes", {0}}}};
  document["scene"] = 0;
  document["accessors"] = accessors;
  document["bufferViews"] = views;
  const bool binary = path.extension() == ".glb" || path.extension() == ".GLB";
  json gltf_buffer = {{"byteLength", buffer.bytes().size()}};
  if (!binary) {
    gltf_buffer["uri"] = "data:application/octet-stream;base64," + base64(buffer.bytes());
  }
  document["buffers"] = {gltf_buffer};

  const std::string text = document.dump(binary ? -1 : 1);
  return binary ? glb_container(text, buffer.bytes()) : text + "\n";
}

void write_baked_gltf(const std::filesystem::path& path, const Scene& scene,
                      const ElementMesh& mesh, std::span<const glm::vec3> vertex_radiosity,
                      float exposure) {
  write_file_atomic(path, encode_baked_gltf(path, scene, mesh, vertex_radiosity, exposure));
}

}  // namespace rad
