// The exact CPU form factors against Howell's closed forms, reciprocity, occlusion and
// conservation in a closed box. Meshes are mostly built here directly, so that these tests depend
// only on the code they test; one test goes through the real mesher.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "radiosity/common/errors.h"
#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/element_mesh_builder.h"

namespace rad {
namespace {

using glm::dvec3;
using Ids = std::vector<std::uint32_t>;
using test::MeshBuilder;
using test::opposed_rectangles;
using test::perpendicular_rectangles;
using test::RectanglePair;

// Measured errors go into the test report (--gtest_output=xml), to four significant digits.
void record(const char* key, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  ::testing::Test::RecordProperty(key, text);
}

double total_area(const ElementMesh& mesh, const Ids& ids) {
  double sum = 0.0;
  for (std::uint32_t id : ids) sum += mesh.area[id];
  return sum;
}

// F(from -> to) for two groups of elements: the area-weighted mean over `from` of the row sums
// restricted to `to`.
double group_form_factor(ReferenceFormFactors& factors, const ElementMesh& mesh, const Ids& from,
                         const Ids& to) {
  std::vector<bool> in_to(mesh.element_count(), false);
  for (std::uint32_t id : to) in_to[id] = true;
  FormFactorRow row;
  double weighted = 0.0;
  for (std::uint32_t shooter : from) {
    factors.compute_row(shooter, row);
    EXPECT_LE(row.sum(), 1.0 + 1e-9);
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      if (in_to[row.receivers[k]]) weighted += mesh.area[shooter] * row.factors[k];
    }
  }
  return weighted / total_area(mesh, from);
}

TEST(ReferenceFormFactors, OpposedSquaresMatchHowellC11) {
  struct Case {
    double a, b, c;
    int cells_first, cells_second;
  };
  double worst = 0.0;
  const Case cases[] = {{1, 1, 1, 1, 1},   {1, 1, 1, 1, 4}, {1, 1, 1, 3, 2},
                        {2, 1, 0.5, 1, 1}, {1, 3, 2, 2, 1}, {1, 1, 0.2, 2, 2}};
  for (const Case& test_case : cases) {
    const RectanglePair rectangles = opposed_rectangles(
        test_case.a, test_case.b, test_case.c, test_case.cells_first, test_case.cells_second);
    ReferenceFormFactors factors(rectangles.mesh);
    const double expected =
        test::parallel_opposed_rectangles(test_case.a, test_case.b, test_case.c);
    const double forward =
        group_form_factor(factors, rectangles.mesh, rectangles.first, rectangles.second);
    const double backward =
        group_form_factor(factors, rectangles.mesh, rectangles.second, rectangles.first);
    EXPECT_NEAR(forward, expected, 1e-4)
        << test_case.a << " x " << test_case.b << " at " << test_case.c << ", cells "
        << test_case.cells_first << "/" << test_case.cells_second;
    EXPECT_NEAR(backward, expected, 1e-4);
    worst = std::max({worst, std::abs(forward - expected), std::abs(backward - expected)});
  }
  record("c11_worst_error", worst);
}

TEST(ReferenceFormFactors, SquaresSharingAnEdgeMatchHowellC14) {
  struct Case {
    double edge, width, height;
    int cells_floor, cells_wall;
  };
  double worst = 0.0;
  const Case cases[] = {{1, 1, 1, 1, 1}, {1, 1, 1, 2, 3}, {1, 2, 1, 1, 1}, {2, 0.5, 1.5, 1, 2}};
  for (const Case& test_case : cases) {
    const RectanglePair rectangles =
        perpendicular_rectangles(test_case.edge, test_case.width, test_case.height,
                                 test_case.cells_floor, test_case.cells_wall);
    ReferenceFormFactors factors(rectangles.mesh);
    const double expected = test::perpendicular_rectangles_common_edge(
        test_case.edge, test_case.width, test_case.height);
    const double forward =
        group_form_factor(factors, rectangles.mesh, rectangles.first, rectangles.second);
    EXPECT_NEAR(forward, expected, 1e-4) << "edge " << test_case.edge << " width "
                                         << test_case.width << " height " << test_case.height;
    const double expected_back = test::perpendicular_rectangles_common_edge(
        test_case.edge, test_case.height, test_case.width);
    const double backward =
        group_form_factor(factors, rectangles.mesh, rectangles.second, rectangles.first);
    EXPECT_NEAR(backward, expected_back, 1e-4);
    worst = std::max({worst, std::abs(forward - expected), std::abs(backward - expected_back)});
  }
  record("c14_worst_error", worst);
}

// The same through the real mesher: a scene of two triangles per square, cut into elements of
// at most 0.3 with welded vertices.
TEST(ReferenceFormFactors, MeshedSceneMatchesHowell) {
  Scene scene;
  scene.materials.resize(1);
  auto add_square = [&](dvec3 origin, dvec3 u, dvec3 v) {
    for (const dvec3& corner :
         {origin, origin + u, origin + u + v, origin, origin + u + v, origin + v}) {
      scene.corner_position.push_back(corner);
    }
    scene.triangle_material.insert(scene.triangle_material.end(), {0u, 0u});
  };
  add_square(dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0));        // floor, facing +z
  add_square(dvec3(0, 0, 1), dvec3(0, 1, 0), dvec3(1, 0, 0));  // ceiling, facing -z
  add_square(dvec3(0), dvec3(0, 1, 0), dvec3(0, 0, 1));        // wall x = 0, facing +x
  MeshingOptions meshing;
  meshing.max_edge = 0.3;
  const ElementMesh mesh = mesh_scene(scene, meshing);
  // Scene triangles 0-1 are the floor, 2-3 the ceiling, 4-5 the wall.
  std::array<Ids, 3> surfaces;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    surfaces[mesh.element_source_triangle[e] / 2].push_back(e);
  }
  const Ids& floor = surfaces[0];
  const Ids& ceiling = surfaces[1];
  const Ids& wall = surfaces[2];
  ASSERT_GT(floor.size(), 8u);
  ReferenceFormFactors factors(mesh);
  const double opposed = group_form_factor(factors, mesh, floor, ceiling);
  const double perpendicular = group_form_factor(factors, mesh, floor, wall);
  EXPECT_NEAR(opposed, test::parallel_opposed_rectangles(1, 1, 1), 1e-4);
  EXPECT_NEAR(perpendicular, test::perpendicular_rectangles_common_edge(1, 1, 1), 1e-4);
  record("meshed_c11_error", std::abs(opposed - test::parallel_opposed_rectangles(1, 1, 1)));
  record("meshed_c14_error",
         std::abs(perpendicular - test::perpendicular_rectangles_common_edge(1, 1, 1)));
}

