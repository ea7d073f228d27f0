// The hemicube through surfaces that let light through (glass, ElementMesh::transmittance).
//
// The opaque pass draws every other element, as in a scene without glass, so each pixel shows
// the nearest opaque surface (or nothing) behind any panes. The panes are then peeled in layers
// (Everitt 2001) in front of it: layer k shows, per pixel, the nearest pane behind layer k - 1.
// A pixel's delta form factor goes to the front of each pane it meets, and then to what lies
// behind, each weighted by the product of the transmittances of the panes before it; what
// reaches nothing reaches the open sky with that weight. The layers stop at the first that
// shows nothing (an occlusion query says so before any read-back), or at kMaxLayers, past which
// panes let light through unseen.

#include <algorithm>

#include "renderer/hemicube/hemicube.h"
#include "renderer/hemicube/item_buffer.h"

namespace rad::gl {

struct Hemicube::Glass {
  // Glass seen through a building (two windows of two faces each) is four layers deep.
  static constexpr int kMaxLayers = 8;

  Glass(const ItemVertices& vertices, int width, int height)
      : program({"hemicube.vert", "hemicube_glass.frag"}),
        geometry(vertices, std::span<const std::uint32_t>()),
        targets{std::make_unique<ItemBuffer>(width, height, "hemicube glass"),
                std::make_unique<ItemBuffer>(width, height, "hemicube glass")} {
    view_projection_location = program.uniform("view_projection");
    horizon_location = program.uniform("horizon");
    first_layer_location = program.uniform("first_layer");
    glCreateQueries(GL_ANY_SAMPLES_PASSED, 1, &any_samples);
  }
  ~Glass() { glDeleteQueries(1, &any_samples); }
  Glass(const Glass&) = delete;
  Glass& operator=(const Glass&) = delete;

  // Where a slot's hemicube looks from (Hemicube::render's).
  struct View {
    glm::dmat3 frame{1.0};
    glm::dvec3 eye{0.0};
    double near = 0.0;
  };

  ShaderProgram program;
  ItemGeometry geometry;
  std::array<std::unique_ptr<ItemBuffer>, 2> targets;  // layer k draws into k % 2
  GLint view_projection_location = -1;
  GLint horizon_location = -1;
  GLint first_layer_location = -1;
  GLuint any_samples = 0;  // whether a layer shows any pane

  // Per slot of the batch: its view, its panes per face (the faces one after another), and
  // where each face's run ends.
  std::vector<View> views;
  std::vector<std::vector<std::uint32_t>> elements;
  std::vector<std::array<std::size_t, 5>> face_ends;
  // The batch's panes, every slot's lists one after another, the slots' starts in it, and their
  // vertex indices (item corners).
  std::vector<std::uint32_t> drawn;
  std::vector<std::size_t> slot_starts;
  std::vector<std::uint32_t> indices;
  // The layers read back, in the opaque atlas's layout; `layers` of them hold the batch's.
  std::array<std::vector<std::uint32_t>, kMaxLayers> items;
  int layers = 0;
  std::vector<glm::dvec3> tint_by_element;  // scratch, all zero between shots
};

void Hemicube::GlassDeleter::operator()(Glass* glass) const {
  delete glass;
}

void Hemicube::make_glass(const ItemVertices& vertices, int atlas_width, int atlas_height) {
  glass_.reset(new Glass(vertices, atlas_width, atlas_height));
  glass_->views.resize(batch_);
  glass_->elements.resize(batch_);
  glass_->face_ends.resize(batch_);
  for (auto& items : glass_->items) items.resize(items_.size());
  glass_->tint_by_element.assign(mesh_.side_count(), glm::dvec3(0.0));
}

void Hemicube::split_glass(int slot, const glm::dmat3& frame, glm::dvec3 eye, double near) {
  glass_->views[slot] = {frame, eye, near};
  std::vector<std::uint32_t>& elements = drawn_elements_[slot];
  std::vector<std::uint32_t>& panes = glass_->elements[slot];
  panes.clear();
  std::size_t kept = 0, first = 0;
  for (int f = 0; f < 5; ++f) {
    for (std::size_t k = first; k < face_ends_[slot][f]; ++k) {
      const std::uint32_t element = elements[k];
      if (mesh_.transmissive(element)) {
        panes.push_back(element);
      } else {
        elements[kept++] = element;
      }
    }
    first = face_ends_[slot][f];
    face_ends_[slot][f] = kept;
    glass_->face_ends[slot][f] = panes.size();
  }
  elements.resize(kept);
}

bool Hemicube::slot_sees_glass(int slot) const {
  return glass_ && glass_->layers > 0 && !glass_->elements[slot].empty();
}

void Hemicube::render_glass_layers(int slots) {
  Glass& glass = *glass_;
  glass.layers = 0;
  glass.drawn.clear();
  glass.slot_starts.clear();
  for (int slot = 0; slot < slots; ++slot) {
    glass.slot_starts.push_back(glass.drawn.size());
    glass.drawn.insert(glass.drawn.end(), glass.elements[slot].begin(), glass.elements[slot].end());
  }
  if (glass.drawn.empty()) return;
  list_item_corners(glass.drawn, glass.indices);
  glNamedBufferData(glass.geometry.index_buffer(), glass.indices.size() * sizeof(std::uint32_t),
                    glass.indices.data(), GL_STREAM_DRAW);

  // The opaque pass may have drawn through a viewport array; the layers draw face by face.
  glass.program.use();
  glBindVertexArray(glass.geometry.vertex_array());
  glBindTextureUnit(0, target_->depth_texture());
  const int column_width = layouts_.front().width();
  const int width = column_width * slots;
  int height = 0;
  for (int slot = 0; slot < slots; ++slot) {
    height = std::max(height, layouts_[slot_level_[slot]].height());
  }
  for (int layer = 0; layer < Glass::kMaxLayers; ++layer) {
    const ItemBuffer& target = *glass.targets[layer % 2];
    target.bind_and_clear();
    glEnable(GL_SCISSOR_TEST);
    glBindTextureUnit(1, glass.targets[(layer + 1) % 2]->depth_texture());
    glUniform1i(glass.first_layer_location, layer == 0);
    glBeginQuery(GL_ANY_SAMPLES_PASSED, glass.any_samples);
    for (int slot = 0; slot < slots; ++slot) {
      const Glass::View& view = glass.views[slot];
      const HemicubeLayout& layout = layouts_[slot_level_[slot]];
      const glm::dvec3 normal = view.frame[2];
      const glm::dvec4 horizon(normal, -glm::dot(normal, view.eye));
      glUniform4f(glass.horizon_location, float(horizon.x), float(horizon.y), float(horizon.z),
                  float(horizon.w));
      const std::size_t start = glass.slot_starts[slot];
      std::size_t first = 0;
      for (int f = 0; f < 5; ++f) {
        const std::size_t triangles = glass.face_ends[slot][f] - first;
        if (triangles == 0) continue;
        const HemicubeFace& face = layout.faces()[f];
        const glm::mat4 clip_from_mesh = face_view_projection(
            view.frame * face.forward, view.frame * face.up, view.eye, view.near);
        glUniformMatrix4fv(glass.view_projection_location, 1, GL_FALSE, &clip_from_mesh[0][0]);
        const auto viewport = layout.viewport(f);
        const int column = slot * column_width;
        glViewport(column + viewport[0], viewport[1], viewport[2], viewport[3]);
        glScissor(column, face.first_row, layout.width(), face.rows);
        glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * triangles), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(3 * (start + first) * sizeof(std::uint32_t)));
        first += triangles;
      }
    }
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    GLuint any = 0;
    glGetQueryObjectuiv(glass.any_samples, GL_QUERY_RESULT, &any);
    if (!any) break;  // no pane in front of the opaque surfaces, or behind the last layer
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, glass.items[layer].data());
    glass.layers = layer + 1;
  }
  glBindTextureUnit(0, 0);
  glBindTextureUnit(1, 0);
  // Back to the opaque pass's program and target, whose items are read back next.
  program_.use();
  glBindVertexArray(geometry_->vertex_array());
  glBindFramebuffer(GL_FRAMEBUFFER, target_->framebuffer());
}

