// Form factors taken at the receivers (receiver_side.h), against a source that aliases the way a
// hemicube does: each receiver's share measured from the shooter's centre, some a good deal too
// large or too small, some missed altogether, and the row scaled to what a closed scene's row
// sums to, 1. Such rows sum right and break reciprocity; the columns, which a shooting solver
// needs, are what receiver-side factors restore.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/form_factors/near_field.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/form_factors/receiver_side.h"
#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/counting_source.h"
#include "tests/support/furnace_rows.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// A stand-in for a coarse hemicube: F from the shooter's centre to each receiver facing it
// (nothing in these scenes hides one receiver from another), off by up to 40% either way, every
// seventh receiver or so dropped, the row scaled to 1. Its pixels are as large as the scene, so
// to the decorator every receiver is too small for its measure to say how much was seen.
class AliasedSource final : public rad::test::CountingSource {
 public:
  explicit AliasedSource(const rad::ElementMesh& mesh) : CountingSource("aliased"), mesh_(mesh) {
    traits_.pixel_factor = 1.0;
  }

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    const dvec3 centre = mesh_.patch_centroid[shooter];
    const dvec3 normal = mesh_.patch_normal[shooter];
    double sum = 0.0;
    for (std::uint32_t e = 0; e < mesh_.element_count(); ++e) {
      if (e == shooter || glm::dot(mesh_.normal[e], centre - mesh_.centroid[e]) <= 0.0) continue;
      const std::array<dvec3, 3> to{mesh_.corner(e, 0), mesh_.corner(e, 1), mesh_.corner(e, 2)};
      if (glm::dot(mesh_.centroid[e] - centre, normal) <= 0.0) continue;
      // A fixed pseudo-random pick per pair.
      const std::uint32_t hash = (shooter * 2654435761u) ^ (e * 40503u + 12345u);
      if (hash % 7 == 0) continue;
      const double jitter = 1.0 + 0.4 * (double(hash % 1000) / 500.0 - 1.0);
      const double factor = jitter * rad::point_to_polygon_form_factor(centre, normal, to);
      if (!(factor > 0.0)) continue;
      row.receivers.push_back(e);
      row.factors.push_back(factor);
      sum += factor;
    }
    for (double& factor : row.factors) factor /= sum;
  }
  const rad::ElementMesh& mesh_;
};

// The closed furnace (rho 0.9, E 1: B = 10) with faces of cells x cells quads, one element per
// triangle, each its own patch.
rad::ElementMesh furnace(int cells) {
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {rad::test::add_material(scene, "furnace", dvec3(0.9))}, cells);
  rad::MeshingOptions meshing;
  meshing.max_edge = 1.5 / cells;
  meshing.gather_patches = false;
  rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  for (auto& emission : mesh.emission) emission = dvec3(1.0);
  return mesh;
}

std::vector<rad::FormFactorRow> all_rows(const rad::ElementMesh& mesh,
                                         rad::FormFactorSource& source, double importance) {
  std::vector<rad::FormFactorRow> rows(mesh.patch_count());
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    source.compute_rows(std::span(&p, 1), std::span(&rows[p], 1), std::span(&importance, 1));
  }
  return rows;
}

TEST(ReceiverSide, AliasedRowsGiveTheFurnaceOnEveryElement) {
  const rad::ElementMesh mesh = furnace(6);  // 432 elements
  AliasedSource aliased(mesh);
  rad::NearFieldCorrection near_field(mesh, aliased);
  const double aliased_error =
      rad::test::worst_shot_furnace_error(mesh, all_rows(mesh, near_field, 0.0));
  // Without: the columns scatter as the aliasing does (measured 30%).
  EXPECT_GT(aliased_error, 0.05);

  rad::ReceiverSideOptions options;
  options.weak_rows = true;
  rad::ReceiverSideFormFactors receiver_side(mesh, near_field, &near_field.coincident_faces(),
                                             options);
  // Weak shots: the source's visibility, its missed receivers found again (rings of neighbours).
  const std::vector<rad::FormFactorRow> weak = all_rows(mesh, receiver_side, 0.0);
  // Measured 0.23%, the point rule's error at 432 elements.
  EXPECT_LT(rad::test::worst_shot_furnace_error(mesh, weak), 5e-3);
  EXPECT_EQ(receiver_side.rows_with_rays(), 0u);
  for (const rad::FormFactorRow& row : weak) EXPECT_LE(row.sum(), 1.0 + 1e-12);

  // Strong shots: every row afresh with shadow rays.
  const std::vector<rad::FormFactorRow> strong = all_rows(mesh, receiver_side, 1.0);
  EXPECT_EQ(receiver_side.rows_with_rays(), mesh.patch_count());
  // Measured 3e-5.
  EXPECT_LT(rad::test::worst_shot_furnace_error(mesh, strong), 1e-3);
  for (const rad::FormFactorRow& row : strong) EXPECT_LE(row.sum(), 1.0 + 1e-12);
}