struct ReciprocityError {
  double relative = 0.0;  // |A_i F_ij - A_j F_ji| / max of the two
  std::uint32_t i = 0, j = 0;
};

// The pair that breaks reciprocity most, over all pairs that see each other; `pairs` counts them.
ReciprocityError worst_reciprocity_error(const ElementMesh& mesh, const ReferenceOptions& options,
                                         int& pairs) {
  ReferenceFormFactors factors(mesh, options);
  ReciprocityError worst;
  pairs = 0;
  for (std::uint32_t i = 0; i < mesh.element_count(); ++i) {
    for (std::uint32_t j = i + 1; j < mesh.element_count(); ++j) {
      const double forward = mesh.area[i] * factors.form_factor(i, j);
      const double backward = mesh.area[j] * factors.form_factor(j, i);
      if (forward == 0.0 && backward == 0.0) continue;
      ++pairs;
      const double relative = std::abs(forward - backward) / std::max(forward, backward);
      if (relative > worst.relative) worst = {relative, i, j};
    }
  }
  return worst;
}

// A floor and a wall meeting at an edge, and a tilted triangle beyond them that nothing hides.
ElementMesh corner_and_triangle(bool with_blocker) {
  MeshBuilder builder;
  builder.add_quad(dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0), 2);
  builder.add_quad(dvec3(0), dvec3(0, 1, 0), dvec3(0, 0, 1), 2);
  builder.add_triangle(dvec3(1.2, 0.1, 1.3), dvec3(1.4, 0.9, 0.8), dvec3(2.1, 0.3, 1.5));
  if (with_blocker) {
    builder.add_triangle(dvec3(0.3, 0.3, 0.05), dvec3(0.5, 0.4, 0.6), dvec3(0.4, 0.8, 0.3));
  }
  return builder.finish();
}

