// The exact area-to-area triangle form factor, the near-field correction and the row cache.
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/form_factors/form_factor_cache.h"
#include "radiosity/form_factors/near_field.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/counting_source.h"
#include "tests/support/mesh_checks.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// F between unit squares, each as two triangles: the sum over receiving triangles of the
// area-weighted mean over shooting triangles.
double squares_form_factor(const rad::Triangle from[2], dvec3 from_normal,
                           const rad::Triangle to[2], dvec3 to_normal,
                           const rad::AreaQuadrature& quadrature = {}) {
  double total = 0.0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      total += 0.5 * rad::triangle_form_factor(from[i], from_normal, to[j], to_normal, quadrature);
    }
  }
  return total;
}

TEST(TriangleFormFactor, PerpendicularSquaresSharingAnEdge) {
  // Howell C-14 with the singular shared edge: the adaptive rule holds 1e-3 relative.
  const rad::Triangle floor[2] = {{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0)},
                                  {dvec3(0, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0)}};
  const rad::Triangle wall[2] = {{dvec3(0, 0, 0), dvec3(0, 0, 1), dvec3(1, 0, 1)},
                                 {dvec3(0, 0, 0), dvec3(1, 0, 1), dvec3(1, 0, 0)}};
  const double exact = rad::test::perpendicular_rectangles_common_edge(1, 1, 1);
  EXPECT_NEAR(squares_form_factor(floor, dvec3(0, 0, 1), wall, dvec3(0, 1, 0)) / exact, 1.0, 1e-3);
  // Reciprocity: equal areas, equal factors.
  EXPECT_NEAR(squares_form_factor(wall, dvec3(0, 1, 0), floor, dvec3(0, 0, 1)) / exact, 1.0, 1e-3);
}

// F(floor -> wall) for the unit floor z = 0 and a wall over its edge y = 0 from z = low to
// z = high, each as two triangles, and Howell's closed form (C-14, by additivity over the wall).
struct FloorToWall {
  double factor;
  double exact;
};
FloorToWall floor_to_wall(double low, double high, const rad::AreaQuadrature& quadrature = {}) {
  const rad::Triangle floor[2] = {{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0)},
                                  {dvec3(0, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0)}};
  const rad::Triangle wall[2] = {{dvec3(0, 0, low), dvec3(0, 0, high), dvec3(1, 0, high)},
                                 {dvec3(0, 0, low), dvec3(1, 0, high), dvec3(1, 0, low)}};
  using rad::test::perpendicular_rectangles_common_edge;
  const double exact = perpendicular_rectangles_common_edge(1, 1, high) -
                       (low > 0.0 ? perpendicular_rectangles_common_edge(1, 1, low) : 0.0);
  return {squares_form_factor(floor, dvec3(0, 0, 1), wall, dvec3(0, 1, 0), quadrature), exact};
}

// A wall a tenth as high as the floor is wide, 0.003 above its edge: the rule runs over the
// wall's triangles, not the floor's, whose pieces near the wall stay larger than the gap after
// four splits. Over the floor's it was 1.1% off; over the wall's, 1e-5.
TEST(TriangleFormFactor, ASmallTriangleNextToALargeOne) {
  const FloorToWall f = floor_to_wall(0.003, 0.103);
  EXPECT_NEAR(f.factor / f.exact, 1.0, 1e-4);
}

// The near field's quadrature for a gathered patch's elements (near_field.h), two splits: a
// square wall on the floor's edge is 1e-8 off (the symmetric case), one 0.01 above it 1.0% off,
// where the default four splits keep 1.7e-4; a low wall, 4.4e-4.
TEST(TriangleFormFactor, TouchingAndNearlyTouchingWithTwoSplits) {
  const rad::AreaQuadrature two_splits{2.0, 2};
  for (const auto [low, high, tolerance] :
       {std::array{0.0, 1.0, 1e-6}, {0.01, 1.01, 1.5e-2}, {0.0, 0.1, 1e-3}, {0.01, 0.11, 1e-3}}) {
    const FloorToWall f = floor_to_wall(low, high, two_splits);
    EXPECT_NEAR(f.factor / f.exact, 1.0, tolerance) << low << " to " << high;
    const FloorToWall fine = floor_to_wall(low, high);
    EXPECT_NEAR(fine.factor / fine.exact, 1.0, 3e-4) << low << " to " << high;
  }
}

