#pragma once
// A uniform sky by parallel passes: its cost grows with the scene's triangles like one
// directional light's, K times, and not with the number of elements that receive it.
//
// An element e sees a sky of radiosity S (radiance S / pi) with irradiance
//   H_e = S / pi x integral over its hemisphere of V(w) cos(theta) dw,
// V(w) = what of each channel gets through between e and the sky in direction w: 1 where nothing
// is in the way, 0 behind a wall, the product of the panes' transmittances behind glass. K
// directions w_k spread over the sphere (a spherical Fibonacci set, turned by a seeded random
// rotation so that its rows do not line up with an axis-aligned scene) each render one
// orthographic depth map of the scene along -w_k, with every opaque triangle drawn (the backs of
// surfaces block as fronts do); each element then samples the map at a few points of its own.
// The map keeps which way each pixel's surface faces: where a point's pixel centre lies off its
// element, a surface there facing as the element does hides the point only when it is more than
// 0.15 pixel in front of it (less would take a curved or creased surface for its own shadow),
// one facing the other way as soon as it is in front at all. On a mesh denser than the pixels the
// maps draw the elements with their vertices merged per pixel-sized cube
// (radiosity/mesh/vertex_clustering.h), so that a pass costs what the pixels cost rather than what
// the triangles do. Where the mesh has glass (ElementMesh::transmissive) a second map of the panes
// alone shows whether a pane lies between a point and the sky; only there a ray through the BVH
// multiplies the panes it crosses, so a scene without glass renders and casts exactly what it did.
// The ratio estimator
//   H_e = S x sum_k V_k cos+(theta_k) / sum_k cos+(theta_k)
// gives an unoccluded element exactly S whatever K (V_k is exactly 1 there), and the quadrature's
// error only where something blocks part of the sky.
//
// On a single-level mesh of few patches the hemicube rows of the patches themselves give the sky
// instead (radiosity/solve/lights.h's add_sky_irradiance): the solve then reuses those rows, so
// where every patch shoots anyway that sky costs nearly nothing (BENCHMARKS.md has the
// threshold's measurements). A row is its patch's centre's view, so where a patch holds several
// elements they would all get that one point's sky: blotches a patch wide on a curved surface,
// and a patch's elements in a shadow's edge all lit alike. Those meshes take the passes.
//
// The context must be current; the caller owns any lock around its use.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/coincident_faces.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl_turns.h"

namespace rad::gl {

class LightBuffers;
struct LightBufferOptions;

struct SkyOptions {
  // K, over the whole sphere (about half of them above any one element). The default from the
  // measurements in BENCHMARKS.md ("The sky by parallel passes").
  int directions = 256;
  int resolution = 1024;  // M: each direction's depth map is M x M pixels over the scene
  // The maps draw the elements with their vertices merged per cube of this many pixels (the
  // smallest pixel of the K views; LightBufferOptions::cluster_cell): on a mesh denser than the
  // pixels, far fewer triangles. 0: the elements as they are. The default from the measurements
  // in BENCHMARKS.md ("The sky's maps of dense meshes").
  double cluster_pixels = 1.0;
  // The maps leave out the backs of closed solids turned away from the sky
  // (LightBufferOptions::cull_closed_backs); off only to compare.
  bool cull_closed_backs = true;
  // Points per element: 1 (its centroid) or 3 (a degree-2 rule's, for the element's mean).
  int samples = 3;
  std::uint64_t seed = 1;  // turns the directions' pattern (the same seed, the same sky)
  // Up to this many patches, each one element, the sky comes from the patches' hemicube rows
  // (sky_from_rows)...
  std::size_t row_patches = 2048;
  // ...while they draw at most this many triangles in all (patches x elements): a hemicube costs
  // what its triangles cost, and every row comes before the first shot, so on a dense scene the
  // rows would hold back the first picture for minutes (a 250k-triangle atrium's 1,498 rows
  // took 190 s, its K passes 15 s; BENCHMARKS.md, "Where a hemicube's time goes").
  std::size_t row_triangles = std::size_t{1} << 25;
  // Called between the draws of a pass (LightBufferOptions::between_draws).
  std::function<void()> between_draws;
  // SkyPasses makes its GL buffers through it (renderer/gl/gl_turns.h); the rest of its set-up
  // (with glass, a BVH for the rays through the panes) runs outside it.
  GlSection gl_section;
};

// Whether the sky on `mesh` comes from its patches' rows rather than from parallel passes: only
// where each patch is one element, whose row is then that element's own view.
inline bool sky_from_rows(const ElementMesh& mesh, const SkyOptions& options = {}) {
  return mesh.single_level() && mesh.shooter_count() <= options.row_patches &&
         mesh.shooter_count() * mesh.element_count() <= options.row_triangles;
}

// `count` unit directions, a spherical Fibonacci set turned by a random rotation from `seed`.
std::vector<glm::dvec3> sky_directions(int count, std::uint64_t seed);

// Per side (element_mesh.h) and channel, the fraction of its cosine-weighted hemisphere that sees
// the sky: in [0, 1], exactly 1 where nothing is in the way, 0 for a sealed face
// (coincident_faces.h), tinted where the sky is seen through glass; a face lying over another
// shares the overlap's sky with it. A sky of radiosity S gives irradiance S times it. Renders
// options.directions passes (of two maps each where the mesh has glass), and adds them to
// `passes` if given. Throws InputError for options out of range.
std::vector<glm::dvec3> sky_fractions(const ElementMesh& mesh, const SkyOptions& options = {},
                                      std::uint64_t* passes = nullptr);

// sky_fractions' passes a few at a time, for a caller that does other work between them (the
// viewer, which starts from a coarser sky of fewer directions and refines it while it solves).
// Once every pass is done, fractions() is exactly sky_fractions()'s.
class SkyPasses {
 public:
  // Throws InputError for options out of range. Its GL buffers are made through
  // options.gl_section; the caller drops them, with the passes, under its own lock.
  SkyPasses(const ElementMesh& mesh, const SkyOptions& options = {});
  ~SkyPasses();
  SkyPasses(const SkyPasses&) = delete;
  SkyPasses& operator=(const SkyPasses&) = delete;

