#pragma once
// How an element is made from a piece of a scene triangle: its area, normal, centroid, material
// values and welded vertices. The uniform mesher (element_mesh.cpp) and adaptive refinement
// (adaptive_refinement.cpp) both make their elements here, so the two cannot drift apart.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"

namespace rad {

// A piece of a scene triangle: its corners in the world and in the source triangle's barycentric
// coordinates (weights of corners 1 and 2). The weights are dyadic fractions, exact in doubles,
// which makes the area and texture coordinates they give exact as well.
struct SubTriangle {
  std::array<glm::dvec3, 3> position;
  std::array<glm::dvec2, 3> weight;
};

// The fraction of its source triangle's area a piece covers, exact because the weights are.
double share_of_source(const SubTriangle& piece);

// The piece split at the midpoint of its edge from corner `edge` to the next, as two
// counter-clockwise halves: (a, m, c) and (m, b, c). The midpoint 0.5 * (a + b) is symmetric in a
// and b, so two pieces sharing the edge split it at bit-identical points.
std::array<SubTriangle, 2> split_edge(const SubTriangle& piece, int edge);

// Merges element corners into shared vertices: same position bits, same material and a face normal
// within the crease angle of the first face that made the vertex. An open-addressing table holds
// the first vertex made at each (position, material); later vertices at the same key, across a
// crease, hang off it in a list.
class VertexWelder {
 public:
  VertexWelder(ElementMesh& mesh, double crease_angle_degrees, std::size_t expected_vertices);
  std::uint32_t weld(glm::dvec3 position, std::uint32_t material, const glm::dvec3& normal);

 private:
  static constexpr std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  static std::size_t hash(const glm::dvec3& position, std::uint32_t material);
  std::size_t find_slot(const glm::dvec3& position, std::uint32_t material) const;
  std::uint32_t add_vertex(const glm::dvec3& position, std::uint32_t material,
                           const glm::dvec3& normal);
  void grow();

  ElementMesh& mesh_;
  double smallest_cosine_;
  std::vector<std::uint32_t> slots_;
  std::size_t used_slots_ = 0;
  std::vector<std::uint32_t> material_;
  std::vector<glm::dvec3> first_normal_;
  std::vector<std::uint32_t> next_at_same_key_;
};

// Fills vertex_element_offset and vertex_elements from element_vertices.
void build_vertex_adjacency(ElementMesh& mesh);

// Appends elements to a mesh, one piece at a time, patch by patch (the caller keeps each patch's
// elements contiguous and fills the patch arrays); finish() builds the vertex adjacency.
class ElementAppender {
 public:
  ElementAppender(const Scene& scene, ElementMesh& mesh, double crease_angle_degrees,
                  std::size_t expected_elements);
  void add(std::size_t triangle, const SubTriangle& piece, std::uint32_t patch);
  void finish();

 private:
  const Scene& scene_;
  ElementMesh& mesh_;
  VertexWelder welder_;
};

}  // namespace rad