TEST(TriangleFormFactor, ParallelSquaresAndOneSidedness) {
  const rad::Triangle bottom[2] = {{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0)},
                                   {dvec3(0, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0)}};
  const rad::Triangle top[2] = {{dvec3(0, 0, 1), dvec3(1, 1, 1), dvec3(1, 0, 1)},
                                {dvec3(0, 0, 1), dvec3(0, 1, 1), dvec3(1, 1, 1)}};
  const double exact = rad::test::parallel_opposed_rectangles(1, 1, 1);
  EXPECT_NEAR(squares_form_factor(bottom, dvec3(0, 0, 1), top, dvec3(0, 0, -1)) / exact, 1.0, 1e-4);
  // The same squares with the receiver facing away receive nothing.
  EXPECT_EQ(squares_form_factor(bottom, dvec3(0, 0, 1), top, dvec3(0, 0, 1)), 0.0);
}

// A source that answers a fixed row and counts how often it was asked.
class FixedRows final : public rad::test::CountingSource {
 public:
  explicit FixedRows(std::size_t receivers) : CountingSource("fixed"), receivers_(receivers) {}

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    for (std::uint32_t j = 0; j < receivers_; ++j) {
      if (j == shooter) continue;
      row.receivers.push_back(j);
      row.factors.push_back(1.0 / (1.0 + shooter + j));
    }
  }
  std::size_t receivers_;
};

TEST(VisibleMean, FollowsAShadowsEdgeAcrossATriangle) {
  // The unit right triangle lit where x < 0.3: 0.255 of its area of 0.5. The 7-point rule sees
  // it in sevenths; split where its points disagree, the mean closes in on 0.51.
  const rad::Triangle triangle{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(0, 1, 0)};
  int samples = 0;
  auto lit = [&](dvec3 p) {
    ++samples;
    return std::pair(1.0, p.x < 0.3 ? 1.0 : 0.0);
  };
  double error[4];
  for (int depth = 0; depth <= 3; ++depth) {
    const rad::VisibleMean mean = rad::visible_mean(triangle, lit, depth);
    EXPECT_NEAR(mean.all, 1.0, 1e-12);
    error[depth] = std::abs(mean.visible - 0.51);
  }
  // Measured: 0.126, 0.025, 0.0004 and 0.0095 off at 0 to 3 splits.
  EXPECT_GT(error[0], 0.1);
  for (int depth = 1; depth <= 3; ++depth) EXPECT_LT(error[depth], 0.25 * error[0]);
  // Where every point sees the same, there is nothing to follow: 7 samples, the rule's mean.
  samples = 0;
  const rad::VisibleMean clear = rad::visible_mean(
      triangle, [&](dvec3 p) { return ++samples, std::pair(p.x + 1.0, 1.0); }, 3);
  EXPECT_EQ(samples, 7);
  EXPECT_NEAR(clear.visible, 1.0 + 1.0 / 3.0, 1e-12);
  EXPECT_EQ(clear.visible, clear.all);
}

TEST(FormFactorCache, GivesTheSameRowsWithoutAskingAgain) {
  FixedRows source(50);
  rad::FormFactorCache cache(source, 50);
  rad::FormFactorRow first, again, direct;
  cache.compute_row(7, first);
  cache.compute_row(7, again);
  source.compute_row(7, direct);
  EXPECT_EQ(first.receivers, direct.receivers);
  EXPECT_EQ(first.factors, direct.factors);
  EXPECT_EQ(again.factors, direct.factors);
  EXPECT_EQ(cache.rows_reused(), 1u);
  EXPECT_EQ(source.rows_computed(), 2u) << "one by the cache, one by the test";
}

