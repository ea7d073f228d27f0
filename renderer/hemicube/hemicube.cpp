#include "renderer/hemicube/hemicube.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/closed_solids.h"
#include "renderer/gl/gl_context.h"
#include "renderer/gl/gl_turns.h"

namespace rad::gl {

namespace {

// The shooter's frame as columns t, b, n: n its normal, t and b spanning its plane, turned by
// `angle` about n.
glm::dmat3 shooter_frame(glm::dvec3 normal, double angle) {
  // Any tangent works; pick the axis least aligned with the normal for a well-conditioned cross.
  const glm::dvec3 axis = std::abs(normal.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 t0 = glm::normalize(glm::cross(axis, normal));
  const glm::dvec3 b0 = glm::cross(normal, t0);
  const glm::dvec3 t = std::cos(angle) * t0 + std::sin(angle) * b0;
  return glm::dmat3(t, glm::cross(normal, t), normal);
}

}  // namespace

// Clip from origin-relative positions for a face looking along `forward` with `up`: a 90-degree
// frustum, reversed Z (depth = near / distance, so float depth is precise at every range) and
// no far plane.
glm::mat4 face_view_projection(glm::dvec3 forward, glm::dvec3 up, glm::dvec3 eye, double near) {
  const glm::dvec3 right = glm::cross(forward, up);
  glm::dmat4 view(1.0);
  for (int column = 0; column < 3; ++column) {
    view[column][0] = right[column];
    view[column][1] = up[column];
    view[column][2] = -forward[column];
  }
  view[3] = glm::dvec4(-glm::dot(right, eye), -glm::dot(up, eye), glm::dot(forward, eye), 1.0);
  glm::dmat4 projection(0.0);
  projection[0][0] = 1.0;
  projection[1][1] = 1.0;
  projection[3][2] = near;  // clip z = near
  projection[2][3] = -1.0;  // clip w = -view z = distance along forward
  return glm::mat4(projection * view);
}

namespace {

// The driver keeps every queued hemicube's binned triangles until the read-back; in a large
// scene a batch would hold hundreds of megabytes for little gain (the triangles, not the fixed
// costs, dominate there).
std::size_t batch_size(int requested, std::size_t element_count) {
  constexpr std::size_t kTrianglesInFlight = 200000;
  const std::size_t affordable =
      std::max<std::size_t>(1, kTrianglesInFlight / std::max<std::size_t>(1, element_count));
  return std::min<std::size_t>(static_cast<std::size_t>(std::clamp(requested, 1, 16)), affordable);
}

int checked_resolution(int resolution) {
  if (resolution < 16 || resolution > 1024) {
    throw InputError("hemicube resolution " + std::to_string(resolution) +
                     " is outside 16..1024; use --hemicube 128");
  }
  return resolution;
}

// N, then with adaptive resolution N/2 and N/4 while they stay at or above the smallest.
std::vector<HemicubeLayout> make_layouts(const HemicubeOptions& options) {
  std::vector<HemicubeLayout> layouts;
  layouts.emplace_back(checked_resolution(options.resolution));
  if (!options.adaptive_resolution) return layouts;
  for (int divisor : {2, 4}) {
    const int resolution = options.resolution / divisor;
    if (resolution < HemicubeOptions::kSmallestAdaptiveResolution) break;
    layouts.emplace_back(resolution);
  }
  return layouts;
}

}  // namespace

struct Hemicube::PhaseClock {
  using Clock = std::chrono::steady_clock;
  explicit PhaseClock(bool measuring) : on(measuring), last(Clock::now()) {}
  // Adds the time since the last lap to `phase`.
  void lap(double& phase) {
    if (!on) return;
    const Clock::time_point now = Clock::now();
    phase += std::chrono::duration<double>(now - last).count();
    last = now;
  }
  bool on;
  Clock::time_point last;
};

Hemicube::Hemicube(const ElementMesh& mesh, const HemicubeOptions& options)
    : Hemicube(mesh, options, nullptr) {}

Hemicube::Hemicube(const ElementMesh& mesh, const HemicubeOptions& options,
                   std::unique_ptr<Bvh> hierarchy)
    : mesh_(mesh),
      options_(options),
      layouts_(make_layouts(options)),
      batch_(batch_size(options.batch, mesh.element_count())),
      program_(options.single_draw ? ShaderProgram({"hemicube_layered.vert",
                                                    "hemicube_layered.geom", "hemicube.frag"})
                                   : ShaderProgram({"hemicube.vert", "hemicube.frag"})),
      random_(options.seed) {
  const std::size_t count = mesh.element_count();
  glm::dvec3 low(INFINITY), high(-INFINITY);
  for (const glm::dvec3& p : mesh.vertex_position) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  origin_ = mesh.vertex_count() ? 0.5 * (low + high) : glm::dvec3(0.0);

  vertex_positions_.resize(mesh.vertex_count());
  for (std::size_t v = 0; v < vertex_positions_.size(); ++v) {
    vertex_positions_[v] = glm::vec3(mesh.vertex_position[v] - origin_);
  }
  vertex_outside_.resize(mesh.vertex_count());
  const double diagonal = mesh.vertex_count() ? glm::length(high - low) : 0.0;
  if (options.hierarchical_culling) {
    hierarchy_ = hierarchy ? std::move(hierarchy) : culling_hierarchy(mesh);
    vertex_stamp_.assign(mesh.vertex_count(), 0);
    for (auto& bits : face_bits_) bits.assign((count + 63) / 64, 0);
    box_margin_ = 1e-5 * diagonal;
  }
  if (options.cull_closed_backs && !mesh.element_solid.empty()) {
    eye_in_solid_.assign(mesh.shooter_count(), -1);
    solid_ray_reach_ = ray_reach(mesh);
    if (!hierarchy_) solid_rays_ = culling_hierarchy(mesh);
    back_planes_.assign(count, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (std::uint32_t e = 0; e < count; ++e) {
      if (!mesh.in_solid(e)) continue;
      const glm::dvec3 n = mesh.normal[e];
      back_planes_[e] = glm::vec4(glm::vec3(n), float(-glm::dot(n, mesh.corner(e, 0) - origin_)));
    }
    // Far above the float rounding of the planes and of the eye (a few 2^-24 of the scene's
    // size): an element seen nearly edge on is drawn.
    back_margin_ = static_cast<float>(kBackMargin * diagonal);
    if (hierarchy_) make_normal_cones();
  }
  precision_.below = {options.half_resolution_below, options.quarter_resolution_below};
  for (std::size_t k = 0; k < precision_.levels.size(); ++k) {
    precision_.levels[k] = layouts_[std::min(k, layouts_.size() - 1)].resolution();
  }
  slot_level_.assign(batch_, 0);
  drawn_elements_.resize(batch_);
  face_ends_.resize(batch_);
  for (auto& elements : drawn_elements_) elements.reserve(count);
  slot_views_.resize(batch_);
  drawn_indices_.resize(batch_);
  for (auto& indices : drawn_indices_) indices.reserve(3 * count);
  if (options.single_draw) face_masks_lists_.resize(batch_);
  factor_by_element_.assign(mesh.side_count(), 0.0);
  const HemicubeLayout& layout = layouts_.front();
  const int atlas_width = layout.width() * static_cast<int>(batch_);
  items_.resize(static_cast<std::size_t>(atlas_width) * layout.height());

  ItemVertices vertices = item_vertices(vertex_positions_, mesh.element_vertices);
  geometry_ = std::make_unique<ItemGeometry>(vertices, std::span<const std::uint32_t>());
  target_ = std::make_unique<ItemBuffer>(atlas_width, layout.height(), "hemicube");
  view_projection_location_ =
      program_.uniform(options.single_draw ? "face_view_projection" : "view_projection");
  horizon_location_ = program_.uniform("horizon");
  if (options.single_draw) {
    glCreateBuffers(1, &face_masks_);
    face_mask_scratch_.assign(count, 0);
  }
  if (!mesh.transmittance.empty()) make_glass(vertices, atlas_width, layout.height());
  item_corners_ = std::move(vertices.corners);
}

Hemicube::~Hemicube() {
  if (face_masks_ != 0) glDeleteBuffers(1, &face_masks_);
}

std::size_t Hemicube::level(double importance) const {
  return std::min(precision_.level(importance), layouts_.size() - 1);
}

FormFactorTraits Hemicube::traits() const {
  FormFactorTraits traits;
  traits.name = "hemicube";
  traits.preferred_batch = batch_;
  const double side = 2.0 / options_.resolution;
  traits.pixel_factor = side * side / std::numbers::pi;
  traits.precision = precision_;
  return traits;
}

void Hemicube::do_compute_rows(std::span<const std::uint32_t> shooters,
                               std::span<FormFactorRow> rows, std::span<const double> importance) {
  if (shooters.size() > batch_) {
    throw std::invalid_argument("Hemicube::compute_rows: more shooters than the batch holds");
  }
  const int slots = static_cast<int>(shooters.size());
  if (slots == 0) return;
  // Every slot's column is N wide; a coarser hemicube fills the lower left of its own, and only
  // the rows the tallest one needs are read back.
  const int width = layouts_.front().width() * slots;
  int height = 0;
  for (int slot = 0; slot < slots; ++slot) {
    slot_level_[slot] = importance.empty() ? 0 : level(importance[slot]);
    height = std::max(height, layouts_[slot_level_[slot]].height());
  }

  PhaseClock clock(options_.measure_phases);
  for (int slot = 0; slot < slots; ++slot) prepare(shooters[slot], slot);
  clock.lap(phases_.cull);
  run_gl(options_.gl_section, [&] { draw_and_read_back(slots, width, height, clock); });

  for (int slot = 0; slot < slots; ++slot) {
    rows[slot].clear();
    if (slot_sees_glass(slot)) {
      accumulate_through_glass(slot, slots, layouts_[slot_level_[slot]], rows[slot]);
    } else {
      accumulate(slot, slots, layouts_[slot_level_[slot]], rows[slot]);
    }
    ++rows_computed_;
  }
  clock.lap(phases_.accumulate);
}

void Hemicube::draw_and_read_back(int slots, int width, int height, PhaseClock& clock) {
  target_->bind_and_clear();
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_CLIP_DISTANCE0);
  glEnable(GL_SCISSOR_TEST);
  program_.use();
  glBindVertexArray(geometry_->vertex_array());

  for (int slot = 0; slot < slots; ++slot) {
    if (slot > 0 && options_.between_draws) options_.between_draws();
    render_culled(layouts_[slot_level_[slot]], slot);
    // Start rasterising this hemicube while the next one is submitted.
    glFlush();
  }
  clock.lap(phases_.submit);
  if (glass_) render_glass_layers(slots);
  if (clock.on) {
    glFinish();
    clock.lap(phases_.raster);
  }

  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CLIP_DISTANCE0);
  glDepthFunc(GL_LESS);
  glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);

