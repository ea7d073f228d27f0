#pragma once
// Form factors by the GPU hemicube (Cohen & Greenberg 1985): the elements are rendered with a
// z-buffer into the five faces of a hemicube on the shooter, as an item buffer of element ids,
// and each pixel adds its delta form factor to the element side it shows (a two-sided element's
// back where it shows its back; element_mesh.h).
//
// Data flows one way: construct once per mesh (GL context current), then compute_rows() per
// batch of shots. All GL objects are private; the solver sees only FormFactorSource. The caller
// owns the context and any lock around its use (the viewer's: app/worker/driver_lock.h).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/form_factors/hemicube_layout.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl.h"
#include "renderer/gl/gl_turns.h"
#include "renderer/gl/shader_program.h"
#include "renderer/hemicube/item_buffer.h"

namespace rad::gl {

struct HemicubeOptions {
  int resolution = 128;  // N: the top face is N x N pixels, each side face N x N/2
  // Turn the hemicube about the normal by a random angle each shot, so the aliasing of small
  // receivers does not line up from one shot to the next.
  bool random_rotation = false;
  std::uint64_t seed = 1;
  // Hemicubes rendered side by side before one read-back: the set-up of one overlaps the
  // rasterising of another, and the read-back and state changes are paid once (the measured
  // gain is in BENCHMARKS.md, "Hemicubes per second").
  int batch = 4;
  // Cull through a bounding volume hierarchy of the elements, which drops whole subtrees behind
  // the shooter or outside a face at once and tests single triangles only where a face's edge
  // passes, instead of testing every triangle against every face. The rows are the same bit for
  // bit; off only to compare.
  bool hierarchical_culling = true;
  // Leave out the backs of closed solids (ElementMesh::element_solid) that face away from the
  // eye, which their fronts hide from any eye outside them: on a dense closed model half of its
  // triangles. A shooter whose eye lies inside a solid draws them all. The rows are the same but
  // where a silhouette's pixel showed a back by rounding; off only to compare.
  bool cull_closed_backs = true;
  // Per-shot resolution: a shot carrying little light (importance, FormFactorSource) renders a
  // coarser hemicube, N/2 below `half_resolution_below` and N/4 below
  // `quarter_resolution_below`, never below kSmallestAdaptiveResolution (nor above N). The
  // thresholds come from the error-against-time bench (BENCHMARKS.md, "Per-shot hemicube
  // resolution").
  bool adaptive_resolution = false;
  double half_resolution_below = 3e-3;
  double quarter_resolution_below = 3e-4;
  // Render each hemicube in one draw, its five faces through a viewport array (a geometry shader
  // sends each triangle to the faces the CPU's culling found it may touch), instead of one draw
  // per face. The rows are the same bit for bit. For GPUs, where draw calls and the idle time
  // between them cost; llvmpipe pays per triangle and pixel, and its geometry shaders are slow.
  bool single_draw = false;
  // Time each phase of a batch (phase_seconds()), waiting for the rasteriser before the
  // read-back to tell them apart: for the benchmarks, which compare a hemicube with the bare
  // rasterising of its triangles. Off, nothing waits.
  bool measure_phases = false;
  // Called between the draws of a batch (a face, or a shot with single_draw), none of whose GL
  // state another context can touch: a caller that serialises GL work across threads may let
  // another thread draw there (the viewer's driver lock), so that it never waits for a whole
  // hemicube. A face's triangles are then drawn `triangles_per_draw` at a time, and the wait for
  // the rasteriser before the read-back calls it too (renderer/gl/gl_turns.h). Empty:
  // nothing is called, and each face is one draw.
  std::function<void()> between_draws;
  std::size_t triangles_per_draw = kTrianglesPerTurn;
  // Runs each batch's GL work: its draws, their wait and the read-back (gl_turns.h). The
  // culling before it and the accumulation after it touch no GL and run outside it, so that a
  // caller's lock around GL work is not held while the processor culls (milliseconds a shot on
  // a large scene). Empty: at once.
  GlSection gl_section;
  static constexpr int kSmallestAdaptiveResolution = 32;
};

// Where a hemicube's time goes (HemicubeOptions::measure_phases), wall-clock seconds summed over
// the batches. `submit` is the draw calls (a software driver shades and bins the vertices
// there), `raster` the wait for the pixels after them; the two are the bare rasterising.
struct HemicubePhaseSeconds {
  double cull = 0.0;        // choosing each face's triangles, and their index list
  double submit = 0.0;      // uploading the indices and issuing the draws
  double raster = 0.0;      // until every pixel is written
  double read_back = 0.0;   // the item buffer to the processor
  double accumulate = 0.0;  // the delta form factors summed into rows
  double total() const { return cull + submit + raster + read_back + accumulate; }
};

// Clip from mesh-relative positions for a 90-degree square view from `eye` along `forward`
// with `up` (image x along forward x up): reversed Z, depth = near / distance along forward, no
// far plane. The hemicube's faces use it.
glm::mat4 face_view_projection(glm::dvec3 forward, glm::dvec3 up, glm::dvec3 eye, double near);

class Hemicube final : public FormFactorSource {
 public:
  // Throws InputError when the resolution is outside 16..1024.
  Hemicube(const ElementMesh& mesh, const HemicubeOptions& options);
  // With its culling hierarchy built before (culling_hierarchy(mesh), no GL): a caller that
  // holds a lock around GL work need not hold it while the hierarchy is built, a tenth of a
  // second on a large scene. Null builds it here, as does the constructor above.
  Hemicube(const ElementMesh& mesh, const HemicubeOptions& options, std::unique_ptr<Bvh> hierarchy);
  static std::unique_ptr<Bvh> culling_hierarchy(const ElementMesh& mesh) {
    return std::make_unique<Bvh>(mesh, kCullingLeafSize);
  }
  ~Hemicube() override;
  Hemicube(const Hemicube&) = delete;
  Hemicube& operator=(const Hemicube&) = delete;