TEST(FormFactorCache, EvictsTheLeastRecentlyUsedUnderItsBudget) {
  FixedRows source(100);
  // Room for about three rows of 99 receivers (12 bytes each plus bookkeeping).
  rad::FormFactorCache cache(source, 100, 3 * 99 * 12 + 3 * 200);
  rad::FormFactorRow row;
  for (std::uint32_t shooter : {0u, 1u, 2u}) cache.compute_row(shooter, row);
  cache.compute_row(0, row);  // 0 becomes the most recent; 1 is now the oldest
  cache.compute_row(3, row);  // evicts 1
  EXPECT_LE(cache.bytes(), 3 * 99 * 12 + 3 * 200u);
  const std::uint64_t asked = source.rows_computed();
  cache.compute_row(0, row);
  cache.compute_row(2, row);
  EXPECT_EQ(source.rows_computed(), asked) << "0 and 2 were kept";
  cache.compute_row(1, row);
  EXPECT_EQ(source.rows_computed(), asked + 1) << "1 was evicted";
}

TEST(FormFactorCache, RowsOfEveryReceiverGetRoomForEveryPatchUpToAQuarterOfTheMemory) {
  constexpr std::uint64_t kGiB = std::uint64_t(1) << 30;
  // The dense furnace of the bake's --receiver-side all: 3,072 rows of 12,288 receivers, and
  // single-level 12,288 rows (1.8 GB), which a machine of 8 GiB has room for and one of 2 GiB
  // keeps to 1 GiB of.
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(3072, 12288, 2 * kGiB),
            std::size_t(3072) * 12288 * 12);
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(12288, 12288, 8 * kGiB),
            std::size_t(12288) * 12288 * 12);
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(12288, 12288, 2 * kGiB), kGiB);
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(100, 100, 8 * kGiB),
            rad::FormFactorCache::kDefaultBudget);
  // The gas station: 18,370 patches, 110,134 elements (24 GB wanted), a quarter of 16 GiB.
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(18370, 110134, 16 * kGiB), 4 * kGiB);
  // And by default this machine's memory.
  EXPECT_EQ(rad::FormFactorCache::dense_rows_budget(18370, 110134),
            std::max<std::size_t>(kGiB, rad::physical_memory_bytes() / 4));
}

// A source whose precision grows with importance, in three steps, as the adaptive hemicube's
// resolution does; each row records the precision it was computed at in its one factor. Its
// other traits are not the defaults either, so that a decorator that drops one shows.
class GradedRows final : public rad::test::CountingSource {
 public:
  GradedRows() : CountingSource("graded") {
    traits_.precision.levels = {128, 64, 32};
    traits_.precision.below = {0.1, 0.01};
    traits_.preferred_batch = 4;
    traits_.pixel_factor = 2.5e-4;
  }

 private:
  void fill_row(std::uint32_t shooter, double importance, rad::FormFactorRow& row) override {
    row.receivers.push_back(shooter + 1);
    row.factors.push_back(traits_.precision.at(importance));
  }
};

TEST(FormFactorCache, ComputesAgainWhenAShotNeedsAMoreExactRow) {
  GradedRows source;
  rad::FormFactorCache cache(source, 10);
  rad::FormFactorRow row;
  auto shoot = [&](std::uint32_t shooter, double importance) {
    cache.compute_rows(std::span(&shooter, 1), std::span(&row, 1), std::span(&importance, 1));
    return row.factors.at(0);
  };
  EXPECT_EQ(shoot(3, 0.001), 32.0);
  EXPECT_EQ(shoot(3, 0.005), 32.0) << "as exact as needed: kept";
  EXPECT_EQ(source.rows_computed(), 1u);
  EXPECT_EQ(shoot(3, 0.5), 128.0) << "a coarse row never serves a strong shot";
  EXPECT_EQ(source.rows_computed(), 2u);
  EXPECT_EQ(shoot(3, 0.001), 128.0) << "the exact row serves weaker shots too";
  EXPECT_EQ(source.rows_computed(), 2u);
  EXPECT_EQ(cache.rows_reused(), 2u);
  const std::size_t one_row = cache.bytes();
  EXPECT_EQ(shoot(4, 0.02), 64.0);
  EXPECT_EQ(shoot(4, 0.2), 128.0);
  EXPECT_EQ(cache.bytes(), 2 * one_row) << "the replaced row's bytes are given back";
  cache.compute_row(5, row);  // no importance: full precision
  EXPECT_EQ(row.factors.at(0), 128.0);
}

