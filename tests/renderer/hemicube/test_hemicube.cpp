// The GPU hemicube against closed-form form factors, with tolerances that tighten as the
// resolution grows; leaks, culling and one-sidedness.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/common/errors.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "renderer/hemicube/hemicube.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/gl_test_context.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;
using rad::test::add_material;
using rad::test::add_quad;
using rad::test::add_square_z;

// F(A -> B) for whole surfaces meshed into elements: the area-weighted mean over A's elements
// of each element's hemicube row summed over B's elements. Surfaces are told apart by material.
double surface_form_factor(const rad::ElementMesh& mesh, rad::gl::Hemicube& hemicube,
                           std::uint32_t from_material, std::uint32_t to_material) {
  rad::FormFactorRow row;
  double weighted = 0.0, area = 0.0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.element_material[e] != from_material) continue;
    hemicube.compute_row(e, row);
    double to_surface = 0.0;
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      if (mesh.element_material[row.receivers[k]] == to_material) to_surface += row.factors[k];
    }
    weighted += mesh.area[e] * to_surface;
    area += mesh.area[e];
  }
  return weighted / area;
}

rad::ElementMesh mesh_with_edge(const rad::Scene& scene, double max_edge) {
  rad::MeshingOptions options;
  options.max_edge = max_edge;
  return rad::mesh_scene(scene, options);
}

// A closed grey box, 1 x 0.7 x 1.3, in elements of at most 0.2.
rad::ElementMesh closed_box_mesh() {
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0, 0.7, 1.3),
                            {add_material(scene, "wall", dvec3(0.5))});
  return mesh_with_edge(scene, 0.2);
}

class HemicubeTest : public testing::Test {
 protected:
  void SetUp() override { rad::test::shared_gl_context(); }
};

TEST_F(HemicubeTest, RefusesResolutionsOutsideTheRange) {
  rad::Scene scene;
  add_square_z(scene, 0.0, true, add_material(scene, "floor", dvec3(0.5)));
  const auto mesh = mesh_with_edge(scene, 1.0);
  for (int n : {8, 15, 1025}) {
    rad::gl::HemicubeOptions options;
    options.resolution = n;
    EXPECT_THROW(rad::gl::Hemicube(mesh, options), rad::InputError) << n;
  }
}

struct ResolutionTolerance {
  int resolution;
  double tolerance;  // relative
  friend void PrintTo(const ResolutionTolerance& p, std::ostream* os) {
    *os << "N=" << p.resolution << " tolerance " << p.tolerance;
  }
};

class HemicubeAgainstClosedForms : public HemicubeTest,
                                   public testing::WithParamInterface<ResolutionTolerance> {
 protected:
  // F(from -> to) measured by the hemicube at this test's resolution, relative to `expected`.
  double relative(const rad::Scene& scene, double max_edge, std::uint32_t from, std::uint32_t to,
                  double expected) const {
    const auto mesh = mesh_with_edge(scene, max_edge);
    rad::gl::HemicubeOptions options;
    options.resolution = GetParam().resolution;
    rad::gl::Hemicube hemicube(mesh, options);
    return surface_form_factor(mesh, hemicube, from, to) / expected;
  }
};

TEST_P(HemicubeAgainstClosedForms, ParallelOpposedSquares) {
  // Howell C-11: unit squares one apart.
  rad::Scene scene;
  const auto bottom = add_material(scene, "bottom", dvec3(0.5));
  const auto top = add_material(scene, "top", dvec3(0.5));
  add_square_z(scene, 0.0, true, bottom);
  add_square_z(scene, 1.0, false, top);
  EXPECT_NEAR(
      relative(scene, 0.09, bottom, top, rad::test::parallel_opposed_rectangles(1.0, 1.0, 1.0)),
      1.0, GetParam().tolerance);
}

