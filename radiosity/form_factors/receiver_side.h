#pragma once
// Form factors computed at the receiver (Wallace, Elmquist & Haines 1989). A hemicube measures
// F(i -> j) from the shooter's centre a pixel at a time, and a shot gives receiver j
// rho_j S_i F_ij A_i / A_j: a receiver a few pixels wide that gets a pixel too many or too few,
// or one pixel of light through a gap at a block's base, is that much too bright or too dark.
// Over all the shots that reach it, its error is its column's, sum_i A_i F_ij / A_j - 1 (2% on a
// closed furnace at N = 64), however exactly each row sums. ReceiverSideFormFactors wraps a
// source (the hemicube with its exact near field) and gives receivers A_j F(j -> i) / A_i
// instead, F(j -> i) integrated at j over the shooter's polygon: what j sees of the shooter,
// whatever the shooter's pixels made of it.
//
// - Rows of strong shots (importance at least `rays_from`: the emitters' first shots, which set
//   the direct light) are made afresh over every element that faces the shooter, seen by the
//   inner source or not: the point factor from each of the receiver's 7 Gauss points (the exact
//   area-to-area factor for near receivers), weighted by the part of the shadow rays from that
//   point to points of the shooter that arrive. A probe first (rays from the receiver's corners
//   and centre to four points of the shooter) spares the rest where nothing is in the way.
// - With `weak_rows`, the other rows keep the inner source's receivers and its visibility where
//   it is sure of it (seen nearly whole, or large enough for its measure of the part seen to
//   hold), shadow rays deciding for small receivers seen in part; the factor itself comes from
//   the receiver's centre. Receivers the source missed between its pixels are found again among
//   the neighbours of those it saw. Near a single triangle, receivers keep the near field's exact
//   value, reciprocal already; near a gathered patch, whose near field takes its far elements in
//   clusters, they integrate its pieces themselves. A closed furnace is then within 0.25% on
//   every element at N = 64 to 256, one patch per element or gathered; on the Cornell box it
//   costs 3x the solve for no gain in the 99th percentile, so it is off by default.
// - A receiver integrates a gathered patch's pieces near it area to area, and the others by the
//   point rule over their outline, the edges no two pieces share (polygon_form_factor.h's
//   contour_term): a patch of 128 small triangles costs 32 edges, not 384.
//
// Not yet on meshes with two-sided surfaces or glass: there every row stays the inner source's.
//
// A receiver's column then sums its own view of the shooters, which in a closed scene covers its
// hemisphere once: 1 to the accuracy of the point rule, not of the pixels. The rows no longer sum
// exactly to what the source measured; a row is never let past what the shooter's hemisphere
// holds (1 - blocked): where it would be, it is scaled down to that, so that the solver's ledger
// (progressive_solver.h), whose escaped light is the shot's 1 - row sum, never goes negative and
// still balances, shot = received + escaped, to rounding.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "radiosity/form_factors/coincident_faces.h"
#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

struct ReceiverSideOptions {
  // Rows of shots at least this important (unshot power over the power emitted) get shadow rays
  // and every facing receiver; > 1 for none. Rows asked for without importance count as weak. An
  // emitter's first shot carries its share of the emission (the Cornell box's light, one patch: 1);
  // a wall's first bounce rarely 1%.
  double rays_from = 0.02;
  // The other rows from the receivers' side too, which makes a closed furnace right on every
  // element at any N (bench_furnace); off, as the bake has it: as the inner source gives them.
  // On the Cornell box it costs 3x the solve's time, for the same 99th percentile.
  bool weak_rows = false;
  // Receivers nearer than this many times the sum of the shooter's and the receiver's longest
  // edges count as near (near_field.h's reach).
  double near_reach = 1.5;
  // Receiver threads for the rows taken at the receivers (0: one per hardware thread); the rows do
  // not depend on it.
  int threads = 0;
};

class ReceiverSideFormFactors final : public FormFactorSource {
 public:
  // `coincident` (may be null) names the sealed elements, which get no light, and the shares of
  // overlapping ones (coincident_faces.h); the near field has them, and the mesh's BVH, `bvh`
  // (may be null: this makes its own at the first row that needs one). The mesh, `inner`,
  // `coincident` and `bvh` must outlive this.
  ReceiverSideFormFactors(const ElementMesh& mesh, FormFactorSource& inner,
                          const CoincidentFaces* coincident = nullptr,
                          const ReceiverSideOptions& options = {}, const Bvh* bvh = nullptr);
  ~ReceiverSideFormFactors() override;

