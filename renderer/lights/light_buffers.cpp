#include "renderer/lights/light_buffers.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/box.h"
#include "radiosity/mesh/vertex_clustering.h"
#include "renderer/gl/gl_context.h"
#include "renderer/gl/gl_turns.h"

namespace rad::gl {

namespace {

int checked_resolution(int resolution, const char* what) {
  if (resolution < 16 || resolution > 4096) {
    throw InputError(std::string(what) + " resolution " + std::to_string(resolution) +
                     " is outside 16..4096");
  }
  return resolution;
}

// A unit vector perpendicular to unit `v`, turned away from the axes.
glm::dvec3 perpendicular(glm::dvec3 v) {
  const glm::dvec3 axis = std::abs(v.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 first = glm::normalize(glm::cross(axis, v));
  const double angle = 0.4;
  return std::cos(angle) * first + std::sin(angle) * glm::cross(v, first);
}

// The square view along unit `direction` of the bounds [low, high] (ParallelView's doc).
ParallelView view_along(glm::dvec3 low_bound, glm::dvec3 high_bound, glm::dvec3 direction) {
  ParallelView view;
  view.forward = glm::normalize(direction);
  view.up = perpendicular(view.forward);
  view.right = glm::cross(view.forward, view.up);
  // The bounds' extent across the beam and along it, in the light's frame.
  glm::dvec3 low(INFINITY), high(-INFINITY);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 p((corner & 1) ? high_bound.x : low_bound.x,
                       (corner & 2) ? high_bound.y : low_bound.y,
                       (corner & 4) ? high_bound.z : low_bound.z);
    const glm::dvec3 q(glm::dot(view.right, p), glm::dot(view.up, p), glm::dot(view.forward, p));
    low = glm::min(low, q);
    high = glm::max(high, q);
  }
  const glm::dvec3 size = high - low;
  // A square view a little wider than the scene, so that nothing lies on its edge.
  const double margin = 1e-3 * std::max({size.x, size.y, size.z, 1e-30});
  view.half = 0.5 * std::max(size.x, size.y) + margin;
  view.centre = 0.5 * glm::dvec2(low.x + high.x, low.y + high.y);
  view.depth_low = low.z - margin;
  view.depth_span = size.z + 2 * margin;
  return view;
}

bool is_drawn(const ElementMesh& mesh, DrawnElements drawn, std::size_t e) {
  return drawn == DrawnElements::all ||
         mesh.transmissive(e) == (drawn == DrawnElements::transmissive);
}

std::vector<std::uint32_t> drawn_elements(const ElementMesh& mesh, DrawnElements drawn) {
  std::vector<std::uint32_t> elements;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (is_drawn(mesh, drawn, e)) elements.push_back(e);
  }
  return elements;
}

// A bin is left out of a view only where every normal in it lies this far (radians) past edge
// on, turned away: a triangle seen nearly edge on is drawn.
constexpr double kEdgeOnMargin = 0.02;

// The corners of `elements`, three per element, into the mesh's welded vertices.
std::vector<std::uint32_t> corners_of(const ElementMesh& mesh,
                                      std::span<const std::uint32_t> elements) {
  std::vector<std::uint32_t> indices;
  indices.reserve(3 * elements.size());
  for (const std::uint32_t e : elements) {
    const auto& corners = mesh.element_vertices[e];
    indices.insert(indices.end(), corners.begin(), corners.end());
  }
  return indices;
}

}  // namespace

ClusteredTriangles merged_depth_triangles(const ElementMesh& mesh,
                                          const LightBufferOptions& options) {
  const std::vector<std::uint32_t> drawn = drawn_elements(mesh, options.drawn);
  // Each vertex faces as the drawn elements around it do, by area.
  std::vector<glm::dvec3> normals(mesh.vertex_count(), glm::dvec3(0.0));
  for (const std::uint32_t e : drawn) {
    for (const std::uint32_t v : mesh.element_vertices[e]) {
      normals[v] += mesh.area[e] * mesh.normal[e];
    }
  }
  ClusteredTriangles merged = cluster_vertices(mesh.vertex_position, corners_of(mesh, drawn),
                                               options.cluster_cell, normals);
  // Their sources as elements, not as indices into the drawn ones.
  for (std::uint32_t& source : merged.source) source = drawn[source];
  return merged;
}