TEST(ReferenceFormFactors, AreReciprocal) {
  int pairs = 0;
  const double worst = worst_reciprocity_error(corner_and_triangle(false), {}, pairs).relative;
  EXPECT_LT(worst, 1e-4);
  EXPECT_GE(pairs, 40);
  record("reciprocity_worst_relative_error", worst);
}

// With a blocker, reciprocity holds only as well as the shadow rays sample the penumbra, and gets
// better with more of them.
TEST(ReferenceFormFactors, AreReciprocalUpToVisibilitySampling) {
  const ElementMesh mesh = corner_and_triangle(true);
  int pairs = 0;
  const ReciprocityError coarse = worst_reciprocity_error(mesh, {}, pairs);
  EXPECT_LT(coarse.relative, 0.02);
  EXPECT_GE(pairs, 50);
  ReferenceOptions fine;
  fine.visibility_samples = 64;
  fine.penumbra_subdivisions = 4;
  fine.penumbra_refinement_depth = 3;
  const ReferenceFormFactors factors(mesh, fine);
  const double forward = mesh.area[coarse.i] * factors.form_factor(coarse.i, coarse.j);
  const double backward = mesh.area[coarse.j] * factors.form_factor(coarse.j, coarse.i);
  const double finer = std::abs(forward - backward) / std::max(forward, backward);
  EXPECT_LT(finer, 0.5 * coarse.relative);
  record("occluded_reciprocity_default", coarse.relative);
  record("occluded_reciprocity_fine_same_pair", finer);
}

TEST(ReferenceFormFactors, RowsSkipTheShooterAndWhatFacesAway) {
  MeshBuilder builder;
  const Ids floor = builder.add_quad(dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0), 2);
  const std::uint32_t facing = builder.add_triangle(dvec3(0, 0, 1), dvec3(0, 1, 1), dvec3(1, 0, 1));
  const std::uint32_t turned_away =
      builder.add_triangle(dvec3(0, 0, 2), dvec3(1, 0, 2), dvec3(0, 1, 2));
  const std::uint32_t below =
      builder.add_triangle(dvec3(0, 0, -1), dvec3(0, 1, -1), dvec3(1, 0, -1));
  const ElementMesh mesh = builder.finish();
  ReferenceFormFactors factors(mesh);
  EXPECT_EQ(factors.traits().name, "reference");
  FormFactorRow row;
  factors.compute_row(floor[0], row);
  EXPECT_EQ(factors.rows_computed(), 1u);
  EXPECT_EQ(row.receivers, Ids{facing});  // coplanar floor, the back of one and one below: none
  EXPECT_GT(row.factors[0], 0.05);
  EXPECT_EQ(factors.form_factor(floor[0], turned_away), 0.0);
  EXPECT_EQ(factors.form_factor(floor[0], below), 0.0);
  EXPECT_EQ(factors.form_factor(floor[0], floor[0]), 0.0);
  factors.compute_row(facing, row);
  EXPECT_EQ(factors.rows_computed(), 2u);
  EXPECT_EQ(row.receivers, floor);
}