// A point-sampled stand-in for a hemicube: every element not in the shooter's plane, each with
// the same factor.
class NotCoplanar final : public rad::test::CountingSource {
 public:
  NotCoplanar(const rad::ElementMesh& mesh, double factor)
      : CountingSource("not coplanar"), mesh_(mesh), factor_(factor) {}

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    for (std::uint32_t j = 0; j < mesh_.element_count(); ++j) {
      if (glm::dot(mesh_.normal[j], mesh_.patch_normal[shooter]) > 0.5) continue;
      row.receivers.push_back(j);
      row.factors.push_back(factor_);
    }
  }
  const rad::ElementMesh& mesh_;
  double factor_;
};

// A unit floor and a unit wall meeting at an edge (y = 0), meshed with `options`.
rad::ElementMesh floor_and_wall(const rad::MeshingOptions& options) {
  rad::Scene scene;
  const auto material = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_square_z(scene, 0.0, true, material);
  rad::test::add_quad(scene, {0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, material);
  return rad::mesh_scene(scene, options);
}

TEST(NearFieldCorrection, ReplacesNearFactorsAndScalesTheRestOfTheHemisphere) {
  // Two squares meeting at an edge, finely meshed; a point-sampled source that gives every
  // receiver the same share, as a crude stand-in for a hemicube. Near receivers get their exact
  // factor, and the rest of the shooter's hemisphere (the far receivers and the open sky) what
  // is left of it, each part scaled alike: a row that covered the whole hemisphere still does,
  // and one that saw the sky gives the sky its part of the difference.
  rad::MeshingOptions options;
  options.max_edge = 0.3;
  const rad::ElementMesh mesh = floor_and_wall(options);
  // A floor element touching the shared edge.
  std::uint32_t shooter = 0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.normal[e].z > 0.5 && mesh.centroid[e].y < mesh.centroid[shooter].y) shooter = e;
  }
  rad::FormFactorRow raw;
  NotCoplanar(mesh, 1.0).compute_row(shooter, raw);
  const auto receivers = static_cast<double>(raw.receivers.size());
  ASSERT_GT(receivers, 0.0);
  auto triangle = [&](std::uint32_t e) {
    return rad::Triangle{mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2)};
  };
  for (const double covered : {1.0, 0.4}) {
    SCOPED_TRACE(covered == 1.0 ? "the whole hemisphere" : "open to the sky");
    NotCoplanar uniform(mesh, covered / receivers);
    rad::NearFieldCorrection corrected(mesh, uniform, 1.5);
    rad::FormFactorRow row;
    corrected.compute_row(shooter, row);
    uniform.compute_row(shooter, raw);
    ASSERT_EQ(row.receivers, raw.receivers);
    EXPECT_GT(corrected.exact_pairs_computed(), 0u);
    // Near receivers (centroids within the reach of 1.5 x the two longest edges) now carry
    // their exact factor, or its part seen; the far ones a common multiple of theirs.
    int exact_ones = 0, far = 0;
    double near_measured = 0.0, near_exact = 0.0, far_scale = -1.0;
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      const std::uint32_t j = row.receivers[k];
      const double reach = 1.5 * (rad::test::longest_element_edge_of(mesh, shooter) +
                                  rad::test::longest_element_edge_of(mesh, j));
      if (glm::length(mesh.centroid[j] - mesh.centroid[shooter]) < reach) {
        const double exact = rad::triangle_form_factor(triangle(shooter), mesh.normal[shooter],
                                                       triangle(j), mesh.normal[j]);
        if (row.factors[k] == exact) ++exact_ones;
        near_measured += raw.factors[k];
        near_exact += row.factors[k];
        continue;
      }
      ++far;
      if (far_scale < 0.0) far_scale = row.factors[k] / raw.factors[k];
      EXPECT_NEAR(row.factors[k] / raw.factors[k], far_scale, 1e-12) << "receiver " << j;
    }
    EXPECT_GT(exact_ones, 0);
    EXPECT_GT(far, 0);
    EXPECT_NEAR(far_scale, (1.0 - near_exact) / (1.0 - near_measured), 1e-12);
    EXPECT_GT(std::abs(far_scale - 1.0), 1e-3) << "the near factors changed the rest";
    if (covered == 1.0) {
      EXPECT_NEAR(row.sum(), 1.0, 1e-12) << "a row over the whole hemisphere keeps its sum";
    } else {
      EXPECT_NEAR(row.open_sky().x, far_scale * raw.open_sky().x, 1e-12)
          << "the open sky scales with the far receivers";
    }
    // Asking again reuses the exact values already found.
    const std::uint64_t pairs = corrected.exact_pairs_computed();
    corrected.compute_row(shooter, row);
    EXPECT_EQ(corrected.exact_pairs_computed(), pairs);
  }
}