  finish_in_turns(options_.between_draws);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, items_.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  clock.lap(phases_.read_back);
}

void Hemicube::prepare(std::uint32_t shooter, int slot) {
  // The shooter is a patch (the elements' own in a single-level mesh), or a two-sided patch's
  // back: the same hemicube turned over, its eye a hair behind the patch.
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const glm::dvec3 normal = mesh_.shooter_normal(shooter);
  const double angle = options_.random_rotation ? std::uniform_real_distribution<double>(
                                                      0.0, 2.0 * std::numbers::pi)(random_)
                                                : 0.0;
  SlotView& view = slot_views_[slot];
  view.frame = shooter_frame(normal, angle);

  // The eye sits a hair above the shooter so that coplanar neighbours fall below its horizon
  // (no self-shadowing), and the near plane is closer than any neighbour sharing an edge. Both
  // scale with the shooter's own size, which keeps them right from millimetres to kilometres.
  view.near = kNearFraction * std::sqrt(mesh_.patch_area[patch]);
  view.eye = mesh_.patch_centroid[patch] - origin_ + normal * (0.5 * view.near);

  culling_backs_ = false;
  if (!eye_in_solid_.empty()) {
    std::int8_t& inside = eye_in_solid_[shooter];
    if (inside < 0) {
      const Bvh& rays = hierarchy_ ? *hierarchy_ : *solid_rays_;
      // An eye inside a solid sees its backs; one nearer a solid's front than the near plane
      // would see past the part that plane cuts away, into the solid.
      const glm::dvec3 eye = view.eye + origin_;
      inside = inside_closed_solid(rays, mesh_, eye, solid_ray_reach_) ||
                       near_closed_solid(rays, mesh_, eye, normal, kNearReach * view.near, patch)
                   ? 1
                   : 0;
    }
    culling_backs_ = inside == 0;
  }
  cull(view.frame, view.eye, slot);
  if (glass_) split_glass(slot, view.frame, view.eye, view.near);
  if (options_.single_draw) merge_faces(slot);
  list_item_corners(drawn_elements_[slot], drawn_indices_[slot]);
}