void Hemicube::accumulate_through_glass(int slot, int slots, const HemicubeLayout& layout,
                                        FormFactorRow& row) {
  const Glass& glass = *glass_;
  const std::vector<double>& delta = layout.delta_form_factors();
  const std::size_t width = layout.width();
  const std::size_t column_width = layouts_.front().width();
  const std::size_t stride = column_width * slots;
  std::vector<glm::dvec3>& tint_by_element = glass_->tint_by_element;
  seen_elements_.clear();
  // Each side's factor as seen (its geometric share of the hemisphere) and as weighted.
  auto credit = [&](std::uint32_t element, double factor, const glm::dvec3& weight) {
    if (factor_by_element_[element] == 0.0) seen_elements_.push_back(element);
    factor_by_element_[element] += factor;
    tint_by_element[element] += factor * weight;
  };
  glm::dvec3 open(0.0);
  for (std::size_t y = 0; y < static_cast<std::size_t>(layout.height()); ++y) {
    const std::size_t row_start = y * stride + slot * column_width;
    const std::uint32_t* items = &items_[row_start];
    const double* deltas = &delta[y * width];
    for (std::size_t x = 0; x < width; ++x) {
      if (deltas[x] == 0.0) continue;
      glm::dvec3 weight(1.0);
      for (int layer = 0; layer < glass.layers; ++layer) {
        const std::uint32_t item = glass.items[layer][row_start + x];
        if (item == 0) break;
        // A pane's front receives its diffuse part, and so does the back of a two-sided one
        // (shaders/hemicube_glass.frag sets the opaque pass's back-face bit for a pane's back).
        const std::uint32_t pane = (item & ~kBackFaceBit) - 1;
        const std::uint32_t side = mesh_.side_of(pane, (item & kBackFaceBit) != 0);
        if (side != ElementMesh::kNoBack) credit(side, deltas[x], weight);
        weight *= mesh_.transmittance[pane];
      }
      const std::uint32_t item = items[x];
      if (item == 0) {
        open += deltas[x] * weight;
        continue;
      }
      const std::uint32_t side =
          mesh_.side_of((item & ~kBackFaceBit) - 1, (item & kBackFaceBit) != 0);
      if (side == ElementMesh::kNoBack) {
        row.blocked += deltas[x];
      } else if (weight != glm::dvec3(0.0)) {
        credit(side, deltas[x], weight);
      }
    }
  }
  row.open = open;
  row.receivers.reserve(seen_elements_.size());
  row.factors.reserve(seen_elements_.size());
  row.tint.reserve(seen_elements_.size());
  for (std::uint32_t element : seen_elements_) {
    row.receivers.push_back(element);
    row.factors.push_back(factor_by_element_[element]);
    row.tint.push_back(tint_by_element[element] / factor_by_element_[element]);
    factor_by_element_[element] = 0.0;
    tint_by_element[element] = glm::dvec3(0.0);
  }
}

}  // namespace rad::gl
