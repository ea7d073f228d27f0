#pragma once
// A room as Blender's glTF exporter (Khronos glTF Blender I/O, "glTF Separate": .gltf + .bin)
// writes one: metres, +Y up (Blender's +Z converted), every material doubleSided with a
// Principled BSDF's factors, flat-shaded faces with their own vertices and NORMALs, unsigned short
// indices, objects placed by node transforms (a rotated, scaled cube), lit by nothing but an
// emissive plane with emissiveFactor 1,1,1 (KHR_materials_emissive_strength 1 if asked), and a
// camera or none. The walls face inwards, as a room modelled for rendering from inside has them.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

namespace rad::test {

struct BlenderRoomOptions {
  bool camera = false;
  bool emissive_strength_extension = false;
};

namespace blender_room_detail {

struct Primitive {
  std::vector<float> positions;
  std::vector<float> normals;
  std::vector<std::uint16_t> indices;
  int material = 0;
  // A planar quad a-b-c-d, counter-clockwise seen from its front, with its own four vertices.
  void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const glm::vec3 normal = glm::normalize(glm::cross(b - a, c - a));
    const auto first = static_cast<std::uint16_t>(positions.size() / 3);
    for (const glm::vec3& p : {a, b, c, d}) {
      positions.insert(positions.end(), {p.x, p.y, p.z});
      normals.insert(normals.end(), {normal.x, normal.y, normal.z});
    }
    for (const int k : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(first + k));
  }
};

// The inside of the box [low, high] (faces inwards): -x, +x, -y (floor), +y, -z, +z, each face
// into the primitive its index picks.
inline void box_inside(std::vector<Primitive*> faces, glm::vec3 l, glm::vec3 h) {
  faces[0]->quad({l.x, l.y, l.z}, {l.x, h.y, l.z}, {l.x, h.y, h.z}, {l.x, l.y, h.z});
  faces[1]->quad({h.x, l.y, l.z}, {h.x, l.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, l.z});
  faces[2]->quad({l.x, l.y, l.z}, {l.x, l.y, h.z}, {h.x, l.y, h.z}, {h.x, l.y, l.z});
  faces[3]->quad({l.x, h.y, l.z}, {h.x, h.y, l.z}, {h.x, h.y, h.z}, {l.x, h.y, h.z});
  faces[4]->quad({l.x, l.y, l.z}, {h.x, l.y, l.z}, {h.x, h.y, l.z}, {l.x, h.y, l.z});
  faces[5]->quad({l.x, l.y, h.z}, {l.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, l.y, h.z});
}

inline nlohmann::json material(const std::string& name, glm::vec3 base, float emission = 0.0f) {
  nlohmann::json m = {{"name", name},
                      {"doubleSided", true},
                      {"pbrMetallicRoughness",
                       {{"baseColorFactor", {base.r, base.g, base.b, 1.0}},
                        {"metallicFactor", 0.0},
                        {"roughnessFactor", 0.5}}}};
  if (emission > 0.0f) m["emissiveFactor"] = {emission, emission, emission};
  return m;
}

}  // namespace blender_room_detail

