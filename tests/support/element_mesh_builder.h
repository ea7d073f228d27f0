#pragma once
// An ElementMesh built by hand, triangle by triangle, for tests that need exact geometry and no
// mesher: one element per triangle, no shared vertices, one material, every element its own
// patch. And a grouped mesh made by the mesher, for tests of element groups.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "tests/support/scene_builder.h"

namespace rad::test {

// Builds an ElementMesh from triangles and gridded parallelograms; vertices are not shared.
class MeshBuilder {
 public:
  std::uint32_t add_triangle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 cross = glm::cross(b - a, c - a);
    const auto first_vertex = static_cast<std::uint32_t>(mesh_.vertex_position.size());
    mesh_.vertex_position.insert(mesh_.vertex_position.end(), {a, b, c});
    mesh_.element_vertices.push_back({first_vertex, first_vertex + 1, first_vertex + 2});
    mesh_.area.push_back(0.5 * glm::length(cross));
    mesh_.normal.push_back(glm::normalize(cross));
    mesh_.centroid.push_back((a + b + c) / 3.0);
    mesh_.reflectance.emplace_back(0.5);
    mesh_.emission.emplace_back(0.0);
    mesh_.element_material.push_back(0);
    mesh_.element_source_triangle.push_back(
        static_cast<std::uint32_t>(mesh_.element_source_triangle.size()));
    return static_cast<std::uint32_t>(mesh_.area.size() - 1);
  }

  // The parallelogram origin + s u + t v, s and t in [0, 1], cut into cells x cells smaller ones of
  // two triangles each; its front is the side u x v points to.
  std::vector<std::uint32_t> add_quad(glm::dvec3 origin, glm::dvec3 u, glm::dvec3 v,
                                      int cells = 1) {
    std::vector<std::uint32_t> ids;
    for (int i = 0; i < cells; ++i) {
      for (int j = 0; j < cells; ++j) {
        const glm::dvec3 a = origin + (double(i) / cells) * u + (double(j) / cells) * v;
        const glm::dvec3 du = u / double(cells), dv = v / double(cells);
        ids.push_back(add_triangle(a, a + du, a + du + dv));
        ids.push_back(add_triangle(a, a + du + dv, a + dv));
      }
    }
    return ids;
  }

  ElementMesh finish() {
    // Every vertex belongs to exactly one element here.
    mesh_.vertex_element_offset.clear();
    mesh_.vertex_elements.clear();
    for (std::uint32_t v = 0; v <= mesh_.vertex_position.size(); ++v) {
      mesh_.vertex_element_offset.push_back(v);
    }
    for (std::uint32_t v = 0; v < mesh_.vertex_position.size(); ++v) {
      mesh_.vertex_elements.push_back(v / 3);
    }
    return mesh_;
  }

 private:
  ElementMesh mesh_;
};

struct RectanglePair {
  ElementMesh mesh;
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> second;
};

// An a x b rectangle on z = 0 facing up, and its copy at z = c facing down.
RectanglePair opposed_rectangles(double a, double b, double c, int cells_first, int cells_second) {
  MeshBuilder builder;
  RectanglePair rectangles;
  rectangles.first =
      builder.add_quad(glm::dvec3(0), glm::dvec3(a, 0, 0), glm::dvec3(0, b, 0), cells_first);
  rectangles.second =
      builder.add_quad(glm::dvec3(0, 0, c), glm::dvec3(0, b, 0), glm::dvec3(a, 0, 0), cells_second);
  rectangles.mesh = builder.finish();
  return rectangles;
}

// The floor [0, width] x [0, edge] facing up and the wall x = 0, [0, edge] x [0, height], facing
// the floor; they share the edge along y.
RectanglePair perpendicular_rectangles(double edge, double width, double height, int cells_floor,
                                       int cells_wall) {
  MeshBuilder builder;
  RectanglePair rectangles;
  rectangles.first =
      builder.add_quad(glm::dvec3(0), glm::dvec3(width, 0, 0), glm::dvec3(0, edge, 0), cells_floor);
  rectangles.second =
      builder.add_quad(glm::dvec3(0), glm::dvec3(0, edge, 0), glm::dvec3(0, 0, height), cells_wall);
  rectangles.mesh = builder.finish();
  return rectangles;
}

// A unit floor (z = 0, facing +z) of cells x cells quads in one double-sided grey material,
// meshed by mesh_scene in elements of 0.1 and patches of 0.2: triangles smaller than an element
// form element groups, each with its backs.
inline ElementMesh grouped_double_sided_floor(int cells = 30) {
  Scene scene;
  const auto sheet = add_material(scene, "sheet", glm::dvec3(0.5));
  scene.materials[sheet].double_sided = true;
  add_grid_quad(scene, glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 0),
                glm::dvec3(0, 1, 0), sheet, cells);
  MeshingOptions meshing;
  meshing.max_edge = 0.1;
  meshing.patch_edge_ratio = 2.0;
  return mesh_scene(scene, meshing);
}

}  // namespace rad::test