TEST(ReceiverSide, ShadowRaysFollowTheExactFactorsUnderABlocker) {
  // A unit floor of 8 x 8 quads, a small light facing down 1 above it, and a square 0.3 across
  // halfway between, facing both ways: an umbra, a penumbra and open floor.
  rad::Scene scene;
  const auto white = rad::test::add_material(scene, "white", dvec3(0.5));
  const auto light = rad::test::add_material(scene, "light", dvec3(0.0), dvec3(1.0));
  rad::test::add_grid_quad(scene, dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0),
                           white, 8);
  rad::test::add_quad(scene, dvec3(0.45, 0.45, 1), dvec3(0.45, 0.55, 1), dvec3(0.55, 0.55, 1),
                      dvec3(0.55, 0.45, 1), light);
  rad::test::add_quad(scene, dvec3(0.35, 0.35, 0.5), dvec3(0.65, 0.35, 0.5), dvec3(0.65, 0.65, 0.5),
                      dvec3(0.35, 0.65, 0.5), white);
  rad::test::add_quad(scene, dvec3(0.35, 0.35, 0.5), dvec3(0.35, 0.65, 0.5), dvec3(0.65, 0.65, 0.5),
                      dvec3(0.65, 0.35, 0.5), white);
  rad::MeshingOptions meshing;
  meshing.max_edge = 0.2;
  meshing.gather_patches = false;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  ASSERT_TRUE(mesh.single_level());
  std::uint32_t shooter = 0;
  while (mesh.emission[shooter].x == 0.0) ++shooter;

  rad::ReferenceFormFactors exact(mesh);
  rad::FormFactorRow reference, row;
  exact.compute_row(shooter, reference);
  std::vector<double> by_element(mesh.element_count(), 0.0);
  for (std::size_t k = 0; k < reference.receivers.size(); ++k) {
    by_element[reference.receivers[k]] = reference.factors[k];
  }
  rad::ReceiverSideFormFactors receiver_side(mesh, exact);
  const double importance = 1.0;
  receiver_side.compute_rows(std::span(&shooter, 1), std::span(&row, 1), std::span(&importance, 1));
  ASSERT_EQ(receiver_side.rows_with_rays(), 1u);
  double floor_exact = 0.0, floor_rays = 0.0, worst_lit = 0.0;
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    const std::uint32_t e = row.receivers[k];
    if (mesh.centroid[e].z != 0.0) continue;
    floor_exact += by_element[e];
    floor_rays += row.factors[k];
    // The umbra is dark in both.
    if (by_element[e] == 0.0) {
      EXPECT_EQ(row.factors[k], 0.0) << e;
    }
  }
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    const dvec3 c = mesh.centroid[e];
    // Floor elements well outside the blocker's penumbra see the whole light.
    if (c.z == 0.0 && (std::abs(c.x - 0.5) > 0.4 || std::abs(c.y - 0.5) > 0.4)) {
      const auto found = std::find(row.receivers.begin(), row.receivers.end(), e);
      ASSERT_NE(found, row.receivers.end()) << e;
      const double rays = row.factors[static_cast<std::size_t>(found - row.receivers.begin())];
      worst_lit = std::max(worst_lit, std::abs(rays / by_element[e] - 1.0));
    }
  }
  // Measured 6e-9 (both exact there) and 0.17% (the penumbra's rays).
  EXPECT_LT(worst_lit, 1e-6);
  // The floor's share of the light, penumbra included.
  EXPECT_NEAR(floor_rays / floor_exact, 1.0, 0.01);
}

// A source whose rows are empty: rows with shadow rays keep only its `blocked`.
class EmptySource final : public rad::test::CountingSource {
 public:
  EmptySource() : CountingSource("empty") {}

 private:
  void fill_row(std::uint32_t, double, rad::FormFactorRow&) override {}
};