  int total() const { return static_cast<int>(directions_.size()); }
  // Passes drawn and sampled.
  int done() const { return static_cast<int>(sampled_); }
  bool complete() const { return sampled_ == directions_.size(); }
  // Renders and samples the next `passes` directions (fewer where fewer are left); the GL
  // buffers go with the last. Each pass's sampling runs on another thread while the next pass
  // is drawn, the passes sampled in order, one at a time: the same sums, to the bit, as
  // draw_next() and sample_drawn() in turn.
  void render(int passes);
  // One pass of render() in its two halves, for a caller that holds a lock around GL work
  // alone (the viewer's worker): draw_next() renders the next direction's maps and reads them
  // back (GL; nothing where every pass is drawn), sample_drawn() adds their samples (no GL:
  // a quarter of a pass's time on a million triangles). Each drawn pass is sampled before the
  // next one is drawn (draw_next() throws std::logic_error otherwise).
  void draw_next();
  void sample_drawn();
  // The sky_fractions() estimate from the passes done so far (all 0 before the first).
  std::vector<glm::dvec3> fractions();
  // The triangles one pass draws, its maps together (SkyOptions::cluster_pixels).
  std::size_t triangles_per_pass() const { return triangles_per_pass_; }

 private:
  // One direction's maps, read back (sky.cpp).
  struct Maps;
  // The constructor's buffers, and with glass the panes' ray structures.
  void make_buffers(const ElementMesh& mesh, LightBufferOptions buffer_options, bool glass);
  // Renders the next direction's maps into `maps` and reads them back (draw_next()'s GL).
  void draw_into(Maps& maps);
  // Adds every side's samples of the maps to seen_ and weight_.
  void sample(const Maps& maps);
  // What of each channel reaches `point` of element e from the sky along -w, through the panes.
  glm::dvec3 through_panes(glm::dvec3 point, glm::dvec3 w, std::uint32_t e) const;

  const ElementMesh& mesh_;
  SkyOptions options_;
  std::vector<glm::dvec3> directions_;
  std::size_t drawn_ = 0, sampled_ = 0;
  std::unique_ptr<Maps> drawn_maps_;       // those drawn and not yet sampled
  std::unique_ptr<Maps> spare_maps_;       // render()'s second set, drawn while one is sampled
  std::unique_ptr<LightBuffers> buffers_;  // the opaque elements (all of them without glass)
  glm::dvec3 origin_{0.0};                 // the maps' (buffers_->origin())
  std::size_t triangles_per_pass_ = 0;
  std::unique_ptr<LightBuffers> panes_;          // the transmissive ones; none without glass
  std::unique_ptr<Bvh> bvh_;                     // for the rays through panes, where there is glass
  double reach_ = 0.0;                           // and their length, past the mesh's bounds
  std::vector<glm::dvec3> pane_filter_;          // what they pass per element: 1 where opaque
  std::unique_ptr<CoincidentFaces> coincident_;  // found at the first fractions()
  std::vector<glm::dvec3> seen_;                 // per side: sum of V cos+
  std::vector<double> weight_;                   // and sum of cos+
};

// Adds sky x fractions[s] to every side's irradiance: what sky_fractions() gives a sky of
// radiosity `sky`, which a caller can keep and light again at any radiosity without a pass.
void add_sky_fractions(glm::dvec3 sky, std::span<const glm::dvec3> fractions,
                       std::vector<glm::dvec3>& irradiance);

// The irradiance (program units) a uniform sky of radiosity `sky` gives every side.
std::vector<glm::dvec3> sky_irradiance(const ElementMesh& mesh, glm::dvec3 sky,
                                       const SkyOptions& options = {});

}  // namespace rad::gl
