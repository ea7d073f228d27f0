#include "radiosity/output/vertex_colors.h"

#include <cassert>

namespace rad {

std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> values) {
  assert(values.size() == mesh.element_count() || values.size() == mesh.side_count());
  const bool backs = mesh.two_sided() && values.size() == mesh.side_count();
  const std::size_t vertices = mesh.vertex_count();
  std::vector<glm::vec3> colors(backs ? 2 * vertices : vertices);
  for (int back = 0; back <= int(backs); ++back) {
    for (std::size_t v = 0; v < vertices; ++v) {
      glm::dvec3 weighted_sum{0.0};
      double total_area = 0.0;
      for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
           ++k) {
        const std::uint32_t element = mesh.vertex_elements[k];
        const std::uint32_t back_side = back ? mesh.side_of(element, true) : ElementMesh::kNoBack;
        const std::uint32_t side = back_side != ElementMesh::kNoBack ? back_side : element;
        weighted_sum += mesh.area[element] * values[side];
        total_area += mesh.area[element];
      }
      colors[back * vertices + v] =
          total_area > 0.0 ? glm::vec3(weighted_sum / total_area) : glm::vec3(0.0f);
    }
  }
  return colors;
}

std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh) {
  std::vector<glm::dvec3> values(mesh.side_count());
  for (std::size_t s = 0; s < values.size(); ++s) {
    const std::uint32_t e = mesh.side_element(s);
    values[s] = mesh.emission[e] + mesh.reflectance[e];
  }
  return values;
}

}  // namespace rad
