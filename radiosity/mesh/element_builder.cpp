#include "radiosity/mesh/element_builder.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "radiosity/scene/texture_mean.h"

namespace rad {

namespace {

// The material's factor times the texture's mean over the element, when it has a texture.
glm::dvec3 textured_value(const Scene& scene, const glm::dvec3& factor, int texture,
                          const std::vector<glm::dvec2>& corner_uv, std::size_t triangle,
                          const SubTriangle& piece) {
  if (texture < 0 || corner_uv.empty() || factor == glm::dvec3(0.0) ||
      scene.textures[texture].texels.empty()) {
    return factor;
  }
  const glm::dvec2* source_uv = &corner_uv[3 * triangle];
  std::array<glm::dvec2, 3> uv;
  for (int k = 0; k < 3; ++k) {
    uv[k] = source_uv[0] + piece.weight[k].x * (source_uv[1] - source_uv[0]) +
            piece.weight[k].y * (source_uv[2] - source_uv[0]);
  }
  return factor * texture_mean(scene.textures[texture], uv);
}

// The mean over a piece of a value interpolated linearly from its triangle's three corners
// (vertex colours, vertex alphas): the mean of the piece's three corner values.
template <typename Value>
Value mean_over_piece(const Value* corner, const SubTriangle& piece) {
  Value sum(0.0);
  for (int k = 0; k < 3; ++k) {
    sum += corner[0] + piece.weight[k].x * (corner[1] - corner[0]) +
           piece.weight[k].y * (corner[2] - corner[0]);
  }
  return sum / 3.0;
}

glm::dvec3 mean_corner_color(const Scene& scene, std::size_t triangle, const SubTriangle& piece) {
  return mean_over_piece(&scene.corner_color[3 * triangle], piece);
}

void reserve_elements(ElementMesh& mesh, std::size_t count) {
  mesh.area.reserve(count);
  mesh.normal.reserve(count);
  mesh.centroid.reserve(count);
  mesh.reflectance.reserve(count);
  mesh.emission.reserve(count);
  mesh.element_vertices.reserve(count);
  mesh.element_material.reserve(count);
  mesh.element_source_triangle.reserve(count);
  mesh.element_weights.reserve(count);
  mesh.element_patch.reserve(count);
}

}  // namespace

void build_vertex_adjacency(ElementMesh& mesh) {
  mesh.vertex_element_offset.assign(mesh.vertex_count() + 1, 0);
  for (const auto& vertices : mesh.element_vertices) {
    for (std::uint32_t v : vertices) ++mesh.vertex_element_offset[v + 1];
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    mesh.vertex_element_offset[v + 1] += mesh.vertex_element_offset[v];
  }
  mesh.vertex_elements.resize(3 * mesh.element_count());
  std::vector<std::uint32_t> filled(mesh.vertex_element_offset.begin(),
                                    mesh.vertex_element_offset.end() - 1);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (std::uint32_t v : mesh.element_vertices[e]) {
      mesh.vertex_elements[filled[v]++] = static_cast<std::uint32_t>(e);
    }
  }
}

double share_of_source(const SubTriangle& piece) {
  const std::array<glm::dvec2, 3>& w = piece.weight;
  return (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[2].x - w[0].x) * (w[1].y - w[0].y);
}

std::array<SubTriangle, 2> split_edge(const SubTriangle& piece, int edge) {
  const int a = edge, b = (edge + 1) % 3, c = (edge + 2) % 3;
  const glm::dvec3 middle = 0.5 * (piece.position[a] + piece.position[b]);
  const glm::dvec2 middle_weight = 0.5 * (piece.weight[a] + piece.weight[b]);
  return {SubTriangle{{piece.position[a], middle, piece.position[c]},
                      {piece.weight[a], middle_weight, piece.weight[c]}},
          SubTriangle{{middle, piece.position[b], piece.position[c]},
                      {middle_weight, piece.weight[b], piece.weight[c]}}};
}

VertexWelder::VertexWelder(ElementMesh& mesh, double crease_angle_degrees,
                           std::size_t expected_vertices)
    : mesh_(mesh), smallest_cosine_(std::cos(glm::radians(crease_angle_degrees)) - 1e-12) {
  mesh_.vertex_position.reserve(expected_vertices);
  material_.reserve(expected_vertices);
  first_normal_.reserve(expected_vertices);
  next_at_same_key_.reserve(expected_vertices);
  slots_.assign(std::bit_ceil(std::max<std::size_t>(2 * expected_vertices, 64)), empty);
}

std::uint32_t VertexWelder::weld(glm::dvec3 position, std::uint32_t material,
                                 const glm::dvec3& normal) {
  position += glm::dvec3(0.0);  // turns -0.0 into +0.0, which is the same place
  std::size_t slot = find_slot(position, material);
  if (slots_[slot] == empty) {
    const std::uint32_t added = add_vertex(position, material, normal);
    slots_[slot] = added;
    if (++used_slots_ * 10 > slots_.size() * 7) grow();
    return added;
  }
  std::uint32_t vertex = slots_[slot];
  for (;;) {
    if (glm::dot(first_normal_[vertex], normal) >= smallest_cosine_) return vertex;
    if (next_at_same_key_[vertex] == empty) break;
    vertex = next_at_same_key_[vertex];
  }
  const std::uint32_t added = add_vertex(position, material, normal);
  next_at_same_key_[vertex] = added;
  return added;
}