  // The precision of a row is the resolution its shot renders at; the pixel factor is a
  // top-face pixel's, of side 2/N at unit distance: (2/N)^2 / pi.
  FormFactorTraits traits() const override;
  // Hemicubes rendered so far.
  std::uint64_t rows_computed() const { return rows_computed_; }

  // The full resolution's.
  const HemicubeLayout& layout() const { return layouts_.front(); }
  // Triangles drawn in the last shot, summed over the five faces, after culling.
  std::size_t last_drawn_triangles() const { return drawn_triangles_; }
  // Processor time spent culling, summed over all shots.
  double cull_seconds() const { return cull_seconds_; }
  // All zero unless options.measure_phases.
  const HemicubePhaseSeconds& phase_seconds() const { return phases_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  // Which of layouts_ a shot of this importance uses.
  std::size_t level(double importance) const;
  // Leaves of the culling hierarchy: a node costs some 20 box-plane tests, an element in a leaf
  // that a face's edge crosses three vertex outcodes, one in a leaf wholly inside a face a bit
  // set; the size that balances them was measured (BENCHMARKS.md, "Culling through the element
  // hierarchy").
  static constexpr std::uint32_t kCullingLeafSize = 32;
  // Fill the slot's draw lists (hemicube_culling.cpp); `frame` has the shooter's t, b and n as
  // its columns.
  void cull(const glm::dmat3& frame, glm::dvec3 eye, int slot);
  void cull_every_element(const glm::dmat3& frame, glm::dvec3 eye, int slot);
  void cull_hierarchy(const glm::dmat3& frame, glm::dvec3 eye, int slot);
  // Whether the shot being culled leaves out `element` as a closed solid's back turned away from
  // `eye` (relative to origin_; HemicubeOptions::cull_closed_backs).
  bool hidden_back(std::uint32_t element, glm::vec3 eye) const {
    if (!culling_backs_) return false;
    const glm::vec4& plane = back_planes_[element];
    return plane.x * eye.x + plane.y * eye.y + plane.z * eye.z + plane.w < -back_margin_;
  }
  // Laps of the phases into phases_, when measured.
  struct PhaseClock;
  // The view of a slot's shot: the shooter's frame (t, b, n as columns), the eye relative to
  // origin_, and the near plane.
  struct SlotView {
    glm::dmat3 frame{1.0};
    glm::dvec3 eye{0.0};
    double near = 0.0;
  };
  // Chooses the slot's view for `shooter` and what each face draws: no GL.
  void prepare(std::uint32_t shooter, int slot);
  // The batch's GL work: every slot's hemicube drawn, then read back into items_.
  void draw_and_read_back(int slots, int width, int height, PhaseClock& clock);
  // Draws the prepared slot into atlas column `slot`.
  void render_culled(const HemicubeLayout& layout, int slot);
  // single_draw: the slot's per-face lists become one list in element order, each element with
  // the faces it goes to (face_masks_lists_[slot]).
  void merge_faces(int slot);
  // The item corners of `elements`, one after another: the indices that draw them.
  void list_item_corners(std::span<const std::uint32_t> elements,
                         std::vector<std::uint32_t>& indices) const;
  void accumulate(int slot, int slots, const HemicubeLayout& layout, FormFactorRow& row);

  // Surfaces that let light through (hemicube_glass.cpp). The opaque pass draws the rest, so
  // that each pixel knows what lies behind the panes; the panes are peeled in layers in front of
  // it, and a pixel's delta form factor goes to each pane it meets and to what lies behind,
  // weighted by the transmittances on the way. Null without such surfaces: nothing changes.
  struct Glass;
  struct GlassDeleter {
    void operator()(Glass* glass) const;
  };
  std::unique_ptr<Glass, GlassDeleter> glass_;
  void make_glass(const ItemVertices& vertices, int atlas_width, int atlas_height);
  // After cull(): moves the slot's transmissive elements from its draw lists to the glass's,
  // and keeps the slot's view for the layers.
  void split_glass(int slot, const glm::dmat3& frame, glm::dvec3 eye, double near);
  // After the opaque pass: renders and reads back the glass layers of the batch.
  void render_glass_layers(int slots);
  // True when the slot drew panes: accumulate_through_glass() gives its row then.
  bool slot_sees_glass(int slot) const;
  void accumulate_through_glass(int slot, int slots, const HemicubeLayout& layout,
                                FormFactorRow& row);

  const ElementMesh& mesh_;
  HemicubeOptions options_;
  // The resolutions shots may use, finest (N) first; each slot's column of the atlas is N wide.
  std::vector<HemicubeLayout> layouts_;
  RowPrecision precision_;  // the resolution of layouts_ each importance gets (traits())
  std::vector<std::size_t> slot_level_;  // per slot of the batch being rendered
  std::size_t batch_;
  ShaderProgram program_;
  glm::dvec3 origin_;
  // The near plane (and twice the eye's lift off the shooter) as a fraction of the shooter's
  // size: well inside any neighbour, far above float round-off.
  static constexpr double kNearFraction = 1e-3;
  // The eye counts as behind a closed solid's element where it lies this fraction of the
  // scene's size behind its plane.
  static constexpr double kBackMargin = 1e-6;
  // What the near plane cuts away lies within sqrt(3) near distances of the eye (a face's near
  // rectangle's corners); a closed solid's element within this many draws the backs.
  static constexpr double kNearReach = 1.8;

  std::vector<glm::vec3> vertex_positions_;    // welded, relative to origin_
  std::vector<std::uint32_t> vertex_outside_;  // per vertex: the frustum planes it is outside
  // Hierarchical culling: the elements' hierarchy; per vertex, the shot whose outcode
  // vertex_outside_ holds (only the vertices of triangles near a face's edge get one); per
  // face, a bit per element drawn, so that each face lists its elements in index order.
  std::unique_ptr<Bvh> hierarchy_;
  std::vector<std::uint32_t> vertex_stamp_;
  std::uint32_t stamp_ = 0;
  std::array<std::vector<std::uint64_t>, 5> face_bits_;
  // Boxes are tested in double, single triangles in float as before: a box counts as outside a
  // plane only by this much more (a sliver of the scene's size, far above float round-off), so
  // that it never drops a triangle the per-triangle test would draw.
  double box_margin_ = 0.0;
  double cull_seconds_ = 0.0;
  HemicubePhaseSeconds phases_;
  // Closed solids' backs: whether the shot being culled leaves them out, and per shooter whether
  // its eye lies inside a solid (-1 until asked), found by rays through hierarchy_ or, with
  // hierarchical culling off, solid_rays_, as long as solid_ray_reach_.
  bool culling_backs_ = false;
  std::vector<std::int8_t> eye_in_solid_;
  std::unique_ptr<Bvh> solid_rays_;
  double solid_ray_reach_ = 0.0;
  // Per element, its plane relative to origin_ (n, -n . corner): an eye e with
  // dot(n, e) + w < -back_margin_ is behind it. (0, 0, 0, 1) for an element of no solid, which
  // never is. Empty without solids.
  std::vector<glm::vec4> back_planes_;
  float back_margin_ = 0.0f;
  // Per node of hierarchy_ whose elements are all closed solids', the cone of their normals, so
  // that a subtree wholly turned away from the eye is dropped at once (turned_away()); no cone
  // (NormalCone's default) elsewhere. Empty without solids.
  std::vector<NormalCone> normal_cones_;
  void make_normal_cones();
  // Whether every element under hierarchy_'s `node`, in the box [low, high], turns its back to
  // `eye` (in mesh coordinates) by more than hidden_back()'s margin.
  bool turned_away(std::uint32_t node, glm::dvec3 low, glm::dvec3 high, glm::dvec3 eye) const;
  // Per slot of the batch: the elements drawn into each face, the faces one after another, and
  // where each face's run ends.
  std::vector<std::vector<std::uint32_t>> drawn_elements_;
  std::vector<std::array<std::size_t, 5>> face_ends_;
  // Per element: its corners in geometry_, its own vertex (which carries its item) last.
  std::vector<std::array<std::uint32_t, 3>> item_corners_;
  std::vector<SlotView> slot_views_;                       // per slot
  std::vector<std::vector<std::uint32_t>> drawn_indices_;  // per slot: its item corners
  std::size_t drawn_triangles_ = 0;
  std::vector<std::uint32_t> items_;          // the read-back atlas (shaders/hemicube.frag)
  std::vector<double> factor_by_element_;     // scratch, per side, all zero between shots
  std::vector<std::uint32_t> seen_elements_;  // the sides seen
  std::mt19937_64 random_;
  std::uint64_t rows_computed_ = 0;

  // Each shot re-specifies the geometry's index buffer, so a batch's earlier draws keep theirs.
  std::unique_ptr<ItemGeometry> geometry_;
  std::unique_ptr<ItemBuffer> target_;  // the batch's hemicubes side by side
  GLint view_projection_location_ = -1;
  GLint horizon_location_ = -1;
  GLuint face_masks_ = 0;  // single_draw: the shader's per-triangle faces
  // single_draw, per slot: one mask per drawn element.
  std::vector<std::vector<std::uint32_t>> face_masks_lists_;
  std::vector<std::uint8_t> face_mask_scratch_;  // per element, zero between shots
};

}  // namespace rad::gl
