#pragma once
// Small scenes built in code for tests: quads, boxes and a lumpy ball with named materials.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"

namespace rad::test {

// Adds a material and returns its index.
inline std::uint32_t add_material(Scene& scene, const std::string& name, glm::dvec3 reflectance,
                                  glm::dvec3 emission = glm::dvec3(0.0)) {
  Material material;
  material.name = name;
  material.base_color = reflectance;
  material.emission = emission;
  scene.materials.push_back(material);
  return static_cast<std::uint32_t>(scene.materials.size() - 1);
}

inline void add_triangle(Scene& scene, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
                         std::uint32_t material) {
  scene.corner_position.insert(scene.corner_position.end(), {a, b, c});
  scene.triangle_material.push_back(material);
}

// A planar quad a-b-c-d, counter-clockwise seen from its front.
inline void add_quad(Scene& scene, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d,
                     std::uint32_t material) {
  add_triangle(scene, a, b, c, material);
  add_triangle(scene, a, c, d, material);
}

// The planar quad a-b-c-d cut into cells x cells smaller quads, as a dense export has it.
inline void add_grid_quad(Scene& scene, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d,
                          std::uint32_t material, int cells) {
  auto at = [&](int i, int j) {
    const double s = double(i) / cells, t = double(j) / cells;
    return (1 - s) * (1 - t) * a + s * (1 - t) * b + s * t * c + (1 - s) * t * d;
  };
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      add_quad(scene, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1), material);
    }
  }
}

// A unit square in the plane z = height spanning [0,1]^2 (times `size`), facing +z or -z.
inline void add_square_z(Scene& scene, double height, bool facing_up, std::uint32_t material,
                         double size = 1.0) {
  const glm::dvec3 a(0, 0, height), b(size, 0, height), c(size, size, height), d(0, size, height);
  if (facing_up) {
    add_quad(scene, a, b, c, d, material);
  } else {
    add_quad(scene, a, d, c, b, material);
  }
}

// The inside of an axis-aligned box: six faces facing inwards, one material each (or one for
// all when the list has a single entry). Face order: -x, +x, -y, +y, -z, +z. Each face is one
// quad, or a grid of cells x cells.
inline void add_box_inside(Scene& scene, glm::dvec3 low, glm::dvec3 high,
                           const std::vector<std::uint32_t>& materials, int cells = 1) {
  auto material = [&](int face) { return materials[materials.size() == 1 ? 0 : face]; };
  const double x0 = low.x, y0 = low.y, z0 = low.z, x1 = high.x, y1 = high.y, z1 = high.z;
  add_grid_quad(scene, {x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, material(0), cells);
  add_grid_quad(scene, {x1, y0, z0}, {x1, y0, z1}, {x1, y1, z1}, {x1, y1, z0}, material(1), cells);
  add_grid_quad(scene, {x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}, material(2), cells);
  add_grid_quad(scene, {x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, material(3), cells);
  add_grid_quad(scene, {x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, material(4), cells);
  add_grid_quad(scene, {x0, y0, z1}, {x0, y1, z1}, {x1, y1, z1}, {x1, y0, z1}, material(5), cells);
}

// A unit floor (reflectance 0.5, material 1) at the bottom of an open-topped unit box with black
// walls (material 0): the floor sees the sky through the opening only.
inline Scene open_box() {
  Scene scene;
  const auto black = add_material(scene, "black", glm::dvec3(0.0));
  const auto floor = add_material(scene, "floor", glm::dvec3(0.5));
  add_box_inside(scene, glm::dvec3(0.0), glm::dvec3(1.0),
                 {black, black, black, black, floor, black});
  scene.triangle_material.resize(10);  // drop the lid (the last face, two triangles)
  scene.corner_position.resize(30);
  return scene;
}

// The outside of an axis-aligned box without its bottom (a block standing on a floor).
inline void add_block_outside(Scene& scene, glm::dvec3 low, glm::dvec3 high,
                              std::uint32_t material) {
  const double x0 = low.x, y0 = low.y, z0 = low.z, x1 = high.x, y1 = high.y, z1 = high.z;
  add_quad(scene, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, material);  // -x
  add_quad(scene, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, material);  // +x
  add_quad(scene, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, material);  // -y
  add_quad(scene, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}, material);  // +y
  add_quad(scene, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, material);  // top +z
}

// The outside of a whole axis-aligned box, its bottom too: a closed solid (closed_solids.h).
inline void add_solid_box(Scene& scene, glm::dvec3 low, glm::dvec3 high, std::uint32_t material) {
  add_block_outside(scene, low, high, material);
  add_quad(scene, {low.x, low.y, low.z}, {low.x, high.y, low.z}, {high.x, high.y, low.z},
           {high.x, low.y, low.z}, material);  // bottom, -z
}

// A lumpy ball about `centre`, radius 1 give or take 0.12, of rings x 2 rings quads (fans at the
// poles, which lie on the z axis): a closed solid facing out, curved and dented as a sculpt is.
inline void add_lumpy_ball(Scene& scene, int rings, glm::dvec3 centre, std::uint32_t material) {
  auto point = [&](int ring, int segment) {
    const double theta = std::numbers::pi * ring / rings;
    const double phi = std::numbers::pi * segment / rings;
    const double r = 1.0 + 0.12 * std::sin(5.0 * theta) * std::cos(4.0 * phi);
    return centre + r * glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta));
  };
  const glm::dvec3 top = centre + glm::dvec3(0, 0, 1), bottom = centre - glm::dvec3(0, 0, 1);
  for (int ring = 0; ring < rings; ++ring) {
    for (int segment = 0; segment < 2 * rings; ++segment) {
      const glm::dvec3 a = ring == 0 ? top : point(ring, segment);
      const glm::dvec3 b = ring == 0 ? top : point(ring, segment + 1);
      const glm::dvec3 c = ring + 1 == rings ? bottom : point(ring + 1, segment);
      const glm::dvec3 d = ring + 1 == rings ? bottom : point(ring + 1, segment + 1);
      if (ring > 0) add_triangle(scene, a, c, b, material);
      if (ring + 1 < rings) add_triangle(scene, b, c, d, material);
    }
  }
}

}  // namespace rad::test