TEST(ReceiverSide, AGatheredPatchIsItsOutlineFarAndItsPiecesNear) {
  // A panel 0.4 across facing down 1 above a unit floor, cut into hundreds of small triangles
  // and gathered into one patch: flat, then a roof of two halves 10 degrees apart. A wall
  // stands under one of its edges. Far receivers take the point rule at their Gauss points over
  // the patch's outline, which must be what the panel's own rectangles give; receivers near it
  // take the pieces near them area to area, which must come to the panel's exact area-to-area
  // factor.
  for (const double tilt_degrees : {0.0, 5.0}) {
    const double rise = 0.2 * std::tan(tilt_degrees * std::numbers::pi / 180.0);
    const dvec3 a(0.3, 0.3, 1.0), b(0.3, 0.5, 1.0 + rise), c(0.7, 0.5, 1.0 + rise),
        d(0.7, 0.3, 1.0), e(0.3, 0.7, 1.0), f(0.7, 0.7, 1.0);
    // Facing down: the halves a-b-c-d and b-e-f-c.
    const std::vector<std::array<dvec3, 4>> rectangles = {{a, b, c, d}, {b, e, f, c}};
    rad::Scene scene;
    const auto white = rad::test::add_material(scene, "white", dvec3(0.5));
    const auto panel = rad::test::add_material(scene, "panel", dvec3(0.5));
    rad::test::add_grid_quad(scene, dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0),
                             white, 8);
    for (const auto& r : rectangles)
      rad::test::add_grid_quad(scene, r[0], r[1], r[2], r[3], panel, 8);
    rad::test::add_grid_quad(scene, dvec3(0.3, 0.3, 0.6), dvec3(0.3, 0.7, 0.6),
                             dvec3(0.3, 0.7, 1.0), dvec3(0.3, 0.3, 1.0), white, 4);
    rad::MeshingOptions meshing;
    meshing.max_edge = 0.2;
    meshing.patch_max_edge = 0.6;
    const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
    std::uint32_t shooter = 0;
    while (shooter < mesh.patch_count() && !(mesh.patch_normal[shooter].z < -0.9)) ++shooter;
    ASSERT_LT(shooter, mesh.patch_count());
    ASSERT_TRUE(mesh.gathered(shooter));
    ASSERT_EQ(mesh.patch_first_element[shooter + 1] - mesh.patch_first_element[shooter], 256u)
        << "the whole panel, more than the 64 pieces that used to be left to the inner source";

    EmptySource empty;
    rad::ReceiverSideFormFactors receiver_side(mesh, empty);
    rad::FormFactorRow row;
    const double importance = 1.0;
    receiver_side.compute_rows(std::span(&shooter, 1), std::span(&row, 1),
                               std::span(&importance, 1));
    ASSERT_EQ(receiver_side.rows_with_rays(), 1u);
    std::vector<double> by_element(mesh.element_count(), 0.0);
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      by_element[row.receivers[k]] = row.factors[k];
    }
    double panel_area = 0.0;
    std::vector<std::array<dvec3, 3>> halves;
    for (const auto& r : rectangles) {
      halves.push_back({r[0], r[1], r[2]});
      halves.push_back({r[0], r[2], r[3]});
      panel_area += glm::length(glm::cross(r[1] - r[0], r[3] - r[0]));
    }
    double worst_far = 0.0, worst_near = 0.0;
    int far = 0, near = 0;
    for (std::uint32_t r = 0; r < mesh.element_count(); ++r) {
      if (mesh.element_patch[r] == shooter) continue;
      const std::array<dvec3, 3> from{mesh.corner(r, 0), mesh.corner(r, 1), mesh.corner(r, 2)};
      const dvec3 n = mesh.normal[r];
      // The wall's shadow falls on the floor on its far side.
      if (n.z > 0.9 && std::min({from[0].x, from[1].x, from[2].x}) < 0.3 - 1e-9) continue;
      double expected = 0.0;
      if (n.z > 0.9) {
        // The floor, far: the 7-point rule over the panel's own rectangles.
        for (const rad::TrianglePoint& g : rad::kGauss7) {
          const dvec3 point =
              g.barycentric.x * from[0] + g.barycentric.y * from[1] + g.barycentric.z * from[2];
          for (const auto& half : halves) {
            expected += g.weight * rad::point_to_triangle_above(point, n, half);
          }
        }
      } else {
        // The wall, near: exact area to area.
        for (const auto& half : halves) {
          const dvec3 normal = glm::normalize(glm::cross(half[1] - half[0], half[2] - half[0]));
          expected += rad::triangle_form_factor(from, n, half, normal);
        }
      }
      expected *= mesh.area[r] / panel_area;
      ASSERT_GT(expected, 0.0) << r;
      const double error = std::abs(by_element[r] / expected - 1.0);
      if (n.z > 0.9) {
        worst_far = std::max(worst_far, error);
        ++far;
      } else {
        worst_near = std::max(worst_near, error);
        ++near;
      }
    }
    EXPECT_EQ(far, 80);
    EXPECT_EQ(near, 32);
    // Measured 2e-15 (rounding) and 4e-6 flat, 4e-5 as a roof (the point rule's, from the
    // pieces farther than near_reach from the wall's elements).
    EXPECT_LT(worst_far, 1e-12) << tilt_degrees << " degrees";
    EXPECT_LT(worst_near, 1e-3) << tilt_degrees << " degrees";
  }
}

}  // namespace
