#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

std::string describe_node(const GltfFile& file, int index) {
  const std::string& name = file.model.nodes[static_cast<std::size_t>(index)].name;
  return "node " + std::to_string(index) + (name.empty() ? "" : " \"" + name + "\"");
}

glm::dmat4 local_transform(const GltfFile& file, int index) {
  const tinygltf::Node& node = file.model.nodes[static_cast<std::size_t>(index)];
  auto check_length = [&](const std::vector<double>& values, std::size_t expected,
                          const char* field) {
    if (!values.empty() && values.size() != expected) {
      file.refuse(describe_node(file, index) + " has a " + field + " of " +
                  std::to_string(values.size()) + " numbers instead of " +
                  std::to_string(expected) + "; re-export the file");
    }
  };
  check_length(node.matrix, 16, "matrix");
  check_length(node.translation, 3, "translation");
  check_length(node.rotation, 4, "rotation");
  check_length(node.scale, 3, "scale");
  glm::dmat4 transform(1.0);
  if (!node.matrix.empty()) {
    transform = glm::make_mat4(node.matrix.data());  // both column-major
  } else {
    if (!node.translation.empty()) {
      transform = glm::translate(transform, glm::make_vec3(node.translation.data()));
    }
    if (!node.rotation.empty()) {
      const auto& q = node.rotation;  // glTF stores x, y, z, w
      const glm::dquat rotation(q[3], q[0], q[1], q[2]);
      const double length = glm::length(rotation);
      if (!(length > 1e-12)) {
        file.refuse(describe_node(file, index) +
                    " has a zero rotation quaternion; re-export the file");
      }
      transform *= glm::mat4_cast(rotation / length);
    }
    if (!node.scale.empty()) transform = glm::scale(transform, glm::make_vec3(node.scale.data()));
  }
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(transform[c][r])) {
        file.refuse(describe_node(file, index) + " has a non-finite transform; re-export the file");
      }
    }
  }
  return transform;
}

std::vector<int> scene_roots(const GltfFile& file, int chosen) {
  const tinygltf::Model& model = file.model;
  if (chosen >= 0 || chosen < -1) {
    if (chosen < 0 || static_cast<std::size_t>(chosen) >= model.scenes.size()) {
      const std::size_t count = model.scenes.size();
      file.refuse("has no scene " + std::to_string(chosen) + ": it has " + std::to_string(count) +
                  (count == 1 ? " scene" : " scenes") +
                  (count == 0 ? "; leave out --scene"
                              : "; choose --scene 0.." + std::to_string(count - 1)));
    }
    return model.scenes[static_cast<std::size_t>(chosen)].nodes;
  }
  if (model.defaultScene >= 0) {
    if (static_cast<std::size_t>(model.defaultScene) >= model.scenes.size()) {
      file.refuse("names scene " + std::to_string(model.defaultScene) + " as its default but has " +
                  std::to_string(model.scenes.size()) + " scenes; re-export the file");
    }
    return model.scenes[static_cast<std::size_t>(model.defaultScene)].nodes;
  }
  if (!model.scenes.empty()) return model.scenes.front().nodes;
  // Without any scene, draw every node that is nobody's child.
  std::vector<bool> is_child(model.nodes.size(), false);
  for (const tinygltf::Node& node : model.nodes) {
    for (int child : node.children) {
      if (child >= 0 && static_cast<std::size_t>(child) < is_child.size()) is_child[child] = true;
    }
  }
  std::vector<int> roots;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    if (!is_child[n]) roots.push_back(static_cast<int>(n));
  }
  return roots;
}

}  // namespace rad::gltf