double parallel_pixel_size(glm::dvec3 low, glm::dvec3 high, glm::dvec3 direction, int resolution) {
  return 2.0 * view_along(low, high, direction).half / resolution;
}

LightBuffers::LightBuffers(const ElementMesh& mesh, const LightBufferOptions& options)
    : mesh_(mesh),
      options_(options),
      program_({"hemicube.vert", "hemicube.frag"}),
      depth_program_({"depth.vert", options.facing ? "depth_facing.frag" : "depth.frag"}) {
  const int parallel = checked_resolution(options.parallel_resolution, "parallel view");
  Box bounds;
  for (const glm::dvec3& p : mesh.vertex_position) bounds.grow(p);
  origin_ = mesh.vertex_count() ? 0.5 * (bounds.low + bounds.high) : glm::dvec3(0.0);
  low_ = mesh.vertex_count() ? bounds.low - origin_ : glm::dvec3(0.0);
  high_ = mesh.vertex_count() ? bounds.high - origin_ : glm::dvec3(0.0);

  std::vector<glm::vec3> welded(mesh.vertex_count());
  for (std::size_t v = 0; v < welded.size(); ++v) {
    welded[v] = glm::vec3(mesh.vertex_position[v] - origin_);
  }
  if (options.items && options.drawn != DrawnElements::all) {
    throw std::logic_error(
        "light buffers: items are element ids only where every element is drawn");
  }
  // Passes of depths alone draw the welded corners (fewer vertices to shade); item passes the
  // corners that end with each element's own vertex.
  ItemVertices vertices;
  if (options.items) {
    vertices = item_vertices(welded, mesh.element_vertices);
  } else {
    vertices.items.assign(welded.size(), 0);
    vertices.positions = std::move(welded);
  }
  std::vector<std::uint32_t> indices;
  // Depth passes may leave out closed solids' backs: which of their triangles may go.
  const bool cull_backs =
      !options.items && options.cull_closed_backs && !mesh.element_solid.empty();
  std::vector<std::uint8_t> cullable;
  if (!options.items && options.cluster_cell > 0.0) {
    ClusteredTriangles made;
    if (!options.merged) made = merged_depth_triangles(mesh, options);
    const ClusteredTriangles& merged = options.merged ? *options.merged : made;
    vertices.positions.resize(merged.positions.size());
    for (std::size_t v = 0; v < merged.positions.size(); ++v) {
      vertices.positions[v] = glm::vec3(merged.positions[v] - origin_);
    }
    vertices.items.assign(merged.positions.size(), 0);
    indices = merged.indices;
    if (cull_backs) {
      // A merged triangle that stands for faces of both windings (a thin solid's two sides)
      // must be drawn from both.
      cullable.resize(merged.source.size());
      for (std::size_t t = 0; t < cullable.size(); ++t) {
        cullable[t] = merged.one_winding[t] && mesh.in_solid(merged.source[t]);
      }
      bin_by_direction(indices, merged.positions, cullable);
    }
  } else {
    const std::vector<std::uint32_t> drawn = drawn_elements(mesh, options.drawn);
    indices = corners_of(mesh, drawn);
    if (cull_backs) {
      for (const std::uint32_t e : drawn) cullable.push_back(mesh.in_solid(e));
      bin_by_direction(indices, mesh.vertex_position, cullable);
    }
  }
  index_count_ = static_cast<GLsizei>(indices.size());
  geometry_ = std::make_unique<ItemGeometry>(vertices, indices);
  if (options.items) {
    indices.clear();
    for (const auto& corners : vertices.corners) {
      indices.insert(indices.end(), corners.begin(), corners.end());
    }
    glCreateBuffers(1, &item_indices_);
    glNamedBufferStorage(item_indices_, std::max<std::size_t>(1, indices.size()) * sizeof(GLuint),
                         indices.data(), 0);
  }

  atlas_width_ = parallel;
  atlas_height_ = parallel;
  target_ = std::make_unique<ItemBuffer>(atlas_width_, atlas_height_, "light buffers");
  view_projection_location_ = program_.uniform("view_projection");
  horizon_location_ = program_.uniform("horizon");
  depth_view_projection_location_ = depth_program_.uniform("view_projection");
}