TEST(NearFieldCorrection, SplitsANearReceiversFactorAmongTheShootersElements) {
  // A floor and a wall meeting at an edge, in patches of several elements each. A floor patch
  // at the edge lights the wall beside it unevenly from its elements: the row says how for its
  // near receivers, A_e F(e -> j) over their sum (as A_j F(j -> e) from the receiver's centre),
  // and for no far one.
  rad::MeshingOptions options;
  options.max_edge = 0.2;
  options.patch_edge_ratio = 2.0;
  options.gather_patches = false;
  const rad::ElementMesh mesh = floor_and_wall(options);
  ASSERT_LT(mesh.patch_count(), mesh.element_count());

  NotCoplanar facing(mesh, 0.01);
  rad::NearFieldCorrection corrected(mesh, facing, 1.5);

  // The floor patch nearest the edge (y = 0) with the most elements.
  std::uint32_t shooter = 0;
  auto width = [&](std::uint32_t p) {
    return mesh.patch_first_element[p + 1] - mesh.patch_first_element[p];
  };
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (mesh.patch_normal[p].z < 0.5) continue;
    if (width(p) > width(shooter) ||
        (width(p) == width(shooter) && mesh.patch_centroid[p].y < mesh.patch_centroid[shooter].y)) {
      shooter = p;
    }
  }
  ASSERT_GT(width(shooter), 1u);
  rad::FormFactorRow row;
  corrected.compute_row(shooter, row);
  ASSERT_EQ(row.split_width, width(shooter));
  ASSERT_FALSE(row.split_positions.empty());
  ASSERT_EQ(row.split_weights.size(), row.split_positions.size() * row.split_width);
  const std::uint32_t first = mesh.patch_first_element[shooter];
  auto triangle = [&](std::uint32_t e) {
    return rad::Triangle{mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2)};
  };
  double uneven = 0.0;
  for (std::size_t k = 0; k < row.split_positions.size(); ++k) {
    const std::uint32_t j = row.receivers[row.split_positions[k]];
    std::vector<double> expected;
    double sum = 0.0;
    for (std::uint32_t e = first; e < first + row.split_width; ++e) {
      // A_e F(e -> j) = A_j F(j -> e), from the receiver's centre.
      expected.push_back(
          rad::point_to_triangle_above(mesh.centroid[j], mesh.normal[j], triangle(e)));
      sum += expected.back();
    }
    double total = 0.0;
    for (std::uint32_t e = 0; e < row.split_width; ++e) {
      const double weight = row.split_weights[k * row.split_width + e];
      EXPECT_NEAR(weight, expected[e] / sum, 1e-12);
      total += weight;
      uneven = std::max(uneven, std::abs(weight - mesh.area[first + e] / mesh.patch_area[shooter]));
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
  }
  // Some element gives some receiver much more or less than its share of the patch's area.
  EXPECT_GT(uneven, 0.1);
  // Far receivers, up the wall, have no split.
  std::size_t far = 0;
  for (std::size_t position = 0, next = 0; position < row.receivers.size(); ++position) {
    if (next < row.split_positions.size() && row.split_positions[next] == position) {
      ++next;
      continue;
    }
    ++far;
  }
  EXPECT_GT(far, 0u);
  // A row from the cache of known pairs is split the same way.
  rad::FormFactorRow again;
  corrected.compute_row(shooter, again);
  EXPECT_EQ(again.split_positions, row.split_positions);
  EXPECT_EQ(again.split_weights, row.split_weights);
}

