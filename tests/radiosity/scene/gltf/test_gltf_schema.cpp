// Fields of the wrong JSON type or out of the schema's range, which tinygltf reads as absent: each
// is refused in one line naming its path, where the file would otherwise load with parts missing.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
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

// The rest of what the loader reads: materials' modes and flags, accessors, buffer views,
// samplers, cameras and lights, each of the type and least value the schema gives it.
TEST(GltfSchema, EveryObjectTheLoaderReadsIsChecked) {
  using json = nlohmann::json;
  const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
      {[](json& root) { root["materials"][0]["alphaMode"] = "TRANSPARENT"; },
       "materials[0].alphaMode must be one of OPAQUE, MASK, BLEND, got \"TRANSPARENT\""},
      {[](json& root) { root["materials"][0]["doubleSided"] = "yes"; },
       "materials[0].doubleSided must be true or false, got a string"},
      {[](json& root) {
         root["materials"][0]["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] =
             "5";
       },
       "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength must be a "
       "number"},
      {[](json& root) { root["accessors"][0]["count"] = 0; },
       "accessors[0].count must be at least 1, got 0"},
      {[](json& root) { root["accessors"][0]["type"] = "VEC5"; },
       "accessors[0].type must be one of SCALAR"},
      {[](json& root) { root["bufferViews"][0]["byteStride"] = 2; },
       "bufferViews[0].byteStride must be at least 4, got 2"},
      {[](json& root) { root["buffers"][0]["byteLength"] = "many"; },
       "buffers[0].byteLength must be a whole number, got a string"},
      {[](json& root) {
         root["samplers"] = json::array({{{"wrapS", "repeat"}}});
       },
       "samplers[0].wrapS must be a whole number, got a string"},
      {[](json& root) { root["cameras"][0]["type"] = "fisheye"; },
       "cameras[0].type must be one of perspective, orthographic"},
      {[](json& root) { root["cameras"][0]["perspective"]["yfov"] = "wide"; },
       "cameras[0].perspective.yfov must be a number, got a string"},
      {[](json& root) {
         root["extensions"]["KHR_lights_punctual"]["lights"] =
             json::array({{{"type", "point"}, {"intensity", "bright"}}});
       },
       "extensions.KHR_lights_punctual.lights[0].intensity must be a number, got a string"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    expect_refused("object-" + std::to_string(k), cases[k].first, cases[k].second);
  }
}

// One pass finds every problem, and the one line names each (the first eight of them).
TEST(GltfSchema, EveryProblemIsNamedInTheOneLine) {
  const std::string message = refusal(edited_room("three", [](nlohmann::json& root) {
    root["nodes"][1]["mesh"] = "0";
    root["materials"][0]["doubleSided"] = 1;
    root["accessors"][0]["count"] = -4;
  }));
  EXPECT_NE(message.find("3 problems: "), std::string::npos) << message;
  for (const std::string words :
       {"nodes[1].mesh must be an index, got a string",
        "materials[0].doubleSided must be true or false, got the number 1",
        "accessors[0].count must be at least 1, got -4"}) {
    EXPECT_NE(message.find(words), std::string::npos) << message;
  }
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  const std::string many = refusal(edited_room("many", [](nlohmann::json& root) {
    for (int k = 0; k < 12; ++k) root["nodes"].push_back({{"mesh", "x"}});
  }));
  EXPECT_NE(many.find("12 problems: "), std::string::npos) << many;
  EXPECT_NE(many.find("; and 4 more; fix the file or re-export it"), std::string::npos) << many;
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