void Hemicube::render_culled(const HemicubeLayout& layout, int slot) {
  const SlotView& view = slot_views_[slot];
  const glm::dmat3& frame = view.frame;
  const glm::dvec3 eye = view.eye;
  const double near = view.near;
  const glm::dvec3 normal = frame[2];
  const std::vector<std::uint32_t>& indices = drawn_indices_[slot];
  glNamedBufferData(geometry_->index_buffer(), indices.size() * sizeof(std::uint32_t),
                    indices.data(), GL_STREAM_DRAW);

  const glm::dvec4 horizon(normal, -glm::dot(normal, eye));
  glUniform4f(horizon_location_, float(horizon.x), float(horizon.y), float(horizon.z),
              float(horizon.w));
  const int column = slot * layouts_.front().width();
  if (options_.single_draw) {
    std::array<glm::mat4, 5> clip_from_mesh;
    for (int f = 0; f < 5; ++f) {
      const HemicubeFace& face = layout.faces()[f];
      clip_from_mesh[f] = face_view_projection(frame * face.forward, frame * face.up, eye, near);
      const auto viewport = layout.viewport(f);
      glViewportIndexedf(f, float(column + viewport[0]), float(viewport[1]), float(viewport[2]),
                         float(viewport[3]));
      glScissorIndexed(f, column, face.first_row, layout.width(), face.rows);
    }
    glUniformMatrix4fv(view_projection_location_, 5, GL_FALSE, &clip_from_mesh[0][0][0]);
    const std::vector<std::uint32_t>& masks = face_masks_lists_[slot];
    glNamedBufferData(face_masks_, masks.size() * sizeof(std::uint32_t), masks.data(),
                      GL_STREAM_DRAW);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, face_masks_);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
    return;
  }
  std::size_t first_triangle = 0;
  for (int f = 0; f < 5; ++f) {
    const std::size_t triangles = face_ends_[slot][f] - first_triangle;
    if (triangles == 0) continue;
    if (first_triangle > 0 && options_.between_draws) options_.between_draws();
    const HemicubeFace& face = layout.faces()[f];
    const glm::mat4 clip_from_mesh =
        face_view_projection(frame * face.forward, frame * face.up, eye, near);
    glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, &clip_from_mesh[0][0]);
    const auto viewport = layout.viewport(f);
    glViewport(column + viewport[0], viewport[1], viewport[2], viewport[3]);
    glScissor(column, face.first_row, layout.width(), face.rows);
    // With a caller between the draws, a face of many triangles is drawn in parts.
    draw_triangles_in_turns(first_triangle, triangles, options_.triangles_per_draw,
                            options_.between_draws);
    first_triangle += triangles;
  }
}