void LightBuffers::bin_by_direction(std::vector<std::uint32_t>& indices,
                                    std::span<const glm::dvec3> positions,
                                    std::span<const std::uint8_t> cullable) {
  // direction_bin's at 8 bands: 384 bins about 10 degrees across, so that few near edge on stay.
  constexpr int kBands = 8;
  constexpr int kBins = 6 * kBands * kBands;
  const std::size_t triangles = indices.size() / 3;
  std::vector<glm::dvec3> normal(triangles, glm::dvec3(0.0));
  std::vector<int> bin(triangles, -1);  // -1: always drawn
  for (std::size_t t = 0; t < triangles; ++t) {
    if (!cullable[t]) continue;
    const glm::dvec3 a = positions[indices[3 * t]], b = positions[indices[3 * t + 1]],
                     c = positions[indices[3 * t + 2]];
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double length = glm::length(n);
    if (!(length > 0.0) || !std::isfinite(length)) continue;
    normal[t] = n / length;
    bin[t] = direction_bin(normal[t], kBands);
  }
  // The triangles always drawn first, then bin by bin, each in its input order.
  std::vector<std::size_t> start(kBins + 2, 0);
  for (std::size_t t = 0; t < triangles; ++t) ++start[bin[t] + 2];
  for (int k = 1; k < kBins + 2; ++k) start[k] += start[k - 1];
  std::vector<std::uint32_t> order(triangles);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::uint32_t t = 0; t < triangles; ++t) order[next[bin[t] + 1]++] = t;
  std::vector<std::uint32_t> sorted(indices.size());
  for (std::size_t at = 0; at < triangles; ++at) {
    std::copy_n(indices.begin() + 3 * order[at], 3, sorted.begin() + 3 * at);
  }
  indices.swap(sorted);
  always_drawn_ = start[1];
  bins_.assign(kBins, DirectionBin{});
  for (int k = 0; k < kBins; ++k) {
    DirectionBin& b = bins_[k];
    b.first = start[k + 1];
    b.count = start[k + 2] - start[k + 1];
    b.cone = normal_cone(b.count, [&](std::size_t i) { return normal[order[b.first + i]]; });
  }
}

void LightBuffers::draw_facing(glm::dvec3 forward) {
  // A triangle faces a parallel view where its normal points against the view's forward; a bin
  // whose every normal points along it by more than the margin is wholly turned away.
  const std::size_t count = static_cast<std::size_t>(index_count_) / 3;
  std::size_t first = 0, end = bins_.empty() ? count : always_drawn_;
  last_pass_triangles_ = 0;
  const auto flush = [&] {
    if (end > first) {
      draw_triangles_in_turns(first, end - first, LightBufferOptions::kTrianglesPerDraw,
                              options_.between_draws);
      last_pass_triangles_ += end - first;
    }
  };
  for (const DirectionBin& bin : bins_) {
    if (bin.count == 0) continue;
    if (bin.cone.within_quarter_turn_of(forward, kEdgeOnMargin)) continue;  // turned away
    if (bin.first != end) {  // not adjacent to the run so far
      flush();
      first = bin.first;
    }
    end = bin.first + bin.count;
  }
  flush();
}

LightBuffers::~LightBuffers() {
  if (item_indices_ != 0) glDeleteBuffers(1, &item_indices_);
}