TEST_P(HemicubeAgainstClosedForms, PerpendicularSquaresSharingAnEdge) {
  // Howell C-14: unit squares meeting at 90 degrees along the x axis.
  rad::Scene scene;
  const auto floor = add_material(scene, "floor", dvec3(0.5));
  const auto wall = add_material(scene, "wall", dvec3(0.5));
  add_square_z(scene, 0.0, true, floor);
  add_quad(scene, {0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, wall);  // y = 0, facing +y
  EXPECT_NEAR(relative(scene, 0.09, floor, wall,
                       rad::test::perpendicular_rectangles_common_edge(1.0, 1.0, 1.0)),
              1.0, GetParam().tolerance);
}

TEST_P(HemicubeAgainstClosedForms, DifferentialAreaToParallelRectangle) {
  // Howell B-3: a tiny shooter under the centre of a 2 x 3 rectangle at height 1.
  rad::Scene scene;
  const auto dot = add_material(scene, "dot", dvec3(0.5));
  const auto plate = add_material(scene, "plate", dvec3(0.5));
  const double s = 1e-3;
  rad::test::add_triangle(scene, {-s, -s, 0}, {2 * s, -s, 0}, {-s, 2 * s, 0}, dot);  // centroid 0
  add_quad(scene, {-1, -1.5, 1}, {-1, 1.5, 1}, {1, 1.5, 1}, {1, -1.5, 1}, plate);
  EXPECT_NEAR(relative(scene, 0.5, dot, plate,
                       rad::test::differential_to_parallel_rectangle_centered(2.0, 3.0, 1.0)),
              1.0, GetParam().tolerance);
}

TEST_P(HemicubeAgainstClosedForms, DifferentialAreaToCoaxialDisk) {
  // Howell B-12 on the axis, the disk a 96-gon: compared with the 96-gon's exact value, and
  // that with the disk's closed form.
  rad::Scene scene;
  const auto dot = add_material(scene, "dot", dvec3(0.5));
  const auto disk = add_material(scene, "disk", dvec3(0.5));
  const double s = 1e-3, radius = 0.8, height = 0.6;
  rad::test::add_triangle(scene, {-s, -s, 0}, {2 * s, -s, 0}, {-s, 2 * s, 0}, dot);
  std::vector<dvec3> polygon;
  const int sides = 96;
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    polygon.push_back({radius * std::cos(angle), radius * std::sin(angle), height});
  }
  for (int k = 0; k < sides; ++k) {
    // Wound clockwise seen from above, so the fan faces down at the shooter.
    rad::test::add_triangle(scene, {0, 0, height}, polygon[(k + 1) % sides], polygon[k], disk);
  }
  const double polygon_exact =
      rad::point_to_polygon_form_factor(dvec3(0.0), dvec3(0, 0, 1), polygon);
  EXPECT_NEAR(polygon_exact / rad::test::differential_to_coaxial_disk(radius, height), 1.0, 1e-3);
  EXPECT_NEAR(relative(scene, 1.0, dot, disk, polygon_exact), 1.0, GetParam().tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Resolutions, HemicubeAgainstClosedForms,
    testing::Values(ResolutionTolerance{32, 0.015}, ResolutionTolerance{64, 0.008},
                    ResolutionTolerance{128, 0.004}, ResolutionTolerance{256, 0.002}),
    [](const auto& info) { return "N" + std::to_string(info.param.resolution); });

TEST_F(HemicubeTest, NothingLeaksOutOfAClosedBox) {
  // Every hemicube pixel inside a closed box sees a wall, corners and junctions included, so
  // each row sums to exactly the table's sum: 1.
  const auto mesh = closed_box_mesh();
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  rad::gl::Hemicube hemicube(mesh, options);
  rad::FormFactorRow row;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    hemicube.compute_row(e, row);
    ASSERT_NEAR(row.sum(), 1.0, 1e-9) << "element " << e << " at " << mesh.centroid[e].x << ","
                                      << mesh.centroid[e].y << "," << mesh.centroid[e].z;
    for (std::uint32_t receiver : row.receivers) {
      ASSERT_NE(receiver, e) << "an element never sees itself";
      const bool coplanar =
          glm::dot(mesh.normal[receiver], mesh.normal[e]) > 0.999 &&
          std::abs(glm::dot(mesh.centroid[receiver] - mesh.centroid[e], mesh.normal[e])) < 1e-9;
      ASSERT_FALSE(coplanar) << "no neighbour in the shooter's own plane receives";
    }
  }
  EXPECT_EQ(hemicube.rows_computed(), mesh.element_count());
}

