// Fields of the wrong JSON type or out of the schema's range, which tinygltf reads as absent: each
// is refused in one line naming its path, where the file would otherwise load with parts missing.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "radiosity/common/errors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "tests/support/run_command.h"

namespace rad {
namespace {

const std::filesystem::path kData = RADIOSITY_TEST_DATA_DIR;

std::string refusal(const std::filesystem::path& path) {
  try {
    load_gltf(path);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << path << " loaded";
  return {};
}

// tests/data/small_room_embedded.gltf (a room and a light, nodes[1] the room) changed by `edit`.
std::filesystem::path edited_room(const std::string& name,
                                  const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json root = nlohmann::json::parse(test::read_text(kData / "small_room_embedded.gltf"));
  edit(root);
  const auto path = test::scratch_directory("gltf-schema") / (name + ".gltf");
  std::ofstream(path) << root.dump();
  return path;
}

void expect_refused(const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                    const std::string& words) {
  const std::string message = refusal(edited_room(name, edit));
  EXPECT_NE(message.find(words), std::string::npos) << message;
  EXPECT_NE(message.find("fix the file or re-export it"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(GltfSchema, TheUneditedRoomLoads) {
  EXPECT_EQ(load_gltf(edited_room("unedited", [](nlohmann::json&) {})).triangle_count(), 4u);
}

// Long strings (a 4 KB base64 buffer here) are left out of the check's parse; names with escaped
// quotes and backslashes around them do not lose it its place.
TEST(GltfSchema, LongStringsAndEscapesAroundThemKeepTheCheckInPlace) {
  const auto add_long_buffer = [](nlohmann::json& root) {
    root["buffers"].push_back(
        {{"byteLength", 3072},
         {"uri", "data:application/octet-stream;base64," + std::string(4096, 'A')},
         {"name", "a \"quoted\\\" name\\"}});
    root["nodes"][0]["name"] = std::string(300, '"');
  };
  EXPECT_EQ(load_gltf(edited_room("long-strings", add_long_buffer)).triangle_count(), 4u);
  expect_refused(
      "long-strings-then-mesh-string",
      [&](nlohmann::json& root) {
        add_long_buffer(root);
        root["nodes"][1]["mesh"] = "0";
      },
      "nodes[1].mesh must be an index, got a string");
}

TEST(GltfSchema, MeshIndexGivenAsAStringIsRefused) {
  expect_refused(
      "mesh-string", [](nlohmann::json& root) { root["nodes"][1]["mesh"] = "0"; },
      "nodes[1].mesh must be an index, got a string");
}

TEST(GltfSchema, PositionGivenAsAnObjectIsRefused) {
  expect_refused(
      "position-object",
      [](nlohmann::json& root) {
        root["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = nlohmann::json::object();
      },
      "meshes[0].primitives[0].attributes.POSITION must be an index, got an object");
}

TEST(GltfSchema, BaseColorFactorGivenAsAStringIsRefused) {
  expect_refused(
      "colour-string",
      [](nlohmann::json& root) {
        root["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = "red";
      },
      "materials[0].pbrMetallicRoughness.baseColorFactor must be an array, got a string");
  expect_refused(
      "colour-short",
      [](nlohmann::json& root) {
        root["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {1, 0};
      },
      "materials[0].pbrMetallicRoughness.baseColorFactor must hold 4 numbers, got 2");
}

TEST(GltfSchema, NegativeIndicesAreRefused) {
  expect_refused(
      "mesh-negative", [](nlohmann::json& root) { root["nodes"][1]["mesh"] = -1; },
      "nodes[1].mesh must be an index from 0, got -1");
  expect_refused(
      "material-negative",
      [](nlohmann::json& root) { root["meshes"][0]["primitives"][0]["material"] = -2; },
      "meshes[0].primitives[0].material must be an index from 0, got -2");
  expect_refused(
      "scene-negative", [](nlohmann::json& root) { root["scene"] = -1; },
      "scene must be an index from 0, got -1");
  expect_refused(
      "scene-node-negative", [](nlohmann::json& root) { root["scenes"][0]["nodes"][0] = -3; },
      "scenes[0].nodes[0] must be an index from 0, got -3");
}

TEST(GltfSchema, AssetVersionOtherThanTwoIsRefused) {
  const std::string message = refusal(
      edited_room("version-1", [](nlohmann::json& root) { root["asset"]["version"] = "1.0"; }));
  EXPECT_NE(message.find("asset.version is \"1.0\", but this loader reads glTF 2.0 only"),
            std::string::npos)
      << message;
}

TEST(GltfSchema, GlbVersionOtherThanTwoIsRefused) {
  std::ifstream in(kData / "small_room.glb", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 20u);
  bytes[4] = 99;
  const auto path = test::scratch_directory("gltf-schema") / "version-99.glb";
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<long>(bytes.size()));
  const std::string message = refusal(path);
  EXPECT_NE(message.find("is a GLB file of version 99, but this loader reads GLB version 2"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace rad