TEST(NearFieldCorrection, ASmallNearReceiverSeenInPartGetsWhatShadowRaysFind) {
  // A square light facing down over a floor, a shelf between them over half the floor. A source
  // that sees every floor element only in part and at a coarse resolution (all of them too
  // small for its measure to hold) makes the near field trace shadow rays: the floor elements
  // in the clear get their exact factor, those under the shelf none, and those at its edge,
  // partly in its shadow, about the reference's (exact, with rays of its own).
  rad::Scene scene;
  const auto material = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_grid_quad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, material, 8);
  rad::test::add_quad(scene, {0.3, 0.3, 0.4}, {0.3, 0.5, 0.4}, {0.5, 0.5, 0.4}, {0.5, 0.3, 0.4},
                      material);  // the light, facing down
  rad::test::add_quad(scene, {0.42, 0, 0.2}, {1, 0, 0.2}, {1, 1, 0.2}, {0.42, 1, 0.2}, material);
  rad::MeshingOptions options;
  options.max_edge = 0.3;
  options.gather_patches = false;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, options);

  class SeenInPart final : public rad::test::CountingSource {
   public:
    explicit SeenInPart(const rad::ElementMesh& mesh)
        : CountingSource("seen in part"), mesh_(mesh) {
      traits_.pixel_factor = 1.0;  // every receiver below kResolvedPixels
    }

   private:
    void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
      for (std::uint32_t j = 0; j < mesh_.element_count(); ++j) {
        if (mesh_.normal[j].z < 0.5 || mesh_.centroid[j].z > 0.1) continue;  // the floor only
        const rad::Triangle to{mesh_.corner(j, 0), mesh_.corner(j, 1), mesh_.corner(j, 2)};
        row.receivers.push_back(j);
        row.factors.push_back(0.5 * rad::point_to_triangle_above(mesh_.patch_centroid[shooter],
                                                                 mesh_.patch_normal[shooter], to));
      }
    }
    const rad::ElementMesh& mesh_;
  } source(mesh);

  std::uint32_t light = 0;
  while (mesh.patch_normal[light].z > -0.5) ++light;
  rad::NearFieldCorrection corrected(mesh, source, 1.5);
  rad::ReferenceFormFactors reference(mesh);
  rad::FormFactorRow row, exact_row;
  corrected.compute_row(light, row);
  reference.compute_row(light, exact_row);
  auto exact_of = [&](std::uint32_t j) {
    for (std::size_t k = 0; k < exact_row.receivers.size(); ++k) {
      if (exact_row.receivers[k] == j) return exact_row.factors[k];
    }
    return 0.0;
  };
  auto triangle = [&](std::uint32_t e) {
    return rad::Triangle{mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2)};
  };
  const auto& corners = mesh.patch_corners[light];
  const rad::Triangle light_triangle{corners[0], corners[1], corners[2]};
  int clear = 0, hidden = 0, partly = 0;
  double error = 0.0, error_unoccluded = 0.0;
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    const std::uint32_t j = row.receivers[k];
    const double unoccluded = rad::triangle_form_factor(light_triangle, mesh.patch_normal[light],
                                                        triangle(j), mesh.normal[j]);
    const double reach = 1.5 * (0.2 * std::sqrt(2.0) + 0.125 * std::sqrt(2.0));
    if (glm::length(mesh.centroid[j] - mesh.patch_centroid[light]) >= 0.98 * reach) continue;
    const double expected = exact_of(j);
    if (expected >= (1.0 - 1e-6) * unoccluded) {
      ++clear;
      EXPECT_NEAR(row.factors[k], unoccluded, 1e-9 * unoccluded) << "receiver " << j;
    } else if (expected == 0.0) {
      ++hidden;
      EXPECT_EQ(row.factors[k], 0.0) << "receiver " << j;
    } else {
      ++partly;
      error += std::abs(row.factors[k] - expected);
      error_unoccluded += std::abs(unoccluded - expected);
    }
  }
  EXPECT_GT(clear, 3);
  EXPECT_GT(hidden, 3);
  ASSERT_GT(partly, 3);
  // Measured: 0.066 of what their whole exact factors are off (47 such receivers; 29 in the
  // clear, 24 hidden).
  EXPECT_LT(error, 0.25 * error_unoccluded);
}

