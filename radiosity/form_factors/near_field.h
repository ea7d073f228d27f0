#pragma once
// A hemicube gives the form factor from the shooter's centre to each receiver: right for
// receivers far away, off by several percent for those within a few element sizes (the
// proximity error; Baum, Rushmeier & Winget 1989). Those errors break reciprocity, and a
// furnace shows them at once. NearFieldCorrection wraps any form-factor source and replaces
// the factors of near receivers that the source saw with the exact area-to-area value
// (element_form_factor.h), computed once per pair and kept. Where the shooter is a patch of a few
// elements (not gathered), it also says how each near receiver's factor splits among them
// (FormFactorRow's split), so that each element lights its neighbours with its own unshot light:
// on the Cornell box at the bake's defaults this takes the 99th percentile of the per-element
// error from 0.177 to 0.165 and the worst from 10.5 to 7.2, for 8% more time (BENCHMARKS.md).

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "radiosity/form_factors/coincident_faces.h"
#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/form_factors/form_factors.h"
#include "radiosity/form_factors/gathered_patch_tree.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

class NearFieldCorrection final : public FormFactorSource {
 public:
  // Receivers whose centroid is nearer than `reach` times the sum of the shooting patch's and the
  // receiving element's longest edges count as near. The mesh and `inner` must outlive this.
  // `progress` is told how far the search for coincident faces has got (coincident_faces.h).
  // The exact factors of a batch's near pairs are computed on `threads` threads at once (0: one
  // per hardware thread); the rows do not depend on it.
  static constexpr double kDefaultReach = 1.5;
  NearFieldCorrection(const ElementMesh& mesh, FormFactorSource& inner,
                      double reach = kDefaultReach, const SetupProgress& progress = {},
                      int threads = 0);
  ~NearFieldCorrection() override;

  // The exact near field does not depend on the row's precision; the rest of the row is the
  // inner source's, and so are the traits.
  FormFactorTraits traits() const override { return traits_; }

  std::uint64_t exact_pairs_computed() const { return exact_pairs_; }
  const CoincidentFaces& coincident_faces() const { return coincident_; }
  const Bvh& bvh() const { return *bvh_; }

 private:
  static constexpr std::uint32_t kNoSplit = 0xffffffffu;
  static constexpr float kNotYet = -1.0f;
  // 32 bytes: a large scene keeps millions.
  struct Known {
    std::uint32_t receiver;
    // Where the pair's factor splits among the shooter's elements (form_factors.h): the offset of
    // its weights in split_weights_[shooter]; else kNoSplit.
    std::uint32_t split = kNoSplit;
    double exact;       // area to area, unoccluded
    double from_point;  // from the shooter's centre, unoccluded: what a hemicube would measure
    // The part of the exact factor that shadow rays find unblocked, for a receiver too small for
    // the hemicube's measure of it (kResolvedPixels), once a hemicube saw it only in part;
    // kNotYet until then.
    float visible = kNotYet;
  };
  static_assert(sizeof(Known) == 32);
  // A patch (not gathered) of 2 to this many elements has its near receivers' factors split
  // among them; a finer one shoots its mean to them.
  static constexpr std::size_t kMaxSplit = 16;
  using SplitWeights = std::array<double, kMaxSplit>;
  // A hemicube that saw at least this part of a near receiver saw all of it.
  static constexpr double kSeenWhole = 0.75;
  // Below this many top-centre pixels' worth, a receiver's measure is too coarse to tell its
  // part seen: the closed cube's unoccluded near pairs (N = 32, 64, 128) measured as little as
  // 0.48 of their point factor below it, never less than 0.88 at or above it.
  static constexpr double kResolvedPixels = 32.0;
  // Shadow rays from each of a receiver's Gauss points go to at most this many of the shooter's
  // points; the probe's rays start this far from the receiver's corners towards its centre.
  static constexpr std::size_t kRayTargets = 16;
  // The receiver is not split where its points disagree (element_form_factor.h's visible_mean):
  // on the Cornell box, splitting it once or twice changed the 99th percentile of the per-element
  // error by less than 1% (0.071 .. 0.073, against 0.071) for up to 1.2x the time.
  static constexpr int kShadowSplits = 0;
  static constexpr double kCornerInset = 0.05;
  // A cluster of a gathered patch's elements counts as one point this many times farther than
  // an element would. A point for a whole cluster is coarser: test_gathered_patch_tree measures
  // the near factors 2% off the element-by-element sum at 1x, 0.56% at 2x, but 2x costs a
  // 250k-triangle atrium's hemicubes 2.2 times their time, and the row's sum is kept either way.
  static constexpr double kClusterReach = 1.0;
  // A gathered patch's elements near the receiver are integrated area to area with two splits
  // at most, not four: at a tenth of the time, pairs that share an edge, folded 5 to 55 degrees,
  // come out 1.2e-3 off at worst (7.6e-5 with four; bench_area_quadrature), and a square 1% of
  // its size from its neighbour 1.0% off
  // (TriangleFormFactor.TouchingAndNearlyTouchingWithTwoSplits), within the clusters' 2%. These
  // integrals were the largest part of the gas station's solve.
  static constexpr AreaQuadrature kGatheredQuadrature{2.0, 2};

