// The bytes a scene's accessors expand to as the loader reads them, added up from the counts
// alone before anything is read. An accessor without a buffer view is `count` zeros at no cost
// in the file: 1.7 KB of JSON sharing such accessors of 2^24 vertices among 8 primitives asked
// for 8 GB, and ended in an out-of-memory error that blamed the element size.

#include <cstdio>
#include <limits>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

// What the loader holds per value it reads (doubles: gltf_accessors.cpp) and per triangle corner
// it builds (position, the base colour and emissive coordinates: scene.h).
constexpr std::uint64_t kPositionBytes = sizeof(glm::dvec3);
constexpr std::uint64_t kTexcoordBytes = sizeof(glm::dvec2);
constexpr std::uint64_t kColorBytes = sizeof(glm::dvec4);
constexpr std::uint64_t kIndexBytes = sizeof(std::uint32_t);
constexpr std::uint64_t kCornerBytes = sizeof(glm::dvec3) + 2 * sizeof(glm::dvec2);

// Sums without wrapping: a count near 2^64 saturates instead.
class ByteCount {
 public:
  void add(std::uint64_t count, std::uint64_t bytes_each) {
    constexpr std::uint64_t kMost = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t bytes = count > kMost / bytes_each ? kMost : count * bytes_each;
    total_ = bytes > kMost - total_ ? kMost : total_ + bytes;
  }
  std::uint64_t total() const { return total_; }

 private:
  std::uint64_t total_ = 0;
};

// "4 GiB", "10.5 GiB", "512 MiB": bounds as a user reads them.
std::string short_bytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %s", value, units[unit]);
  return text;
}

// The accessor's count, or 0 for an index the reading will refuse anyway.
std::uint64_t count_of(const GltfFile& file, int accessor) {
  if (accessor < 0 || static_cast<std::size_t>(accessor) >= file.model.accessors.size()) return 0;
  return file.model.accessors[static_cast<std::size_t>(accessor)].count;
}

std::uint64_t attribute_count(const GltfFile& file, const tinygltf::Primitive& primitive,
                              const std::string& name) {
  const auto found = primitive.attributes.find(name);
  return found == primitive.attributes.end() ? 0 : count_of(file, found->second);
}

// What SceneAssembler::add_primitive reads and builds for one primitive, placed once.
void add_primitive(const GltfFile& file, const tinygltf::Primitive& primitive,
                   const std::vector<double>& weights, const MaterialTable& materials,
                   ByteCount& bytes) {
  if (primitive.mode >= TINYGLTF_MODE_POINTS && primitive.mode <= TINYGLTF_MODE_LINE_STRIP) return;
  const std::uint64_t vertices = attribute_count(file, primitive, "POSITION");
  bytes.add(vertices, kPositionBytes);
  for (std::size_t t = 0; t < primitive.targets.size() && t < weights.size(); ++t) {
    const auto position = primitive.targets[t].find("POSITION");
    if (position != primitive.targets[t].end() && weights[t] != 0.0) {
      bytes.add(count_of(file, position->second), kPositionBytes);
    }
  }
  // The index list (read, or 0, 1, 2, ... without indices), then a corner per index.
  const std::uint64_t corners =
      primitive.indices >= 0 ? count_of(file, primitive.indices) : vertices;
  bytes.add(corners, kIndexBytes + kCornerBytes);
  MaterialReading reading;
  if (primitive.material >= 0 && static_cast<std::size_t>(primitive.material) < materials.size()) {
    reading = materials.planned(static_cast<std::size_t>(primitive.material));
  }
  for (const TextureCoordinates* coordinates :
       {&reading.base_color, &reading.emissive, &reading.transmission}) {
    if (coordinates->set >= 0) {
      bytes.add(attribute_count(file, primitive, "TEXCOORD_" + std::to_string(coordinates->set)),
                kTexcoordBytes);
    }
  }
  if (reading.vertex_color_is_reflectance) {
    bytes.add(attribute_count(file, primitive, "COLOR_0"), kColorBytes);
  }
}

}  // namespace

void check_accessor_budget(const GltfFile& file, const std::vector<int>& roots,
                           const MaterialTable& materials) {
  const auto& nodes = file.model.nodes;
  const auto& meshes = file.model.meshes;
  ByteCount bytes;
  // The walk of SceneAssembler::add_tree, without its checks: a bad index or a second parent
  // is refused there, with the message; here it only ends the branch.
  std::vector<bool> reached(nodes.size(), false);
  std::vector<int> pending(roots.rbegin(), roots.rend());
  while (!pending.empty()) {
    const int index = pending.back();
    pending.pop_back();
    if (index < 0 || static_cast<std::size_t>(index) >= nodes.size() || reached[index]) continue;
    reached[index] = true;
    const tinygltf::Node& node = nodes[static_cast<std::size_t>(index)];
    if (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) < meshes.size()) {
      const tinygltf::Mesh& mesh = meshes[static_cast<std::size_t>(node.mesh)];
      const std::vector<double>& weights = node.weights.empty() ? mesh.weights : node.weights;
      for (const tinygltf::Primitive& primitive : mesh.primitives) {
        add_primitive(file, primitive, weights, materials, bytes);
      }
    }
    pending.insert(pending.end(), node.children.rbegin(), node.children.rend());
  }
  const std::uint64_t limit = file.options.max_accessor_bytes;
  if (bytes.total() > limit) {
    file.refuse("its accessors would expand to " + short_bytes(bytes.total()) +
                " as the scene reads them (values and triangle corners, a shared accessor once "
                "per use), past the limit of " +
                short_bytes(limit) + "; --max-accessor-bytes raises it");
  }
}

}  // namespace rad::gltf