  FormFactorTraits traits() const override { return traits_; }

  // Rows made with shadow rays, and shadow rays cast, so far.
  std::uint64_t rows_with_rays() const { return rows_with_rays_; }
  std::uint64_t rays_cast() const { return rays_cast_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  // The shooter as polygons (its triangle, or a gathered patch's elements) and the points its
  // shadow rays aim at; false when it has too many pieces to integrate over.
  bool shooter_pieces(std::uint32_t shooter);
  // The outline of the gathered patch of elements [first, last), from its pieces.
  void make_outline(std::uint32_t first, std::uint32_t last);
  // `pixel_factor`: the top-centre pixel's form factor of the hemicube that made the row.
  void receiver_side(std::uint32_t shooter, FormFactorRow& row, double pixel_factor);
  void with_rays(std::uint32_t shooter, FormFactorRow& row);
  void make_bvh();
  // Calls compute(k, rays) for k in [0, count) on the receiver threads; each call may count the
  // shadow rays it casts in `rays`, and must write only what belongs to its k.
  template <typename Compute>
  void for_each_in_shares(std::size_t count, Compute&& compute);
  // F(j -> shooter) with the visibility shadow rays find, for one receiver; where nothing is in
  // the way, by the point rule at its Gauss points (`gauss`) or at its centre, as weak rows have
  // it (the pieces near it area to area either way).
  double receiver_factor_with_rays(std::uint32_t shooter, std::uint32_t receiver, bool gauss,
                                   std::uint64_t& rays) const;
  // The part of the shadow rays from `point` on `receiver` to the shooter's targets that arrive;
  // `rays` counts them.
  double visible_fraction(glm::dvec3 point, std::uint32_t receiver, std::uint64_t& rays) const;
  // F(dA at `point` with `normal` -> the shooter's pieces but those in `left_out` (ascending)),
  // unoccluded: by the shooter's outline where every piece is in front of the point and above
  // its plane, else piece by piece.
  double point_to_shooter(glm::dvec3 point, glm::dvec3 normal,
                          std::span<const std::uint32_t> left_out = {}) const;
  bool outline_holds(glm::dvec3 point, glm::dvec3 normal) const;
  // F(receiver -> the shooter), unoccluded: area to area from the pieces near the receiver, by
  // the point rule (at its centre, or its Gauss points) from the others.
  double unoccluded(std::uint32_t shooter, std::uint32_t receiver, bool gauss) const;
  bool near(std::uint32_t shooter, std::uint32_t receiver) const;
  // A row must not hold more than the shooter's hemisphere.
  static void cap_row_sum(FormFactorRow& row);

  const ElementMesh& mesh_;
  FormFactorSource& inner_;
  const CoincidentFaces* coincident_;
  ReceiverSideOptions options_;
  FormFactorTraits traits_;                 // the inner source's
  std::vector<double> longest_edge_;        // per element
  std::vector<double> patch_longest_edge_;  // per patch
  const Bvh* bvh_;                          // the one given, or own_bvh_
  std::unique_ptr<Bvh> own_bvh_;            // made at the first row that needs it
  unsigned thread_count_ = 1;
  // The shooter of the row being made: its pieces, their normals and the rays' targets.
  std::vector<Triangle> pieces_;
  std::vector<glm::dvec3> piece_normals_;
  std::vector<glm::dvec3> piece_centroids_;
  std::vector<double> piece_sizes_;  // longest edges
  // A gathered shooter's outline: the edges of its pieces that no other piece shares (wound as
  // their pieces are), the points that must be above a receiver's plane for the outline to give
  // the pieces' sum (the outline's own if the pieces lie in one plane, else every corner), and,
  // if they do, the height above that plane a point needs to be in front of every piece.
  std::vector<std::array<glm::dvec3, 2>> outline_;
  std::vector<glm::dvec3> outline_checks_;
  std::optional<double> flat_height_;
  std::vector<glm::dvec3> targets_;
  std::vector<glm::dvec3> probe_targets_;  // a few of the shooter's points, for a first look
  std::vector<double> factors_;            // scratch, per element
  // Scratch of receiver_side(): a ring's receivers the source may have missed, and their factors.
  std::vector<std::uint32_t> candidates_;
  std::vector<double> candidate_factors_;
  // Per element, the stamp of the last row that looked at it.
  std::vector<std::uint32_t> marks_;
  std::uint32_t stamp_ = 0;
  std::uint64_t rows_with_rays_ = 0;
  std::uint64_t rays_cast_ = 0;
};

}  // namespace rad