  // A row of the batch between the steps of its correction.
  struct RowNear {
    double sealed = 0.0;                 // the source's factors of sealed receivers, dropped
    double measured = 0.0;               // its part on the near receivers
    std::vector<std::size_t> positions;  // theirs in the row, ascending
  };
  // A near receiver whose pair is not yet known: row `row`'s receiver at `position`.
  struct Pending {
    std::size_t row;
    std::size_t position;
  };
  struct FoundPair {
    std::uint32_t shooter;
    Known pair;
    bool update;           // the pair was known, and only its visibility is new
    SplitWeights weights;  // the first split_width(shooter), where pair.split is not kNoSplit
  };

  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  // Makes the trees of the batch's gathered shooting patches that do not have one yet.
  void make_trees(std::span<const std::uint32_t> shooters);
  // Drops the sealed receivers of row k, finds its near ones and sums it; gives the near pairs
  // already known their factor and adds the others to pending_.
  void find_near(std::uint32_t shooter, std::size_t k, FormFactorRow& row, RowNear& near);
  // Adds the pairs in found_ to known_, and counts them.
  void keep_found();
  // Scales the rest of the shooter's hemisphere (the far receivers, the backs, the open sky) so
  // that with the near receivers' exact factors it still sums to the whole.
  void scale_far(FormFactorRow& row, const RowNear& near) const;
  double near_factor(const Known& pair, std::uint32_t receiver, double measured) const;
  // Whether the pair's factor wants shadow rays: a small receiver the source saw only in part
  // (a shadow's edge across it, or a block standing on part of it), not yet traced.
  bool needs_rays(const Known& pair, double measured) const;
  // The part of F(shooter -> receiver) that shadow rays between them find unblocked: from the
  // receiver's Gauss points, each weighted by its point factor to the shooter, to points spread
  // over the shooter, after a probe that settles a clear pair with a few rays.
  double visible_part(std::uint32_t shooter, std::uint32_t receiver) const;
  // The pair in known_[shooter], or null.
  const Known* known(std::uint32_t shooter, std::uint32_t receiver) const;
  // The pair's factors, computed, and its split into `weights` where it has one.
  Known exact(std::uint32_t shooter, std::uint32_t receiver, SplitWeights& weights) const;
  // How many elements the shooter's near factors split among: 0 for none.
  std::uint32_t split_width(std::uint32_t shooter) const;
  // Gives row k's near receivers their splits (form_factors.h), from the pairs in known_.
  void split_near(std::uint32_t shooter, FormFactorRow& row, const RowNear& near) const;
  // F(shooter -> receiver), area to area, unoccluded; `to` is the receiver's triangle. A gathered
  // patch's tree must have been made (make_trees).
  double exact_factor(std::uint32_t shooter, const Triangle& to, std::uint32_t receiver) const;

  const ElementMesh& mesh_;
  FormFactorSource& inner_;
  FormFactorTraits traits_;  // the inner source's
  double reach_;
  std::unique_ptr<Bvh> bvh_;          // of the mesh: for the coincident faces and the shadow rays
  std::vector<double> longest_edge_;  // per element
  std::vector<double> patch_longest_edge_;  // per patch (a shooter is its front or back)
  CoincidentFaces coincident_;              // sealed and overlapping sides (coincident_faces.h)
  // Per shooter, the exact factors found so far, by receiving side (a gathered patch has
  // thousands).
  std::vector<std::vector<Known>> known_;
  std::vector<std::vector<double>> split_weights_;  // per shooter, the splits of its pairs
  // Per gathered patch, its elements' clusters, made at its first batch as a shooter.
  std::vector<std::unique_ptr<GatheredPatchTree>> trees_;
  std::uint64_t exact_pairs_ = 0;
  unsigned thread_count_ = 1;
  // Scratch for compute_rows, kept so that its buffers are too: per row of the batch, its near
  // receivers; the pairs to compute; per share, the pairs it computed; all of them, in order.
  std::vector<RowNear> near_;
  std::vector<Pending> pending_;
  std::vector<std::vector<FoundPair>> found_;
  std::vector<FoundPair> all_found_;
};

}  // namespace rad