void Hemicube::accumulate(int slot, int slots, const HemicubeLayout& layout, FormFactorRow& row) {
  const std::vector<double>& delta = layout.delta_form_factors();
  const std::size_t width = layout.width();
  const std::size_t column_width = layouts_.front().width();
  const std::size_t stride = column_width * slots;
  seen_elements_.clear();
  for (std::size_t y = 0; y < static_cast<std::size_t>(layout.height()); ++y) {
    const std::uint32_t* items = &items_[y * stride + slot * column_width];
    const double* deltas = &delta[y * width];
    for (std::size_t x = 0; x < width; ++x) {
      const std::uint32_t item = items[x];
      if (item == 0 || deltas[x] == 0.0) continue;
      // The side seen: the element's front, or the back of a two-sided one (element_mesh.h).
      const std::uint32_t side =
          mesh_.side_of((item & ~kBackFaceBit) - 1, (item & kBackFaceBit) != 0);
      if (side == ElementMesh::kNoBack) {
        row.blocked += deltas[x];
        continue;
      }
      if (factor_by_element_[side] == 0.0) seen_elements_.push_back(side);
      factor_by_element_[side] += deltas[x];
    }
  }
  row.receivers.reserve(seen_elements_.size());
  row.factors.reserve(seen_elements_.size());
  for (std::uint32_t element : seen_elements_) {
    row.receivers.push_back(element);
    row.factors.push_back(factor_by_element_[element]);
    factor_by_element_[element] = 0.0;
  }
}

}  // namespace rad::gl