// The inside of a box whose faces are grids of small two-sided triangles, gathered into patches,
// with a two-sided plate of them across its middle: every shooter, fronts and backs, has near
// receivers, and the front and the back of a gathered patch share its tree.
rad::ElementMesh two_sided_gathered_box() {
  rad::Scene scene;
  const auto material = rad::test::add_material(scene, "two-sided", dvec3(0.5));
  scene.materials[material].double_sided = true;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0), {material}, 3);
  rad::test::add_grid_quad(scene, {0.1, 0.1, 0.5}, {0.9, 0.1, 0.5}, {0.9, 0.9, 0.5},
                           {0.1, 0.9, 0.5}, material, 3);
  rad::MeshingOptions options;
  options.max_edge = 0.5;
  options.patch_edge_ratio = 2.0;
  return rad::mesh_scene(scene, options);
}

// A stand-in for a hemicube: every side but the shooter's own patch's, each with a share that
// depends on the pair alone and rows that sum to 0.8.
class EverySide final : public rad::test::CountingSource {
 public:
  explicit EverySide(const rad::ElementMesh& mesh) : CountingSource("every side"), mesh_(mesh) {}

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    const std::uint32_t patch = mesh_.shooter_patch(shooter);
    double total = 0.0;
    for (std::uint32_t j = 0; j < mesh_.side_count(); ++j) {
      if (mesh_.element_patch[mesh_.side_element(j)] == patch) continue;
      row.receivers.push_back(j);
      row.factors.push_back(1.0 + (shooter * 7 + j) % 5);
      total += row.factors.back();
    }
    for (double& f : row.factors) f *= 0.8 / total;
  }
  const rad::ElementMesh& mesh_;
};

void expect_same_rows(std::span<const rad::FormFactorRow> expected,
                      std::span<const rad::FormFactorRow> rows) {
  ASSERT_EQ(rows.size(), expected.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].receivers, expected[k].receivers) << "row " << k;
    EXPECT_EQ(rows[k].factors, expected[k].factors) << "row " << k;
  }
}

// The near pairs of a batch are computed on several threads at once, each keeping what it found
// apart; the rows must be bit for bit those of one thread, and so must the count of exact pairs,
// in a batch of many rows as in a batch of one (a large scene's hemicube batches). Pairs found
// by one thread put in with another's would be out of order, or lost.
TEST(NearFieldCorrection, RowsAreTheSameOnAnyNumberOfThreads) {
  const rad::ElementMesh mesh = two_sided_gathered_box();
  ASSERT_TRUE(mesh.two_sided());
  std::size_t gathered = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) gathered += mesh.gathered(p);
  ASSERT_GT(gathered, 6u);

  // All the shooters in one batch, fronts and backs of the same patches among them.
  std::vector<std::uint32_t> shooters(mesh.shooter_count());
  for (std::uint32_t s = 0; s < shooters.size(); ++s) shooters[s] = s;
  EverySide source(mesh);
  rad::NearFieldCorrection one(mesh, source, rad::NearFieldCorrection::kDefaultReach, {}, 1);
  std::vector<rad::FormFactorRow> expected(shooters.size());
  one.compute_rows(shooters, expected);
  ASSERT_GT(one.exact_pairs_computed(), 10 * shooters.size()) << "many near receivers a row";

  for (int threads : {2, 8}) {
    rad::NearFieldCorrection many(mesh, source, rad::NearFieldCorrection::kDefaultReach, {},
                                  threads);
    std::vector<rad::FormFactorRow> rows(shooters.size());
    many.compute_rows(shooters, rows);
    expect_same_rows(expected, rows);
    EXPECT_EQ(many.exact_pairs_computed(), one.exact_pairs_computed()) << threads << " threads";
    // Again, from the pairs already known.
    many.compute_rows(shooters, rows);
    expect_same_rows(expected, rows);
    EXPECT_EQ(many.exact_pairs_computed(), one.exact_pairs_computed()) << threads << " threads";
  }
  rad::NearFieldCorrection row_by_row(mesh, source, rad::NearFieldCorrection::kDefaultReach, {}, 8);
  std::vector<rad::FormFactorRow> rows(shooters.size());
  for (std::size_t k = 0; k < shooters.size(); ++k) row_by_row.compute_row(shooters[k], rows[k]);
  expect_same_rows(expected, rows);
  EXPECT_EQ(row_by_row.exact_pairs_computed(), one.exact_pairs_computed());
}

