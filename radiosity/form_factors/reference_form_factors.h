#pragma once
// Exact form factors on the CPU, the yardstick for the hemicube. For each receiver the
// point-to-polygon contour integral (polygon_form_factor.h) is integrated over the shooter by a
// degree-5 Gauss rule that subdivides itself near the receiver. Where some element could come
// between the two (a BVH box query, then a separating-axis test against the convex hull of the
// pair), the integrand is weighted by the visibility that shadow rays find. Unshadowed pairs come
// out exact to 1e-7 or better; partly shadowed ones to within about a percent at the defaults, and
// the options below trade time for more. Slow on purpose: it is for tests and the benchmarks.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

struct ReferenceOptions {
  // Quadrature points over the shooter before any near-field refinement: the 7-point degree-5
  // Gauss rule on 4^k congruent pieces of the shooter, k the smallest that gives at least this
  // many (7, 28, 112, ...).
  int shooter_points = 7;
  // For shadow rays the receiver is cut into this many congruent triangles (rounded up to a
  // square: 1, 4, 9, 16, ...). Rays from a shooter point go to each piece's corners and centre
  // (31 rays for 16 pieces); a piece counts in full (its exact unoccluded form factor) when all
  // arrive, not at all when none do, and is split in four where they disagree, down to
  // penumbra_subdivisions times. Pairs that no element could come between cast no rays at all.
  int visibility_samples = 16;
  int penumbra_subdivisions = 2;
  // A piece of the shooter is split in four while its distance to the receiver is less than this
  // many times its longest edge: the integrand varies on the scale of that distance.
  double near_field_ratio = 2.0;
  // At most this many such splits; pieces that touch the receiver (a shared edge) reach it.
  int max_refinement_depth = 8;
  // Pieces this many splits below the base rule share the visibility found at the centroid of
  // their ancestor at that depth: shadows need far less resolution than the near-field integrand.
  int visibility_depth = 2;
  // A piece of the shooter whose quadrature points disagree on visibility is split in four, up
  // to this many times, to follow a shadow edge across the shooter too.
  int penumbra_refinement_depth = 1;
  // Receivers are split among this many threads (0: one per hardware thread). Results do not
  // depend on it.
  int threads = 0;
};

class ReferenceFormFactors : public FormFactorSource {
 public:
  // Keeps a reference to `mesh`, which must outlive this object.
  explicit ReferenceFormFactors(const ElementMesh& mesh, const ReferenceOptions& options = {});

  FormFactorTraits traits() const override {
    FormFactorTraits traits;
    traits.name = "reference";
    return traits;
  }
  // Rows computed so far.
  std::uint64_t rows_computed() const { return rows_computed_; }

  // F(shooter -> receiver) alone, as compute_row would give it (0 when they do not see each other).
  double form_factor(std::uint32_t shooter, std::uint32_t receiver) const;

  const Bvh& bvh() const { return bvh_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  void compute_one_row(std::uint32_t shooter, FormFactorRow& row);

  const ElementMesh& mesh_;
  ReferenceOptions options_;
  Bvh bvh_;
  int base_splits_ = 0;  // uniform splits of the shooter for options_.shooter_points
  // How a receiver is cut for shadow rays, in barycentric weights (of corners 1 and 2): the grid's
  // vertices and its pieces, three vertex indices each.
  std::vector<glm::dvec2> grid_vertices_;
  std::vector<std::array<std::uint32_t, 3>> grid_pieces_;
  unsigned thread_count_ = 1;
  std::uint64_t rows_computed_ = 0;
};

}  // namespace rad
