#pragma once
// Orthographic item and depth buffers of the elements along a direction, with the hemicube's
// shaders: the sky's parallel passes (sky.h) read their depths. Direct light from punctual lights
// is not counted in pixels here but computed per element by closed form
// (radiosity/solve/light_rays.h); add_parallel_flux remains as the pixel-counting estimator that
// bench_sky compares the sky's depth-map estimator with. Only the front of an element shows its
// id (the back of a surface blocks but shows none), as in the hemicube. The caller owns the
// context and any lock around its use.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/mesh/vertex_clustering.h"
#include "radiosity/solve/light_rays.h"
#include "radiosity/solve/lights.h"
#include "renderer/gl/gl.h"
#include "renderer/gl/gl_turns.h"
#include "renderer/gl/shader_program.h"
#include "renderer/hemicube/item_buffer.h"
#include "renderer/lights/sky.h"

namespace rad::gl {

// Which elements the views draw: every one (the items are then element ids), or, for views of
// their depths alone, those that let no light through or those that do
// (ElementMesh::transmissive): the sky's passes see the panes apart from what is behind them.
enum class DrawnElements { all, opaque, transmissive };

struct LightBufferOptions {
  int parallel_resolution = 1024;  // M: a view along a direction sees the scene in M x M pixels
  DrawnElements drawn = DrawnElements::all;
  // Whether item passes will be asked for (every element drawn): they need each element's item
  // corners (item_buffer.h), which passes of depths alone do without.
  bool items = false;
  // Passes of depths alone also write which way each pixel's surface faces the view
  // (swap_facings(): 1 front, counter-clockwise on screen; 2 back; 0 none).
  bool facing = false;
  // For passes of depths alone: the elements drawn with their vertices merged per cube of this
  // edge (radiosity/mesh/vertex_clustering.h), which on a mesh denser than the pixels draws far
  // fewer triangles for depths that move by about a cube. 0: the elements as they are.
  double cluster_cell = 0.0;
  // Those merged triangles, made beforehand by merged_depth_triangles() (CPU work, which a caller
  // holding a lock around GL work does outside it); null: made by the constructor.
  const ClusteredTriangles* merged = nullptr;
  // Passes of depths alone leave out the triangles of closed solids (ElementMesh::element_solid)
  // that face away from the view, which their fronts hide (radiosity/mesh/closed_solids.h): the
  // eye of a parallel view lies outside every solid. The triangles are kept in 384 bins of
  // direction (radiosity/mesh/vertex_clustering.h's direction_bin) and a pass skips the bins
  // wholly turned away. Off only to compare.
  bool cull_closed_backs = true;
  // Called between the draws of a pass, which then draws its triangles kTrianglesPerDraw at a
  // time, and while the read-back waits for the rasteriser (HemicubeOptions::between_draws has
  // the why). Empty: one draw a pass.
  std::function<void()> between_draws;
  static constexpr std::size_t kTrianglesPerDraw = kTrianglesPerTurn;
};

// An orthographic view along a direction, square, a little wider than the mesh's bounds across
// the beam and as deep as they are along it. Coordinates are relative to LightBuffers::origin().
// Pixel (x, y) of an M x M view covers right . p in centre.x - half + [x, x + 1] 2 half / M, and
// up . p likewise; its depth d in [0, 1] (reversed: 1 nearest the light) is at forward . p =
// depth_low + (1 - d) depth_span.
struct ParallelView {
  glm::dvec3 right{0.0}, up{0.0}, forward{0.0};  // forward: the way the light travels
  glm::dvec2 centre{0.0};
  double half = 0.0;
  double depth_low = 0.0, depth_span = 0.0;
};

// The elements `options` draws, as triangles with their vertices merged per options.cluster_cell
// (radiosity/mesh/vertex_clustering.h, each vertex facing as its elements do), in the mesh's
// coordinates: what a pass of depths alone draws.
ClusteredTriangles merged_depth_triangles(const ElementMesh& mesh,
                                          const LightBufferOptions& options);

// The edge of a pixel of an M x M view along unit `direction` of a mesh whose bounds are
// [low, high] (LightBuffers::render_parallel's view).
double parallel_pixel_size(glm::dvec3 low, glm::dvec3 high, glm::dvec3 direction, int resolution);

class LightBuffers {
 public:
  // Throws InputError when the resolution is outside 16..4096.
  LightBuffers(const ElementMesh& mesh, const LightBufferOptions& options = {});
  ~LightBuffers();
  LightBuffers(const LightBuffers&) = delete;
  LightBuffers& operator=(const LightBuffers&) = delete;