void LightBuffers::clear() {
  target_->bind_and_clear();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void LightBuffers::draw(const glm::mat4& clip_from_mesh, int x, int y, int size, bool items) {
  // State set and restored inside each pass.
  glBindFramebuffer(GL_FRAMEBUFFER, target_->framebuffer());
  // A pass for its depths alone draws with depth_program_, whose fragment shader writes nothing
  // (or the facing); colour writes are off then too, so the items attachment is left as
  // cleared, not undefined.
  if (!items && !options_.facing) glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);  // reversed Z: larger is nearer
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_SCISSOR_TEST);
  glViewport(x, y, size, size);
  glScissor(x, y, size, size);
  if (items) {
    program_.use();
    glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, &clip_from_mesh[0][0]);
    glUniform4f(horizon_location_, 0.0f, 0.0f, 0.0f, 1.0f);  // clips nothing (and is off)
  } else {
    depth_program_.use();
    glUniformMatrix4fv(depth_view_projection_location_, 1, GL_FALSE, &clip_from_mesh[0][0]);
  }
  const GLuint vertex_array = geometry_->vertex_array();
  glVertexArrayElementBuffer(vertex_array, items ? item_indices_ : geometry_->index_buffer());
  glBindVertexArray(vertex_array);
  if (items) {
    draw_triangles_in_turns(0, static_cast<std::size_t>(index_count_) / 3,
                            LightBufferOptions::kTrianglesPerDraw, options_.between_draws);
    last_pass_triangles_ = static_cast<std::size_t>(index_count_) / 3;
  } else {
    draw_facing(pass_forward_);
  }
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthFunc(GL_LESS);
  glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void LightBuffers::read_back(int width, int height, bool with_items, bool with_depth) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  finish_in_turns(options_.between_draws);
  glBindFramebuffer(GL_FRAMEBUFFER, target_->framebuffer());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  if (with_items) {
    items_.resize(pixels);
    glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, items_.data());
  }
  if (with_depth) {
    depths_.resize(pixels);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depths_.data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

ParallelView LightBuffers::render_parallel(glm::dvec3 direction, bool items, bool depths) {
  if (items && !options_.items) {
    throw std::logic_error("light buffers: item passes were not asked for (LightBufferOptions)");
  }
  const int m = options_.parallel_resolution;
  const ParallelView view = view_along(low_, high_, direction);
  // Rows: x = (right . p - centre) / half, y likewise along up; depth from 1 at the light's
  // side of the bounds to 0 at the far side (reversed Z); w = 1.
  glm::dmat4 clip_from_mesh(0.0);
  for (int c = 0; c < 3; ++c) {
    clip_from_mesh[c][0] = view.right[c] / view.half;
    clip_from_mesh[c][1] = view.up[c] / view.half;
    clip_from_mesh[c][2] = -view.forward[c] / view.depth_span;
  }
  clip_from_mesh[3] = glm::dvec4(-view.centre.x / view.half, -view.centre.y / view.half,
                                 1.0 + view.depth_low / view.depth_span, 1.0);
  clear();
  pass_forward_ = view.forward;
  draw(glm::mat4(clip_from_mesh), 0, 0, m, items);
  read_back(m, m, items || (depths && options_.facing), depths);
  ++parallel_passes_;
  return view;
}

void LightBuffers::add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                                     std::vector<glm::dvec3>& flux) {
  const ParallelView view = render_parallel(direction, true, false);
  const double pixel_side = 2.0 * view.half / options_.parallel_resolution;
  const glm::dvec3 per_pixel = illuminance * (pixel_side * pixel_side);
  for (const std::uint32_t item : items_) {
    if (item != 0 && (item & kBackFaceBit) == 0) flux[item - 1] += per_pixel;
  }
}

std::vector<glm::dvec3> direct_irradiance(const ElementMesh& mesh,
                                          const std::vector<PunctualLight>& lights,
                                          std::optional<glm::dvec3> sky, FormFactorSource& rows,
                                          const LightRayOptions& options,
                                          const SkyOptions& sky_options) {
  std::vector<glm::dvec3> irradiance(mesh.side_count(), glm::dvec3(0.0));
  if (!lights.empty()) {
    LightRays rays(mesh, options);
    irradiance = light_irradiance(mesh, lights, rays);
  }
  if (!sky || *sky == glm::dvec3(0.0)) return irradiance;
  if (sky_from_rows(mesh, sky_options)) {
    add_sky_irradiance(mesh, *sky, rows, irradiance);
  } else {
    add_sky_fractions(*sky, sky_fractions(mesh, sky_options), irradiance);
  }
  return irradiance;
}

}  // namespace rad::gl