TEST(ItemVertices, EveryElementEndsWithAVertexOfItsOwnThatCarriesItsItem) {
  // The item shaders write the provoking (last) vertex's item: each element's must be its own,
  // at one of its own corners, with its front unchanged.
  const auto mesh = closed_box_mesh();
  std::vector<glm::vec3> welded;
  for (const dvec3& p : mesh.vertex_position) welded.emplace_back(p);
  const rad::gl::ItemVertices vertices = rad::gl::item_vertices(welded, mesh.element_vertices);
  ASSERT_EQ(vertices.corners.size(), mesh.element_count());
  ASSERT_EQ(vertices.items.size(), vertices.positions.size());
  // The welded vertices first, unchanged, so that the mesh's own indices still draw depths.
  ASSERT_GE(vertices.positions.size(), welded.size());
  for (std::size_t v = 0; v < welded.size(); ++v) ASSERT_EQ(vertices.positions[v], welded[v]);
  std::size_t copies = 0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    const auto& own = vertices.corners[e];
    ASSERT_EQ(vertices.items[own[2]], e + 1) << "element " << e;
    // The same corners in the same turn (the same front), whichever comes last.
    const auto& corners = mesh.element_vertices[e];
    int turn = 0;
    while (turn < 3 && vertices.positions[own[2]] != welded[corners[turn]]) ++turn;
    ASSERT_LT(turn, 3) << "element " << e;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(vertices.positions[own[k]], welded[corners[(turn + 1 + k) % 3]]) << "element " << e;
    }
    if (own[2] >= welded.size()) ++copies;
  }
  // A copy only where all three corners were taken. Each element needs a vertex of its own, so
  // at least elements - welded copies; taking corners greedily in element order stays close.
  EXPECT_EQ(vertices.positions.size(), welded.size() + copies);
  // (Here 366 copies for 896 elements on 534 vertices; a million-triangle model takes 496,093
  // where 495,917 is the least.)
  EXPECT_GE(copies, mesh.element_count() - welded.size());
  EXPECT_LE(copies, mesh.element_count() - welded.size() + mesh.element_count() / 100);
}

TEST_F(HemicubeTest, BacksBlockLightButReceiveNone) {
  rad::Scene scene;
  const auto floor = add_material(scene, "floor", dvec3(0.5));
  const auto blocker = add_material(scene, "blocker", dvec3(0.5));
  const auto ceiling = add_material(scene, "ceiling", dvec3(0.5));
  add_square_z(scene, 0.0, true, floor);
  rad::test::add_square_z(scene, 0.5, true, blocker, 1.0);  // faces up: its back to the floor
  add_square_z(scene, 1.0, false, ceiling);
  const auto mesh = mesh_with_edge(scene, 0.25);
  rad::gl::Hemicube hemicube(mesh, {});
  EXPECT_EQ(surface_form_factor(mesh, hemicube, floor, blocker), 0.0);
  EXPECT_EQ(surface_form_factor(mesh, hemicube, floor, ceiling), 0.0);
}

TEST_F(HemicubeTest, DrawsEachTriangleOnlyWhereItCanBeSeen) {
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {add_material(scene, "wall", dvec3(0.5))});
  const auto mesh = mesh_with_edge(scene, 0.25);
  rad::gl::Hemicube hemicube(mesh, {});
  rad::FormFactorRow row;
  // A shooter in the middle of the floor: the floor (1/6 of the elements) lies in its plane
  // and is never drawn; the ceiling only in the top face, each wall mostly in one side face.
  std::uint32_t middle = 0;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.normal[e].z > 0.5 && glm::length(mesh.centroid[e] - dvec3(0.5, 0.5, 0.0)) <
                                      glm::length(mesh.centroid[middle] - dvec3(0.5, 0.5, 0.0))) {
      middle = e;
    }
  }
  ASSERT_GT(mesh.normal[middle].z, 0.5);
  hemicube.compute_row(middle, row);
  const std::size_t visible = mesh.element_count() * 5 / 6;
  EXPECT_GE(hemicube.last_drawn_triangles(), visible);
  EXPECT_LT(hemicube.last_drawn_triangles(), visible * 3 / 2);
  EXPECT_NEAR(row.sum(), 1.0, 1e-9);
}

