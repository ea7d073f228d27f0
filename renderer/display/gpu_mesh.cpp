#include "renderer/display/gpu_mesh.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace rad::gl {
namespace {
constexpr GLuint kPositionAttribute = 0;
constexpr GLuint kColorAttribute = 1;
constexpr GLuint kOneSidedAttribute = 2;
constexpr GLuint kTransmittanceAttribute = 3;
constexpr GLuint kBackColorAttribute = 4;
}  // namespace

GpuMesh::GpuMesh(const ElementMesh& mesh, glm::dvec3 origin, std::span<const Material> materials)
    : origin_(origin), vertex_count_(mesh.vertex_count()), two_sided_(mesh.two_sided()) {
  std::vector<glm::vec3> positions(mesh.vertex_count());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    positions[v] = glm::vec3(mesh.vertex_position[v] - origin);
  }
  static_assert(sizeof(mesh.element_vertices[0]) == 3 * sizeof(GLuint));
  index_count_ = static_cast<GLsizei>(mesh.element_count() * 3);

  glCreateBuffers(1, &positions_);
  glNamedBufferStorage(positions_, positions.size() * sizeof(glm::vec3), positions.data(), 0);
  // The backs' colours follow the fronts' in one buffer where there are any; else the backs
  // read the fronts'.
  const std::size_t color_bytes = positions.size() * sizeof(glm::vec3);
  glCreateBuffers(1, &colors_);
  glNamedBufferStorage(colors_, std::max<std::size_t>(1, (two_sided_ ? 2 : 1) * color_bytes),
                       nullptr, GL_DYNAMIC_STORAGE_BIT);
  glCreateBuffers(1, &indices_);
  glNamedBufferStorage(indices_, index_count_ * sizeof(GLuint), mesh.element_vertices.data(), 0);

  glCreateVertexArrays(1, &vao_);
  glVertexArrayVertexBuffer(vao_, 0, positions_, 0, sizeof(glm::vec3));
  glVertexArrayVertexBuffer(vao_, 1, colors_, 0, sizeof(glm::vec3));
  glVertexArrayVertexBuffer(vao_, kBackColorAttribute, colors_,
                            static_cast<GLintptr>(two_sided_ ? color_bytes : 0), sizeof(glm::vec3));
  glVertexArrayElementBuffer(vao_, indices_);
  for (GLuint attribute : {kPositionAttribute, kColorAttribute, kBackColorAttribute}) {
    glEnableVertexArrayAttrib(vao_, attribute);
    glVertexArrayAttribFormat(vao_, attribute, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao_, attribute, attribute);
  }
  // Without transmissive surfaces the attribute reads the current value, 0: opaque.
  glDisableVertexArrayAttrib(vao_, kTransmittanceAttribute);
  if (!mesh.transmittance.empty()) add_transmittance(mesh);
  if (materials.empty()) {
    glDisableVertexArrayAttrib(vao_, kOneSidedAttribute);  // reads the current value, 0
    return;
  }
  std::vector<float> one_sided(mesh.vertex_count(), 0.0f);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::uint32_t material = mesh.element_material[e];
    const bool culled = material < materials.size() && !materials[material].double_sided;
    for (const std::uint32_t v : mesh.element_vertices[e]) one_sided[v] = culled ? 1.0f : 0.0f;
  }
  glCreateBuffers(1, &one_sided_);
  glNamedBufferStorage(one_sided_, one_sided.size() * sizeof(float), one_sided.data(), 0);
  glVertexArrayVertexBuffer(vao_, kOneSidedAttribute, one_sided_, 0, sizeof(float));
  glEnableVertexArrayAttrib(vao_, kOneSidedAttribute);
  glVertexArrayAttribFormat(vao_, kOneSidedAttribute, 1, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, kOneSidedAttribute, kOneSidedAttribute);
}