// A batch may name a shooter twice; its rows are then the same, and its pairs computed once.
TEST(NearFieldCorrection, AShooterTwiceInABatchGetsTheSameRowTwice) {
  const rad::ElementMesh mesh = two_sided_gathered_box();
  EverySide source(mesh);
  const std::uint32_t back = static_cast<std::uint32_t>(mesh.patch_count());
  const std::uint32_t front = mesh.shooter_patch(back);
  const std::uint32_t other = (front + 1) % static_cast<std::uint32_t>(mesh.patch_count());
  const std::vector<std::uint32_t> shooters = {front, back, front, other, back};
  rad::NearFieldCorrection alone(mesh, source, rad::NearFieldCorrection::kDefaultReach, {}, 1);
  rad::FormFactorRow row;
  for (std::uint32_t s : {front, back, other}) alone.compute_row(s, row);

  rad::NearFieldCorrection near(mesh, source, rad::NearFieldCorrection::kDefaultReach, {}, 4);
  std::vector<rad::FormFactorRow> rows(shooters.size());
  near.compute_rows(shooters, rows);
  EXPECT_EQ(near.exact_pairs_computed(), alone.exact_pairs_computed());
  for (std::size_t k = 0; k < shooters.size(); ++k) {
    alone.compute_row(shooters[k], row);
    EXPECT_EQ(rows[k].receivers, row.receivers) << "row " << k;
    EXPECT_EQ(rows[k].factors, row.factors) << "row " << k;
  }
}

// Every query but the rows reaches the decorators' inner source unchanged, stacked either way:
// a decorator that answered one itself (the pixel factor as 0, "exact") would change the near
// field's or the cache's decisions.
TEST(FormFactorDecorators, AreTransparentForEveryQuery) {
  rad::Scene scene;
  rad::test::add_square_z(scene, 0.0, true, rad::test::add_material(scene, "grey", dvec3(0.5)));
  const rad::ElementMesh mesh = rad::mesh_scene(scene, {});
  GradedRows source;
  rad::FormFactorTraits expected = source.traits();
  ASSERT_EQ(expected.name, "graded");
  ASSERT_EQ(expected.precision.at(0.05), 64);
  ASSERT_EQ(expected.preferred_batch, 4u);
  ASSERT_GT(expected.pixel_factor, 0.0);

  rad::NearFieldCorrection near(mesh, source);
  rad::FormFactorCache cache_of_near(near, mesh.patch_count());
  EXPECT_EQ(near.traits(), expected);
  EXPECT_EQ(cache_of_near.traits(), expected);
  rad::FormFactorCache cache(source, mesh.patch_count());
  rad::NearFieldCorrection near_of_cache(mesh, cache);
  EXPECT_EQ(cache.traits(), expected);
  EXPECT_EQ(near_of_cache.traits(), expected);

  // Each field on its own, so that a field added to the traits and dropped by a decorator shows.
  for (const rad::FormFactorSource* decorated : std::initializer_list<const rad::FormFactorSource*>{
           &near, &cache_of_near, &cache, &near_of_cache}) {
    const rad::FormFactorTraits traits = decorated->traits();
    EXPECT_EQ(traits.name, "graded");
    EXPECT_EQ(traits.preferred_batch, expected.preferred_batch);
    EXPECT_EQ(traits.pixel_factor, expected.pixel_factor);
    for (double importance : {1.0, 0.05, 1e-3}) {
      EXPECT_EQ(traits.precision.at(importance), expected.precision.at(importance)) << importance;
    }
  }
}

}  // namespace