TEST_F(HemicubeTest, RandomRotationKeepsTheAnswer) {
  rad::Scene scene;
  const auto bottom = add_material(scene, "bottom", dvec3(0.5));
  const auto top = add_material(scene, "top", dvec3(0.5));
  add_square_z(scene, 0.0, true, bottom);
  add_square_z(scene, 1.0, false, top);
  const auto mesh = mesh_with_edge(scene, 0.09);
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.random_rotation = true;
  rad::gl::Hemicube hemicube(mesh, options);
  const double expected = rad::test::parallel_opposed_rectangles(1.0, 1.0, 1.0);
  EXPECT_NEAR(surface_form_factor(mesh, hemicube, bottom, top) / expected, 1.0, 0.015);
  // Two shots from one element see the receivers through different pixels.
  rad::FormFactorRow first, second;
  hemicube.compute_row(0, first);
  hemicube.compute_row(0, second);
  EXPECT_NE(first.factors, second.factors);
  EXPECT_NEAR(first.sum(), second.sum(), 0.01);
}

// Rows of every patch from two hemicubes, batch by batch, compared bit for bit.
void expect_same_rows(const rad::ElementMesh& mesh, rad::gl::Hemicube& first,
                      rad::gl::Hemicube& second) {
  const std::size_t batch = first.traits().preferred_batch;
  ASSERT_EQ(batch, second.traits().preferred_batch);
  std::vector<rad::FormFactorRow> rows(batch), other_rows(batch);
  std::vector<std::uint32_t> shooters;
  for (std::uint32_t p = 0; p < mesh.patch_count(); p += batch) {
    shooters.clear();
    for (std::uint32_t q = p; q < std::min<std::size_t>(mesh.patch_count(), p + batch); ++q) {
      shooters.push_back(q);
    }
    first.compute_rows(shooters, std::span(rows.data(), shooters.size()));
    second.compute_rows(shooters, std::span(other_rows.data(), shooters.size()));
    for (std::size_t k = 0; k < shooters.size(); ++k) {
      ASSERT_EQ(rows[k].receivers, other_rows[k].receivers) << "patch " << shooters[k];
      ASSERT_EQ(rows[k].factors, other_rows[k].factors) << "patch " << shooters[k];
      ASSERT_EQ(rows[k].blocked, other_rows[k].blocked) << "patch " << shooters[k];
    }
  }
}

TEST_F(HemicubeTest, HierarchicalCullingGivesTheSameRowsBitForBit) {
  // The hierarchy drops what the per-element test drops, and besides only what the GPU would
  // clip away (triangles wholly below the horizon, from the top face), so every pixel shows the
  // same element. The Cornell box with the hemicube turned at random (the same turns for both),
  // and a closed box, whose walls meet the faces' edges everywhere.
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.random_rotation = true;
  rad::gl::HemicubeOptions per_element = options;
  per_element.hierarchical_culling = false;

  const auto cornell = mesh_with_edge(
      rad::load_gltf(std::filesystem::path(RADIOSITY_ASSETS_DIR) / "cornell_box.gltf"), 70.0);
  rad::gl::Hemicube culled(cornell, options), every(cornell, per_element);
  expect_same_rows(cornell, culled, every);
  EXPECT_GT(culled.rows_computed(), 1000u);

  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0, 0.7, 1.3),
                            {add_material(scene, "wall", dvec3(0.5))});
  const auto box = mesh_with_edge(scene, 0.2);
  rad::gl::Hemicube box_culled(box, options), box_every(box, per_element);
  expect_same_rows(box, box_culled, box_every);
}

TEST_F(HemicubeTest, OneDrawPerHemicubeGivesTheSameRowsBitForBit) {
  // single_draw sends each culled triangle to its faces through a geometry shader and a viewport
  // array, in one draw: the same triangles reach each face in the same order, so every pixel
  // shows the same element, in batches of several hemicubes as the solver asks for them.
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.random_rotation = true;
  rad::gl::HemicubeOptions one_draw = options;
  one_draw.single_draw = true;
  const auto cornell = mesh_with_edge(
      rad::load_gltf(std::filesystem::path(RADIOSITY_ASSETS_DIR) / "cornell_box.gltf"), 70.0);
  rad::gl::Hemicube per_face(cornell, options), single(cornell, one_draw);
  expect_same_rows(cornell, single, per_face);
  EXPECT_GT(single.rows_computed(), 1000u);

  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0, 0.7, 1.3),
                            {add_material(scene, "wall", dvec3(0.5))});
  const auto box = mesh_with_edge(scene, 0.2);
  rad::gl::Hemicube box_per_face(box, options), box_single(box, one_draw);
  expect_same_rows(box, box_single, box_per_face);
}