// Unit squares two apart and a blocker square halfway. A blocker covering x < 0.5 blocks
// exactly half of the exchange: reflecting x -> 1 - x swaps blocked and open rays.
TEST(ReferenceFormFactors, BlockersReduceTheFormFactor) {
  const double open = test::parallel_opposed_rectangles(1, 1, 2);
  auto with_blocker = [](double blocker_width) {
    MeshBuilder builder;
    const Ids bottom = builder.add_quad(dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0), 2);
    const Ids top = builder.add_quad(dvec3(0, 0, 2), dvec3(0, 1, 0), dvec3(1, 0, 0), 2);
    builder.add_quad(dvec3(-2, -2, 1), dvec3(blocker_width, 0, 0), dvec3(0, 5, 0), 1);
    const ElementMesh mesh = builder.finish();
    ReferenceFormFactors factors(mesh);
    return group_form_factor(factors, mesh, bottom, top);
  };
  EXPECT_EQ(with_blocker(5.0), 0.0);
  const double half = with_blocker(2.5);
  EXPECT_GT(half, 0.49 * open);
  EXPECT_LT(half, 0.51 * open);
  record("half_blocked_ratio", half / open);
  EXPECT_NEAR(with_blocker(0.5), open, 1e-4);  // ends at x = -1.5, outside every segment
}

// The six faces of the box [low, low + size], facing in or out, each cut into cells x cells.
void add_box(MeshBuilder& builder, dvec3 low, dvec3 size, int cells, bool facing_in) {
  const dvec3 x(size.x, 0, 0), y(0, size.y, 0), z(0, 0, size.z);
  // Each face as (corner, u, v) with u x v pointing into the box.
  const dvec3 faces[6][3] = {{low, x, y},     {low + z, y, x}, {low, z, x},
                             {low + y, x, z}, {low, y, z},     {low + x, z, y}};
  for (const auto& [corner, u, v] : faces) {
    if (facing_in) {
      builder.add_quad(corner, u, v, cells);
    } else {
      builder.add_quad(corner, v, u, cells);
    }
  }
}

struct RowSumErrors {
  double worst = 0.0;  // of |row sum - 1| over every shooter
  double mean = 0.0;
};

RowSumErrors row_sum_errors(const ElementMesh& mesh) {
  ReferenceFormFactors factors(mesh);
  FormFactorRow row;
  RowSumErrors errors;
  for (std::uint32_t shooter = 0; shooter < mesh.element_count(); ++shooter) {
    factors.compute_row(shooter, row);
    const double error = std::abs(row.sum() - 1.0);
    errors.worst = std::max(errors.worst, error);
    errors.mean += error / mesh.element_count();
  }
  return errors;
}

// Inside a closed box every shooter's row sums to 1. With a block floating inside (whose outer
// faces see only the room) that holds as well as the shadow rays resolve the shadows; the floor
// under the block, which sees the room through a thin gap, is the hardest row.
TEST(ReferenceFormFactors, RowsInsideAClosedBoxSumToOne) {
  MeshBuilder empty_room;
  add_box(empty_room, dvec3(0), dvec3(1.2, 1, 0.8), 2, true);
  const RowSumErrors empty = row_sum_errors(empty_room.finish());
  EXPECT_LT(empty.worst, 1e-6);
  record("closed_box_worst_row_error", empty.worst);

  MeshBuilder furnished_room;
  add_box(furnished_room, dvec3(0), dvec3(1.2, 1, 0.8), 2, true);
  add_box(furnished_room, dvec3(0.3, 0.4, 0.1), dvec3(0.4, 0.3, 0.4), 1, false);
  const RowSumErrors furnished = row_sum_errors(furnished_room.finish());
  EXPECT_LT(furnished.worst, 2e-3);
  EXPECT_LT(furnished.mean, 3e-4);
  record("closed_box_with_block_worst_row_error", furnished.worst);
  record("closed_box_with_block_mean_row_error", furnished.mean);
}

