#include "radiosity/scene/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "radiosity/common/errors.h"

namespace rad {

namespace {

// Brings a texture coordinate into one period of its wrap mode first, so that the texel indices
// computed from it stay small whatever the coordinate (and never overflow an int).
double reduce_coordinate(double t, WrapMode mode) {
  if (!std::isfinite(t)) return 0.0;
  switch (mode) {
    case WrapMode::Repeat:
      return t - std::floor(t);
    case WrapMode::MirroredRepeat:
      return t - 2.0 * std::floor(0.5 * t);
    case WrapMode::ClampToEdge:
      return std::clamp(t, 0.0, 1.0);
  }
  return 0.0;
}

// Maps a texel index in [-1, 2 * size] onto [0, size) the way the wrap mode extends the image.
int wrap_texel(int i, int size, WrapMode mode) {
  switch (mode) {
    case WrapMode::Repeat:
      return ((i % size) + size) % size;
    case WrapMode::MirroredRepeat: {
      const int period = 2 * size;
      const int m = ((i % period) + period) % period;
      return m < size ? m : period - 1 - m;
    }
    case WrapMode::ClampToEdge:
      return std::clamp(i, 0, size - 1);
  }
  return 0;
}

struct TexelPair {
  int first;
  int second;
  double weight_of_second;
};

// The two texels whose centres, at (i + 0.5) / size, bracket coordinate t.
TexelPair bracketing_texels(double t, int size, WrapMode mode) {
  const double x = reduce_coordinate(t, mode) * size - 0.5;
  const double lower = std::floor(x);
  const int i = static_cast<int>(lower);
  return {wrap_texel(i, size, mode), wrap_texel(i + 1, size, mode), x - lower};
}

bool has_light(const Texture& texture) {
  return std::any_of(texture.texels.begin(), texture.texels.end(), [](const glm::vec3& texel) {
    return texel.r > 0.0f || texel.g > 0.0f || texel.b > 0.0f;
  });
}

}  // namespace

glm::dvec3 Texture::sample(glm::dvec2 uv) const {
  if (width <= 0 || height <= 0 || texels.empty()) return glm::dvec3(1.0);
  const TexelPair column = bracketing_texels(uv.x, width, wrap_s);
  const TexelPair row = bracketing_texels(uv.y, height, wrap_t);
  auto texel = [&](int x, int y) {
    return glm::dvec3(texels[static_cast<std::size_t>(y) * width + x]);
  };
  const glm::dvec3 upper = glm::mix(texel(column.first, row.first), texel(column.second, row.first),
                                    column.weight_of_second);
  const glm::dvec3 lower = glm::mix(texel(column.first, row.second),
                                    texel(column.second, row.second), column.weight_of_second);
  return glm::mix(upper, lower, row.weight_of_second);
}

Bounds Scene::bounds() const {
  if (corner_position.empty()) return {};
  Bounds box{corner_position.front(), corner_position.front()};
  for (const glm::dvec3& p : corner_position) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  return box;
}

bool Scene::has_emission() const {
  // glTF multiplies the emissive texture by emissiveFactor, so a material emits only where both
  // are nonzero; an all-black emissive texture means no light whatever the factor.
  std::vector<bool> emits(materials.size(), false);
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const Material& material = materials[m];
    const bool factor_emits = glm::any(glm::greaterThan(material.emission, glm::dvec3(0.0)));
    const int texture = material.emissive_texture;
    const bool texture_emits =
        texture < 0 ||
        (static_cast<std::size_t>(texture) < textures.size() && has_light(textures[texture]));
    emits[m] = factor_emits && texture_emits;
  }
  return std::any_of(triangle_material.begin(), triangle_material.end(),
                     [&](std::uint32_t m) { return m < emits.size() && emits[m]; });
}

Camera frame_scene(const Bounds& bounds, double aspect) {
  Camera camera;
  camera.name = "framed";
  camera.yfov = 0.8;
  camera.aspect = aspect;
  const double radius = std::max(0.5 * bounds.diagonal(), 1e-6);
  // The narrower of the two fields of view decides how far back the bounding sphere fits.
  const double half_vertical = 0.5 * camera.yfov;
  const double half_horizontal =
      aspect > 0.0 ? std::atan(std::tan(half_vertical) * aspect) : half_vertical;
  const double distance = radius / std::sin(std::min(half_vertical, half_horizontal));
  // glTF's front is +Z and its up +Y: look from front-right-above, 45 degrees round, 30 up.
  const double azimuth = glm::radians(45.0);
  const double elevation = glm::radians(30.0);
  const glm::dvec3 towards_camera(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                  std::cos(azimuth) * std::cos(elevation));
  camera.position = bounds.center() + distance * towards_camera;
  camera.forward = -towards_camera;
  const glm::dvec3 world_up(0.0, 1.0, 0.0);
  camera.up = glm::normalize(world_up - glm::dot(world_up, camera.forward) * camera.forward);
  // The whole sphere lies between distance - radius and distance + radius; keep a margin and a
  // near plane not so close that depth precision suffers.
  camera.znear = std::max(0.5 * (distance - radius), 1e-3 * radius);
  camera.zfar = distance + 2.0 * radius;
  return camera;
}

std::size_t find_camera(const Scene& scene, std::string_view selector) {
  for (std::size_t c = 0; c < scene.cameras.size(); ++c) {
    if (scene.cameras[c].name == selector) return c;
  }
  std::size_t index = 0;
  const auto [end, error] =
      std::from_chars(selector.data(), selector.data() + selector.size(), index);
  if (error == std::errc() && end == selector.data() + selector.size() && !selector.empty() &&
      index < scene.cameras.size()) {
    return index;
  }
  std::string names;
  for (std::size_t c = 0; c < scene.cameras.size() && c < 10; ++c) {
    names += (c == 0 ? "" : ", ") + std::to_string(c) + " \"" + scene.cameras[c].name + "\"";
  }
  if (scene.cameras.size() > 10) names += ", ...";
  throw InputError(scene.source.string() + ": has no camera \"" + std::string(selector) + "\"" +
                   (scene.cameras.empty()
                        ? "; it has no cameras, so leave out --camera"
                        : "; it has " + std::to_string(scene.cameras.size()) +
                              " camera(s): " + names + "; give one of those names or indices"));
}

}  // namespace rad