TEST_F(HemicubeTest, ACallBetweenTheDrawsKeepsTheRowsBitForBit) {
  // The viewer lets its window draw between a hemicube's faces (HemicubeOptions::between_draws).
  const auto mesh = closed_box_mesh();
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.random_rotation = true;
  rad::gl::Hemicube plain(mesh, options);
  int between = 0;
  options.between_draws = [&] { ++between; };
  rad::gl::Hemicube called(mesh, options);
  const std::vector<std::uint32_t> shooters = {0, 5, 17, 40};
  std::vector<rad::FormFactorRow> expected(4), rows(4);
  plain.compute_rows(shooters, expected);
  called.compute_rows(shooters, rows);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].receivers, expected[k].receivers) << "shooter " << shooters[k];
    EXPECT_EQ(rows[k].factors, expected[k].factors) << "shooter " << shooters[k];
  }
  // Inside a box every face sees walls: four calls between each shot's five faces, three between
  // the batch's four shots, and any while the read-back waits for the rasteriser.
  EXPECT_GE(between, 4 * 4 + 3);

  // Faces drawn in parts of a few triangles, as the viewer's are on a large scene.
  options.triangles_per_draw = 7;
  rad::gl::Hemicube parts(mesh, options);
  options.between_draws = {};
  rad::gl::Hemicube whole(mesh, options);
  for (const std::uint32_t shooter : shooters) {
    between = 0;
    rad::FormFactorRow row, other;
    parts.compute_row(shooter, row);
    whole.compute_row(shooter, other);
    EXPECT_EQ(row.receivers, other.receivers) << "shooter " << shooter;
    EXPECT_EQ(row.factors, other.factors) << "shooter " << shooter;
    // ceil(t / 7) draws of a face of t triangles, one call between each two.
    const std::size_t drawn = parts.last_drawn_triangles();
    ASSERT_GT(drawn, 100u);
    EXPECT_GE(static_cast<std::size_t>(between), drawn / 7 - 5) << "shooter " << shooter;
  }
}

TEST_F(HemicubeTest, HierarchicalCullingDrawsNoMoreTriangles) {
  // A shooter in the middle of a closed box's floor: the walls' triangles near the floor that
  // the per-element test sends to the top face (their corners outside different planes) lie
  // below the horizon, and the hierarchy sends them nowhere.
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {add_material(scene, "wall", dvec3(0.5))});
  const auto mesh = mesh_with_edge(scene, 0.1);
  rad::gl::HemicubeOptions per_element;
  per_element.hierarchical_culling = false;
  rad::gl::Hemicube culled(mesh, {}), every(mesh, per_element);
  rad::FormFactorRow row, other;
  std::size_t culled_triangles = 0, every_triangles = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); p += 7) {
    culled.compute_row(p, row);
    every.compute_row(p, other);
    ASSERT_EQ(row.factors, other.factors);
    ASSERT_LE(culled.last_drawn_triangles(), every.last_drawn_triangles());
    culled_triangles += culled.last_drawn_triangles();
    every_triangles += every.last_drawn_triangles();
  }
  EXPECT_LT(culled_triangles, every_triangles);
}

// A floor with a closed box standing on it and another floating above it: closed solids whose
// backs a hemicube outside them may leave out.
rad::ElementMesh floor_and_solids() {
  rad::Scene scene;
  const auto grey = add_material(scene, "grey", dvec3(0.5));
  rad::test::add_grid_quad(scene, {-1, -1, 0}, {2, -1, 0}, {2, 2, 0}, {-1, 2, 0}, grey, 4);
  rad::test::add_solid_box(scene, {0, 0, 0}, {0.6, 0.5, 0.7}, grey);
  rad::test::add_solid_box(scene, {0.9, 0.8, 0.4}, {1.5, 1.3, 0.9}, grey);
  return mesh_with_edge(scene, 0.25);
}

