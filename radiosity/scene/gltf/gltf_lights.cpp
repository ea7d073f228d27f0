// KHR_lights_punctual: the lights that nodes carry, placed in the world by the node's transform.
// tinygltf parses the file's light list; this checks each light against the extension's rules
// and resolves the node's reference to it.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

constexpr const char* kExtension = "KHR_lights_punctual";

std::string describe_light(const GltfFile& file, int index) {
  const std::string& name = file.model.lights[static_cast<std::size_t>(index)].name;
  return std::string(kExtension) + " light " + std::to_string(index) +
         (name.empty() ? "" : " \"" + name + "\"");
}

}  // namespace

void add_node_light(const GltfFile& file, int node, const glm::dmat4& world, Scene& scene) {
  const tinygltf::Node& holder = file.model.nodes[static_cast<std::size_t>(node)];
  const auto extension = holder.extensions.find(kExtension);
  if (extension == holder.extensions.end()) return;
  const tinygltf::Value& reference = extension->second.Get("light");
  if (!reference.IsInt()) {
    file.refuse(describe_node(file, node) + " has a " + kExtension +
                " extension without an integer \"light\"; re-export the file");
  }
  const int index = reference.GetNumberAsInt();
  if (index < 0 || static_cast<std::size_t>(index) >= file.model.lights.size()) {
    file.refuse(describe_node(file, node) + " refers to light " + std::to_string(index) +
                ", which does not exist; re-export the file");
  }
  const tinygltf::Light& source = file.model.lights[static_cast<std::size_t>(index)];
  const std::string what = describe_light(file, index) + " (on " + describe_node(file, node) + ")";

  PunctualLight light;
  light.name = !source.name.empty() ? source.name : "light " + std::to_string(index);
  if (source.type == "point") {
    light.type = PunctualLight::Type::Point;
  } else if (source.type == "spot") {
    light.type = PunctualLight::Type::Spot;
  } else if (source.type == "directional") {
    light.type = PunctualLight::Type::Directional;
  } else {
    file.refuse(what + " has type \"" + source.type +
                "\"; the extension defines point, spot and directional");
  }
  if (!source.color.empty()) {
    const bool valid = source.color.size() == 3 && source.color[0] >= 0.0 &&
                       source.color[1] >= 0.0 && source.color[2] >= 0.0 &&
                       std::isfinite(source.color[0] + source.color[1] + source.color[2]);
    if (!valid) {
      file.refuse(what + " has a colour that is not three finite numbers of at least 0; fix it");
    }
    light.color = {source.color[0], source.color[1], source.color[2]};
  }
  if (!(source.intensity >= 0.0) || !std::isfinite(source.intensity)) {
    file.refuse(what + " has intensity " + std::to_string(source.intensity) +
                "; it must be a finite number of at least 0");
  }
  light.intensity = source.intensity;
  // tinygltf reads an absent range as 0, which the extension forbids as a value: both mean
  // infinite here.
  if (!(source.range >= 0.0)) {
    file.refuse(what + " has range " + std::to_string(source.range) + "; it must be above 0");
  }
  light.range = std::isfinite(source.range) ? source.range : 0.0;
  if (light.type == PunctualLight::Type::Spot) {
    light.inner_cone_angle = source.spot.innerConeAngle;
    light.outer_cone_angle = source.spot.outerConeAngle;
    const bool valid = light.inner_cone_angle >= 0.0 &&
                       light.inner_cone_angle < light.outer_cone_angle &&
                       light.outer_cone_angle <= 0.5 * std::numbers::pi + 1e-9;
    if (!valid) {
      file.refuse(what + " has innerConeAngle " + std::to_string(light.inner_cone_angle) +
                  " and outerConeAngle " + std::to_string(light.outer_cone_angle) +
                  "; the extension needs 0 <= inner < outer <= pi/2");
    }
  }

  // Position from the translation, direction from the rotation: the extension ignores scale,
  // except as it turns the direction (a non-uniform scale can), so only the direction is
  // normalised, after dividing by its largest component: the squared length of a direction
  // scaled by 1e200 overflows, and of one scaled by 1e-200 underflows, where the direction itself
  // is a fine one.
  light.position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
  glm::dvec3 direction = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
  const double largest =
      std::max({std::abs(direction.x), std::abs(direction.y), std::abs(direction.z)});
  if (!(largest > 0.0) || !std::isfinite(largest) ||
      !std::isfinite(light.position.x + light.position.y + light.position.z)) {
    file.refuse(what + " has a degenerate (zero-scale) or non-finite transform; fix the node");
  }
  direction /= largest;
  light.direction = glm::normalize(direction);
  scene.lights.push_back(light);
}

}  // namespace rad::gltf