void GpuMesh::add_transmittance(const ElementMesh& mesh) {
  // Vertices weld within a material only, so a pane's vertices are its own; where its
  // elements' transmittances differ (a textured base colour), a vertex takes their mean.
  std::vector<glm::vec3> transmittance(mesh.vertex_count(), glm::vec3(0.0f));
  std::vector<std::uint32_t> ordered;
  ordered.reserve(3 * mesh.element_count());
  for (int transmissive = 0; transmissive < 2; ++transmissive) {
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (mesh.transmissive(e) != (transmissive == 1)) continue;
      ordered.insert(ordered.end(), mesh.element_vertices[e].begin(),
                     mesh.element_vertices[e].end());
      if (transmissive == 1) {
        pane_corners_.push_back(mesh.element_vertices[e]);
        pane_centroids_.push_back(glm::vec3(mesh.centroid[e] - origin_));
      }
      transmissive_count_ += transmissive;
    }
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    glm::dvec3 sum(0.0);
    const std::uint32_t first = mesh.vertex_element_offset[v],
                        last = mesh.vertex_element_offset[v + 1];
    for (std::uint32_t k = first; k < last; ++k) sum += mesh.transmittance[mesh.vertex_elements[k]];
    if (last > first) transmittance[v] = glm::vec3(sum / double(last - first));
  }
  glCreateBuffers(1, &transmittance_);
  glNamedBufferStorage(transmittance_, transmittance.size() * sizeof(glm::vec3),
                       transmittance.data(), 0);
  glVertexArrayVertexBuffer(vao_, kTransmittanceAttribute, transmittance_, 0, sizeof(glm::vec3));
  glEnableVertexArrayAttrib(vao_, kTransmittanceAttribute);
  glVertexArrayAttribFormat(vao_, kTransmittanceAttribute, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, kTransmittanceAttribute, kTransmittanceAttribute);
  glCreateBuffers(1, &ordered_indices_);
  glNamedBufferStorage(ordered_indices_, ordered.size() * sizeof(GLuint), ordered.data(),
                       GL_DYNAMIC_STORAGE_BIT);  // the panes' part is sorted per view
  pane_order_.resize(pane_corners_.size());
  for (std::uint32_t k = 0; k < pane_order_.size(); ++k) pane_order_[k] = k;
}

GpuMesh::~GpuMesh() {
  glDeleteVertexArrays(1, &vao_);
  const GLuint buffers[] = {positions_, colors_,        indices_,
                            one_sided_, transmittance_, ordered_indices_};
  glDeleteBuffers(6, buffers);  // a 0 among them is ignored
}

void GpuMesh::set_colors(std::span<const glm::vec3> colors) {
  const bool both = two_sided_ && colors.size() == 2 * vertex_count_;
  if (colors.size() != vertex_count_ && !both) {
    throw std::invalid_argument(
        "GpuMesh::set_colors: one colour per vertex expected (or two, front and back)");
  }
  glNamedBufferSubData(colors_, 0, colors.size_bytes(), colors.data());
  // One colour per vertex on a two-sided mesh: the backs show the fronts'.
  if (two_sided_ && !both) {
    glNamedBufferSubData(colors_, static_cast<GLintptr>(colors.size_bytes()), colors.size_bytes(),
                         colors.data());
  }
}

void GpuMesh::draw() const {
  draw_elements(0, static_cast<std::size_t>(index_count_) / 3);
}

void GpuMesh::draw_elements(std::size_t first, std::size_t count) const {
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * count), GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(3 * first * sizeof(GLuint)));
  glBindVertexArray(0);
}

void GpuMesh::draw_opaque() const {
  draw_opaque_part(0, opaque_count());
}

void GpuMesh::draw_opaque_part(std::size_t first, std::size_t count) const {
  if (has_transmissive()) {
    draw_ordered(first, count);
  } else {
    draw_elements(first, count);
  }
}

void GpuMesh::draw_transmissive(glm::dvec3 eye) const {
  const std::size_t count = static_cast<std::size_t>(index_count_) / 3;
  const std::size_t first = count - transmissive_count_;
  if (sorted_for_ != eye) {
    const glm::vec3 from(eye);
    std::vector<float> distance(pane_centroids_.size());
    for (std::size_t k = 0; k < distance.size(); ++k) {
      const glm::vec3 d = pane_centroids_[k] - from;
      distance[k] = glm::dot(d, d);
    }
    // Stable from the last order: panes at equal distances keep their places between frames.
    std::stable_sort(pane_order_.begin(), pane_order_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return distance[a] > distance[b]; });
    pane_indices_.clear();
    for (const std::uint32_t k : pane_order_) {
      pane_indices_.insert(pane_indices_.end(), pane_corners_[k].begin(), pane_corners_[k].end());
    }
    glNamedBufferSubData(ordered_indices_, static_cast<GLintptr>(3 * first * sizeof(GLuint)),
                         static_cast<GLsizeiptr>(pane_indices_.size() * sizeof(GLuint)),
                         pane_indices_.data());
    sorted_for_ = eye;
  }
  draw_ordered(first, transmissive_count_);
}

void GpuMesh::draw_ordered(std::size_t first, std::size_t count) const {
  glVertexArrayElementBuffer(vao_, ordered_indices_);
  draw_elements(first, count);
  glVertexArrayElementBuffer(vao_, indices_);
}

}  // namespace rad::gl