TEST_F(HemicubeTest, ClosedSolidsBacksLeftOutChangeNoRowAndDrawFewerTriangles) {
  const auto mesh = floor_and_solids();
  ASSERT_FALSE(mesh.element_solid.empty());
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  rad::gl::HemicubeOptions drawn = options;
  drawn.cull_closed_backs = false;
  rad::gl::Hemicube culled(mesh, options), all(mesh, drawn);
  rad::FormFactorRow row, other;
  std::size_t culled_triangles = 0, all_triangles = 0, identical = 0;
  double worst = 0.0;
  std::size_t shots = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); p += 2, ++shots) {
    culled.compute_row(p, row);
    all.compute_row(p, other);
    culled_triangles += culled.last_drawn_triangles();
    all_triangles += all.last_drawn_triangles();
    // The backs lie behind the fronts: the same pixels, but where a silhouette's pixel showed
    // a back by rounding (a top-centre pixel is 3.1e-4 at N = 64; the worst row here moves 5).
    std::vector<double> by_receiver(mesh.element_count(), 0.0);
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      by_receiver[row.receivers[k]] += row.factors[k];
    }
    for (std::size_t k = 0; k < other.receivers.size(); ++k) {
      by_receiver[other.receivers[k]] -= other.factors[k];
    }
    double difference = std::abs(row.blocked - other.blocked);
    for (const double d : by_receiver) difference += std::abs(d);
    worst = std::max(worst, difference);
    identical += row.factors == other.factors && row.receivers == other.receivers;
  }
  EXPECT_LT(worst, 5e-3);
  EXPECT_GT(identical, shots * 3 / 4);
  EXPECT_LT(culled_triangles, all_triangles * 3 / 4) << all_triangles;

  // The hierarchy and the per-element test leave out the same backs.
  rad::gl::HemicubeOptions per_element = options;
  per_element.hierarchical_culling = false;
  rad::gl::Hemicube every(mesh, per_element);
  expect_same_rows(mesh, culled, every);
}

TEST_F(HemicubeTest, AShooterInsideAClosedSolidDrawsItsBacks) {
  // A plate facing up inside a closed box, under a ceiling outside it: the plate sees the
  // inside of the box's lid, a back, which blocks all its light. Left out, the plate would see
  // the ceiling through it.
  rad::Scene scene;
  const auto grey = add_material(scene, "grey", dvec3(0.5));
  const auto ceiling = add_material(scene, "ceiling", dvec3(0.5));
  rad::test::add_solid_box(scene, {0, 0, 0}, {1, 1, 1}, grey);
  add_quad(scene, {0.4, 0.4, 0.5}, {0.6, 0.4, 0.5}, {0.6, 0.6, 0.5}, {0.4, 0.6, 0.5}, grey);
  add_quad(scene, {-2, -2, 2}, {-2, 3, 2}, {3, 3, 2}, {3, -2, 2}, ceiling);
  const auto mesh = mesh_with_edge(scene, 0.3);
  ASSERT_FALSE(mesh.element_solid.empty());
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  rad::gl::Hemicube hemicube(mesh, options);
  rad::FormFactorRow row;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const dvec3 centre = mesh.patch_centroid[p];
    if (std::abs(centre.z - 0.5) > 1e-9) continue;  // the plate's
    hemicube.compute_row(p, row);
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      EXPECT_NE(mesh.element_material[row.receivers[k]], ceiling) << "patch " << p;
    }
    EXPECT_NEAR(row.blocked, 1.0, 1e-9) << "patch " << p;
  }
}