// Writes `name`.gltf and `name`.bin into `folder`; returns the .gltf's path. The room is 6 m
// (x) by 2.8 m (y) by 5 m (z) with the floor at y = 0, a red wall at -x, a green one at +x, a
// 1.2 m square light just under the ceiling and a cube of 0.8 m standing on the floor. The
// camera, if any, stands in the +x +z corner at eye height looking across the room, with
// Blender's default 50 mm lens (yfov 0.3996, 16:9).
inline std::filesystem::path write_blender_room(const std::filesystem::path& folder,
                                                const std::string& name,
                                                BlenderRoomOptions options = {}) {
  using namespace blender_room_detail;
  Primitive white, red, green, floor, lamp, cube;
  white.material = 0, red.material = 1, green.material = 2, floor.material = 3;
  lamp.material = 4, cube.material = 0;
  box_inside({&red, &green, &floor, &white, &white, &white}, {-3.0f, 0.0f, -2.5f},
             {3.0f, 2.8f, 2.5f});
  lamp.quad({-0.6f, 2.75f, -0.6f}, {0.6f, 2.75f, -0.6f}, {0.6f, 2.75f, 0.6f},
            {-0.6f, 2.75f, 0.6f});  // facing down
  // Blender's default cube, +-1 and facing outwards; its node scales it to 0.8 m and turns it.
  box_inside({&cube, &cube, &cube, &cube, &cube, &cube}, glm::vec3(-1.0f), glm::vec3(1.0f));
  for (std::size_t i = 0; i < cube.indices.size(); i += 3) {
    std::swap(cube.indices[i + 1], cube.indices[i + 2]);
  }
  for (float& n : cube.normals) n = -n;

  std::vector<unsigned char> bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  auto append = [&](const void* data, std::size_t bytes, int target) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    views.push_back(
        {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}, {"target", target}});
    const auto* begin = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), begin, begin + bytes);
    return static_cast<int>(views.size() - 1);
  };
  auto primitive_json = [&](const Primitive& p) {
    glm::vec3 low(1e30f), high(-1e30f);
    for (std::size_t i = 0; i < p.positions.size(); i += 3) {
      const glm::vec3 v(p.positions[i], p.positions[i + 1], p.positions[i + 2]);
      low = glm::min(low, v), high = glm::max(high, v);
    }
    const std::size_t count = p.positions.size() / 3;
    accessors.push_back({{"bufferView", append(p.positions.data(), 4 * p.positions.size(), 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"},
                         {"min", {low.x, low.y, low.z}},
                         {"max", {high.x, high.y, high.z}}});
    accessors.push_back({{"bufferView", append(p.normals.data(), 4 * p.normals.size(), 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"}});
    accessors.push_back({{"bufferView", append(p.indices.data(), 2 * p.indices.size(), 34963)},
                         {"componentType", 5123},
                         {"count", p.indices.size()},
                         {"type", "SCALAR"}});
    const int a = static_cast<int>(accessors.size());
    return nlohmann::json{{"attributes", {{"POSITION", a - 3}, {"NORMAL", a - 2}}},
                          {"indices", a - 1},
                          {"material", p.material}};
  };

  nlohmann::json gltf;
  gltf["asset"] = {{"generator", "Khronos glTF Blender I/O v4.2.70"}, {"version", "2.0"}};
  gltf["scene"] = 0;
  nlohmann::json lamp_material = material("Emission", glm::vec3(0.0f), 1.0f);
  if (options.emissive_strength_extension) {
    gltf["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    lamp_material["extensions"] = {
        {"KHR_materials_emissive_strength", {{"emissiveStrength", 1.0}}}};
  }
  gltf["materials"] = {material("White", glm::vec3(0.8f)), material("Red", {0.8f, 0.1f, 0.08f}),
                       material("Green", {0.1f, 0.7f, 0.1f}), material("Floor", glm::vec3(0.6f)),
                       lamp_material};
  gltf["meshes"] = {{{"name", "Room"},
                     {"primitives",
                      {primitive_json(white), primitive_json(red), primitive_json(green),
                       primitive_json(floor)}}},
                    {{"name", "Light"}, {"primitives", {primitive_json(lamp)}}},
                    {{"name", "Cube"}, {"primitives", {primitive_json(cube)}}}};
  const float turn = 0.5f * glm::radians(30.0f);
  gltf["nodes"] = {{{"name", "Room"}, {"mesh", 0}},
                   {{"name", "Light"}, {"mesh", 1}},
                   {{"name", "Cube"},
                    {"mesh", 2},
                    {"translation", {0.8, 0.4, -0.5}},
                    {"rotation", {0.0, std::sin(turn), 0.0, std::cos(turn)}},
                    {"scale", {0.4, 0.4, 0.4}}}};
  gltf["scenes"] = {{{"name", "Scene"}, {"nodes", {0, 1, 2}}}};
  if (options.camera) {
    gltf["cameras"] = {
        {{"name", "Camera"},
         {"type", "perspective"},
         {"perspective",
          {{"aspectRatio", 1.7777777}, {"yfov", 0.39959652}, {"znear", 0.1}, {"zfar", 100.0}}}}};
    // Turned 45 degrees about +y (towards -x, -z) and tilted 10 degrees down, as a node's
    // rotation (glTF's cameras look down their local -z).
    const glm::dquat turn = glm::angleAxis(glm::radians(45.0), glm::dvec3(0.0, 1.0, 0.0)) *
                            glm::angleAxis(glm::radians(-10.0), glm::dvec3(1.0, 0.0, 0.0));
    gltf["nodes"].push_back({{"name", "Camera"},
                             {"camera", 0},
                             {"translation", {2.6, 1.6, 2.1}},
                             {"rotation", {turn.x, turn.y, turn.z, turn.w}}});
    gltf["scenes"][0]["nodes"].push_back(3);
  }
  gltf["bufferViews"] = views;
  gltf["accessors"] = accessors;
  gltf["buffers"] = {{{"byteLength", bin.size()}, {"uri", name + ".bin"}}};

  std::ofstream(folder / (name + ".bin"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
  const std::filesystem::path path = folder / (name + ".gltf");
  std::ofstream(path) << gltf.dump(2);
  return path;
}

}  // namespace rad::test
