#include "radiosity/output/vertex_colors.h"

#include <cassert>

namespace rad {

std::vector<glm::vec3> element_to_vertex_colors(const ElementMesh& mesh,
                                                std::span<const glm::dvec3> element_values) {
  assert(element_values.size() == mesh.element_count());
  std::vector<glm::vec3> colors(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    glm::dvec3 weighted_sum{0.0};
    double total_area = 0.0;
    for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
         ++k) {
      const std::uint32_t element = mesh.vertex_elements[k];
      weighted_sum += mesh.area[element] * element_values[element];
      total_area += mesh.area[element];
    }
    colors[v] = total_area > 0.0 ? glm::vec3(weighted_sum / total_area) : glm::vec3(0.0f);
  }
  return colors;
}

std::vector<glm::dvec3> emission_plus_reflectance(const ElementMesh& mesh) {
  std::vector<glm::dvec3> values(mesh.element_count());
  for (std::size_t e = 0; e < values.size(); ++e)
    values[e] = mesh.emission[e] + mesh.reflectance[e];
  return values;
}

}  // namespace rad