TEST_F(HemicubeTest, AShooterAtASolidsFootDrawsItsBacks) {
  // A floor patch whose eye lies closer to a closed box's wall than its near plane: that plane
  // cuts the wall away from the hemicube's +x face, which then looks into the box. With the
  // box's backs left out it would see a wall beyond the box through it; drawn, they block it,
  // and the row is the one with no backs left out, bit for bit.
  rad::Scene scene;
  const auto grey = add_material(scene, "grey", dvec3(0.5));
  const auto beyond = add_material(scene, "beyond", dvec3(0.5));
  rad::test::add_triangle(scene, {-1, -1, 0}, {2, -1, 0}, {-1, 2, 0}, grey);  // centroid 0
  // The floor's near plane is 1e-3 of sqrt(4.5): 2.1e-3; the box stands 5e-4 from its centre.
  rad::test::add_solid_box(scene, {5e-4, -0.25, -0.1}, {0.5005, 0.25, 0.5}, grey);
  add_quad(scene, {3, -3, 0}, {3, -3, 3}, {3, 3, 3}, {3, 3, 0}, beyond);  // facing -x
  const auto mesh = mesh_with_edge(scene, 5.0);
  ASSERT_FALSE(mesh.element_solid.empty());
  std::uint32_t floor = rad::no_element;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (mesh.patch_normal[p].z > 0.9 && std::abs(mesh.patch_centroid[p].z) < 1e-9) floor = p;
  }
  ASSERT_NE(floor, rad::no_element);
  ASSERT_LT(glm::length(mesh.patch_centroid[floor]), 1e-9);
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.random_rotation = false;
  rad::gl::Hemicube culling(mesh, options);
  options.cull_closed_backs = false;
  rad::gl::Hemicube drawing(mesh, options);
  rad::FormFactorRow row, reference;
  culling.compute_row(floor, row);
  drawing.compute_row(floor, reference);
  double through = 0.0;
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    if (mesh.element_material[row.receivers[k]] == beyond) through += row.factors[k];
  }
  EXPECT_EQ(through, 0.0);
  EXPECT_EQ(row.receivers, reference.receivers);
  EXPECT_EQ(row.factors, reference.factors);
  EXPECT_EQ(row.blocked, reference.blocked);
}

TEST_F(HemicubeTest, AdaptiveResolutionRowsOfAClosedBoxSumToOne) {
  // Each resolution's table sums to 1, so a closed box's rows do at every level, mixed in one
  // batch; the full-resolution row is the fixed hemicube's, bit for bit.
  const auto mesh = closed_box_mesh();
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  rad::gl::Hemicube fixed(mesh, options);
  options.adaptive_resolution = true;
  rad::gl::Hemicube adaptive(mesh, options);
  const std::vector<double> importance = {5e-5, 1.0, 5e-4};
  EXPECT_EQ(adaptive.traits().precision.at(importance[0]), 32);
  EXPECT_EQ(adaptive.traits().precision.at(importance[1]), 128);
  EXPECT_EQ(adaptive.traits().precision.at(importance[2]), 64);
  EXPECT_EQ(fixed.traits().precision.at(importance[0]), 128);
  ASSERT_GE(adaptive.traits().preferred_batch, importance.size());
  std::vector<rad::FormFactorRow> rows(importance.size());
  rad::FormFactorRow full;
  for (std::uint32_t e = 0; e < mesh.patch_count(); ++e) {
    const std::vector<std::uint32_t> shooters(importance.size(), e);
    adaptive.compute_rows(shooters, rows, importance);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      ASSERT_NEAR(rows[k].sum(), 1.0, 1e-9) << "patch " << e << ", importance " << importance[k];
    }
    fixed.compute_row(e, full);
    ASSERT_EQ(rows[1].factors, full.factors) << "patch " << e;
    ASSERT_NE(rows[0].factors, full.factors) << "patch " << e << ": a coarser hemicube";
  }

  // Never below 32: at N = 48 there is no coarser level.
  options.resolution = 48;
  rad::gl::Hemicube small(mesh, options);
  EXPECT_EQ(small.traits().precision.at(1e-9), 48);
}

// The solver's default stack (hemicube, exact near field, cache) answers every query as the
// hemicube does: the near field inside it decides by the hemicube's pixel factor, and a pixel
// factor read as 0 would mean an exact source.
TEST_F(HemicubeTest, TheAssembledFormFactorsHaveTheHemicubesTraits) {
  rad::Scene scene;
  rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                            {add_material(scene, "wall", dvec3(0.5))});
  const auto mesh = mesh_with_edge(scene, 0.5);
  rad::gl::HemicubeOptions options;
  options.resolution = 64;
  options.adaptive_resolution = true;
  const rad::gl::Hemicube hemicube(mesh, options);
  const rad::gl::HemicubeFormFactors assembled(mesh, options);
  const rad::FormFactorTraits expected = hemicube.traits();
  EXPECT_EQ(expected.name, "hemicube");
  EXPECT_NEAR(expected.pixel_factor, (2.0 / 64) * (2.0 / 64) / std::numbers::pi, 1e-15);
  EXPECT_EQ(expected.precision.at(1e-9), 32);
  EXPECT_EQ(assembled.traits(), expected);
  EXPECT_EQ(assembled.traits().pixel_factor, expected.pixel_factor);
}

}  // namespace