std::size_t VertexWelder::hash(const glm::dvec3& position, std::uint32_t material) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull * (material + 1ull);
  for (int k = 0; k < 3; ++k) {
    h ^= std::bit_cast<std::uint64_t>(position[k]);
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  return static_cast<std::size_t>(h);
}

std::size_t VertexWelder::find_slot(const glm::dvec3& position, std::uint32_t material) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t slot = hash(position, material) & mask;
  while (slots_[slot] != empty &&
         (mesh_.vertex_position[slots_[slot]] != position || material_[slots_[slot]] != material)) {
    slot = (slot + 1) & mask;
  }
  return slot;
}

std::uint32_t VertexWelder::add_vertex(const glm::dvec3& position, std::uint32_t material,
                                       const glm::dvec3& normal) {
  mesh_.vertex_position.push_back(position);
  material_.push_back(material);
  first_normal_.push_back(normal);
  next_at_same_key_.push_back(empty);
  return static_cast<std::uint32_t>(mesh_.vertex_position.size() - 1);
}

void VertexWelder::grow() {
  std::vector<std::uint32_t> old_slots(2 * slots_.size(), empty);
  old_slots.swap(slots_);
  for (std::uint32_t vertex : old_slots) {
    if (vertex != empty) {
      slots_[find_slot(mesh_.vertex_position[vertex], material_[vertex])] = vertex;
    }
  }
}

// A connected mesh has about one vertex per two elements; the rest covers triangle borders.
ElementAppender::ElementAppender(const Scene& scene, ElementMesh& mesh, double crease_angle_degrees,
                                 std::size_t expected_elements)
    : scene_(scene),
      mesh_(mesh),
      welder_(mesh, crease_angle_degrees, expected_elements / 2 + 2 * scene.triangle_count() + 16) {
  mesh_.crease_angle_degrees = crease_angle_degrees;
  reserve_elements(mesh, expected_elements);
}

void ElementAppender::add(std::size_t triangle, const SubTriangle& piece, std::uint32_t patch) {
  const glm::dvec3* corner = &scene_.corner_position[3 * triangle];
  const glm::dvec3 cross = glm::cross(corner[1] - corner[0], corner[2] - corner[0]);
  const glm::dvec3 normal = glm::normalize(cross);
  const std::uint32_t material_index = scene_.triangle_material[triangle];
  const Material& material = scene_.materials[material_index];
  // The area comes from the exact weights, so the pieces sum to the triangle even where rounded
  // corner positions (far from the origin) would not.
  mesh_.area.push_back(0.5 * glm::length(cross) * share_of_source(piece));
  mesh_.normal.push_back(normal);
  mesh_.centroid.push_back((piece.position[0] + piece.position[1] + piece.position[2]) / 3.0);
  glm::dvec3 reflectance = textured_value(scene_, material.base_color, material.base_color_texture,
                                          scene_.corner_base_color_uv, triangle, piece);
  if (!scene_.corner_color.empty()) reflectance *= mean_corner_color(scene_, triangle, piece);
  if (material.transmissive()) {
    // The first element that passes light: every one before it passes none.
    mesh_.transmittance.resize(mesh_.area.size() - 1, glm::dvec3(0.0));
    double covered =
        textured_value(scene_, glm::dvec3(material.coverage), material.coverage_texture,
                       scene_.corner_base_color_uv, triangle, piece)
            .x;
    if (material.corner_coverage)
      covered *= mean_over_piece(&scene_.corner_alpha[3 * triangle], piece);
    const double t =
        textured_value(scene_, glm::dvec3(material.transmission), material.transmission_texture,
                       scene_.corner_transmission_uv, triangle, piece)
            .x;
    mesh_.transmittance.push_back((1.0 - covered) + covered * t * reflectance);
    reflectance *= covered * (1.0 - t);
  } else if (!mesh_.transmittance.empty()) {
    mesh_.transmittance.push_back(glm::dvec3(0.0));
  }
  mesh_.reflectance.push_back(reflectance);
  mesh_.emission.push_back(textured_value(scene_, material.emission, material.emissive_texture,
                                          scene_.corner_emissive_uv, triangle, piece));
  std::array<std::uint32_t, 3> vertices;
  for (int k = 0; k < 3; ++k) vertices[k] = welder_.weld(piece.position[k], material_index, normal);
  mesh_.element_vertices.push_back(vertices);
  mesh_.element_material.push_back(material_index);
  mesh_.element_source_triangle.push_back(static_cast<std::uint32_t>(triangle));
  mesh_.element_weights.push_back(piece.weight);
  mesh_.element_patch.push_back(patch);
}

void ElementAppender::finish() {
  build_vertex_adjacency(mesh_);
}

}  // namespace rad