  // For parallel light along unit `direction` with `illuminance`: adds illuminance x the area of
  // the pixels that show the front of element j to flux[j].
  void add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                         std::vector<glm::dvec3>& flux);

  // Renders the elements orthographically along unit `direction` into M x M pixels and reads back
  // their items (items()) or their depths (depths()), row-major from the bottom left. One pass:
  // parallel_passes() counts them. The view depends on the direction and the mesh alone, not on
  // the elements drawn. Items only where the options asked for them (std::logic_error
  // otherwise).
  ParallelView render_parallel(glm::dvec3 direction, bool items, bool depths);
  std::span<const std::uint32_t> items() const { return items_; }
  std::span<const float> depths() const { return depths_; }
  // Hands the last pass's depths (and, with LightBufferOptions::facing, its facings, laid out
  // as items() are) to the caller in exchange for `other`, whose storage the next read-back
  // reuses: a caller can keep one pass's maps while the next is drawn.
  void swap_depths(std::vector<float>& other) { depths_.swap(other); }
  void swap_facings(std::vector<std::uint32_t>& other) { items_.swap(other); }
  glm::dvec3 origin() const { return origin_; }
  int parallel_resolution() const { return options_.parallel_resolution; }
  std::uint64_t parallel_passes() const { return parallel_passes_; }
  // The triangles a pass may draw (fewer than the elements drawn where cluster_cell merged some),
  // and those the last pass did draw (fewer where it left out closed solids' backs).
  std::size_t triangles_drawn() const { return static_cast<std::size_t>(index_count_) / 3; }
  std::size_t last_pass_triangles() const { return last_pass_triangles_; }

 private:
  void clear();
  // Draws every element into the pixels (x, y, size, size) of the atlas.
  void draw(const glm::mat4& clip_from_mesh, int x, int y, int size, bool items = true);
  void read_back(int width, int height, bool with_items, bool with_depth);
  // Sorts the depth passes' triangles (`indices`, three per triangle into `positions`; those of
  // `cullable` may be left out) into the bins below.
  void bin_by_direction(std::vector<std::uint32_t>& indices, std::span<const glm::dvec3> positions,
                        std::span<const std::uint8_t> cullable);
  // Draws the depth passes' triangles that may face a view along `forward`.
  void draw_facing(glm::dvec3 forward);

  const ElementMesh& mesh_;
  LightBufferOptions options_;
  ShaderProgram program_;
  ShaderProgram depth_program_;  // for passes of depths alone (and their facings, if asked)
  GLint depth_view_projection_location_ = -1;
  glm::dvec3 origin_{0.0};
  glm::dvec3 low_{0.0}, high_{0.0};   // the mesh's bounds, relative to origin_
  std::vector<std::uint32_t> items_;  // read back: element id + 1, or 0
  std::vector<float> depths_;
  GLsizei index_count_ = 0;  // of the elements drawn
  // Depth passes leaving out closed solids' backs: the triangles always drawn come first, then
  // each bin of direction's, [first, first + count), its normals in `cone`. Empty otherwise.
  struct DirectionBin {
    std::size_t first = 0, count = 0;
    NormalCone cone;
  };
  std::size_t always_drawn_ = 0;
  std::vector<DirectionBin> bins_;
  glm::dvec3 pass_forward_{0.0};  // the view's of the pass being drawn
  std::size_t last_pass_triangles_ = 0;
  int atlas_width_ = 0, atlas_height_ = 0;
  std::uint64_t parallel_passes_ = 0;

  // The elements drawn, by their welded corners (depth passes); with every element drawn also
  // item_indices_, by their item corners (item_buffer.h), for item passes.
  std::unique_ptr<ItemGeometry> geometry_;
  GLuint item_indices_ = 0;
  std::unique_ptr<ItemBuffer> target_;
  GLint view_projection_location_ = -1;
  GLint horizon_location_ = -1;
};

// The irradiance (program units, radiosity/solve/lights.h) every side receives directly from
// `lights` (by closed form and shadow rays: radiosity/solve/light_rays.h) and, if given, a
// uniform sky of that radiosity: from the patches' rows, computed by `rows`, on a mesh of few
// patches, else by parallel passes (sky.h). GL context current when there is a sky.
std::vector<glm::dvec3> direct_irradiance(const ElementMesh& mesh,
                                          const std::vector<PunctualLight>& lights,
                                          std::optional<glm::dvec3> sky, FormFactorSource& rows,
                                          const LightRayOptions& options = {},
                                          const SkyOptions& sky_options = {});

}  // namespace rad::gl