TEST(ReferenceFormFactors, RefuseSurfacesTheyCannotLight) {
  // They light fronts only, through opaque surfaces only: a two-sided or a transmissive element
  // gets one clear error rather than a silently wrong row.
  MeshBuilder box;
  add_box(box, dvec3(0), dvec3(1.0), 1, true);
  ElementMesh opaque = box.finish();
  EXPECT_NO_THROW(ReferenceFormFactors{opaque});
  ElementMesh glass = opaque;
  glass.transmittance.assign(glass.element_count(), dvec3(0.0));
  glass.transmittance[0] = dvec3(0.5);
  EXPECT_THROW(ReferenceFormFactors{glass}, InputError);
  ElementMesh two_sided = opaque;
  two_sided.back_element = {0};
  two_sided.element_back.assign(two_sided.element_count(), ElementMesh::kNoBack);
  two_sided.element_back[0] = 0;
  EXPECT_THROW(ReferenceFormFactors{two_sided}, InputError);
}

TEST(ReferenceFormFactors, ThreadCountDoesNotChangeResults) {
  const ElementMesh mesh = corner_and_triangle(true);
  ReferenceOptions one_thread;
  one_thread.threads = 1;
  ReferenceOptions three_threads;
  three_threads.threads = 3;
  ReferenceFormFactors single(mesh, one_thread), several(mesh, three_threads);
  FormFactorRow a, b;
  for (std::uint32_t shooter = 0; shooter < mesh.element_count(); ++shooter) {
    single.compute_row(shooter, a);
    several.compute_row(shooter, b);
    EXPECT_EQ(a.receivers, b.receivers);
    EXPECT_EQ(a.factors, b.factors);  // bit for bit
  }
}

// Surfaces much closer than their size: the integrand over the shooter varies on the scale of
// the distance, and only the near-field refinement resolves it.
TEST(ReferenceFormFactors, NearFieldRefinementResolvesCloseSurfaces) {
  struct Case {
    const char* name;
    RectanglePair rectangles;
    double expected;
  };
  const Case cases[] = {{"close_c11_error", opposed_rectangles(1, 1, 0.05, 1, 1),
                         test::parallel_opposed_rectangles(1, 1, 0.05)},
                        {"low_wall_c14_error", perpendicular_rectangles(1, 1, 0.02, 1, 1),
                         test::perpendicular_rectangles_common_edge(1, 1, 0.02)}};
  ReferenceOptions unrefined;
  unrefined.max_refinement_depth = 0;
  for (const Case& test_case : cases) {
    const RectanglePair& pair = test_case.rectangles;
    ReferenceFormFactors refined_factors(pair.mesh), unrefined_factors(pair.mesh, unrefined);
    const double refined = group_form_factor(refined_factors, pair.mesh, pair.first, pair.second);
    const double crude = group_form_factor(unrefined_factors, pair.mesh, pair.first, pair.second);
    EXPECT_NEAR(refined, test_case.expected, 1e-6) << test_case.name;
    EXPECT_GT(std::abs(crude - test_case.expected), 1e-3) << test_case.name;  // what it is for
    record(test_case.name, std::abs(refined - test_case.expected));
  }
}

TEST(ReferenceFormFactors, FinerShooterRulesAgree) {
  const RectanglePair rectangles = opposed_rectangles(1, 1, 0.3, 1, 1);
  ReferenceOptions fine;
  fine.shooter_points = 112;
  fine.visibility_samples = 1;
  ReferenceFormFactors coarse_factors(rectangles.mesh), fine_factors(rectangles.mesh, fine);
  const double expected = test::parallel_opposed_rectangles(1, 1, 0.3);
  EXPECT_NEAR(group_form_factor(fine_factors, rectangles.mesh, rectangles.first, rectangles.second),
              expected, 1e-5);
  EXPECT_NEAR(
      group_form_factor(coarse_factors, rectangles.mesh, rectangles.first, rectangles.second),
      expected, 1e-4);
}

}  // namespace
}  // namespace rad
