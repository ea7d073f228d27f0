// Adaptive refinement: conforming splits (no cracks, across scene triangles and materials, into
// neighbours that had to split first), exact areas and material values, the patches kept, the
// budget and minimum size honoured, and the criterion finding a shadow edge. Scenes built in code.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/adaptive_refinement.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/texture_mean.h"
#include "radiosity/solve/progressive_solver.h"
#include "tests/support/mesh_checks.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

using glm::dvec2;
using glm::dvec3;
using test::add_quad;
using test::count_cracks;

// Without element groups unless asked: most tests here split single triangles.
ElementMesh mesh_with(const Scene& scene, double max_edge, double patch_max_edge = 0.0,
                      bool group_elements = false) {
  MeshingOptions options;
  options.max_edge = max_edge;
  options.patch_max_edge = patch_max_edge;
  options.group_elements = group_elements;
  return mesh_scene(scene, options);
}

// A height field over a jittered grid: irregular triangles that conform across their edges, so
// refinement has to propagate across scene triangles all the time.
Scene jittered_terrain(int cells, unsigned seed, int materials = 1) {
  Scene scene;
  for (int m = 0; m < materials; ++m)
    test::add_material(scene, "m" + std::to_string(m), dvec3(0.5));
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<dvec3> point((cells + 1) * (cells + 1));
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      point[j * (cells + 1) + i] = {i + jitter(random), j + jitter(random), 0.5 * jitter(random)};
    }
  }
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const auto at = [&](int di, int dj) { return point[(j + dj) * (cells + 1) + i + di]; };
      // Materials alternate by cell, so welded vertices end at every cell border.
      const auto material = static_cast<std::uint32_t>((i + j) % materials);
      test::add_triangle(scene, at(0, 0), at(1, 0), at(1, 1), material);
      test::add_triangle(scene, at(0, 0), at(1, 1), at(0, 1), material);
    }
  }
  return scene;
}

std::vector<std::uint32_t> random_elements(const ElementMesh& mesh, std::size_t count,
                                           unsigned seed) {
  std::vector<std::uint32_t> all(mesh.element_count());
  std::iota(all.begin(), all.end(), 0u);
  std::shuffle(all.begin(), all.end(), std::mt19937(seed));
  all.resize(std::min(count, all.size()));
  return all;
}

// The structure every mesh must keep: patches unchanged and contiguous, each element in its
// patch, areas summing to the patch's.
void expect_valid_patches(const ElementMesh& before, const ElementMesh& after) {
  ASSERT_EQ(after.patch_count(), before.patch_count());
  EXPECT_EQ(after.patch_area, before.patch_area);
  EXPECT_EQ(after.patch_centroid, before.patch_centroid);
  ASSERT_EQ(after.patch_first_element.size(), after.patch_count() + 1);
  EXPECT_EQ(after.patch_first_element.front(), 0u);
  EXPECT_EQ(after.patch_first_element.back(), after.element_count());
  for (std::uint32_t p = 0; p < after.patch_count(); ++p) {
    ASSERT_LT(after.patch_first_element[p], after.patch_first_element[p + 1]);
    double area = 0.0;
    for (std::uint32_t e = after.patch_first_element[p]; e < after.patch_first_element[p + 1];
         ++e) {
      ASSERT_EQ(after.element_patch[e], p);
      area += after.area[e];
    }
    EXPECT_NEAR(area, after.patch_area[p], 1e-13 * after.patch_area[p]);
  }
}

TEST(AdaptiveRefinement, SplitsConformAcrossTrianglesAndMaterials) {
  for (int materials : {1, 2}) {
    const Scene scene = jittered_terrain(6, 7u + materials, materials);
    const ElementMesh coarse = mesh_with(scene, 0.6);
    ASSERT_EQ(count_cracks(coarse), 0u);
    ElementMesh mesh = coarse;
    // Three rounds of random splits, each on the mesh the last one made.
    for (unsigned round = 0; round < 3; ++round) {
      const std::vector<std::uint32_t> marked =
          random_elements(mesh, mesh.element_count() / 10, round);
      RefinedMesh refined = refine(scene, mesh, marked);
      EXPECT_EQ(refined.split_requested, marked.size());
      EXPECT_GT(refined.mesh.element_count(), mesh.element_count() + marked.size() / 2);
      EXPECT_EQ(count_cracks(refined.mesh), 0u) << materials << " materials, round " << round;
      expect_valid_patches(coarse, refined.mesh);
      mesh = std::move(refined.mesh);
    }
  }
}

TEST(AdaptiveRefinement, NeighboursWhoseLongestEdgeIsAnotherSplitFirst) {
  // Two triangles of different scene triangles share the edge (0,0)-(1,0); the lower one's
  // longest edge is another, so splitting the upper one's longest (the shared edge) has to
  // split the lower one first, then the child that holds the shared edge.
  Scene scene;
  test::add_material(scene, "grey", dvec3(0.5));
  test::add_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0.5, 0.2, 0}, 0);  // the shared edge longest
  test::add_triangle(scene, {0, 0, 0}, {0.2, -3, 0}, {1, 0, 0}, 0);   // long edges elsewhere
  const ElementMesh mesh = mesh_with(scene, 10.0);                    // one element per triangle
  ASSERT_EQ(mesh.element_count(), 2u);
  const std::vector<std::uint32_t> marked{0};
  const RefinedMesh refined = refine(scene, mesh, marked);
  EXPECT_EQ(count_cracks(refined.mesh), 0u);
  EXPECT_EQ(std::count(refined.parent.begin(), refined.parent.end(), 0u), 2);
  EXPECT_GE(std::count(refined.parent.begin(), refined.parent.end(), 1u), 3);
  // Children know their parent and cover it exactly.
  for (std::uint32_t parent = 0; parent < 2; ++parent) {
    double area = 0.0;
    for (std::size_t e = 0; e < refined.mesh.element_count(); ++e) {
      if (refined.parent[e] == parent) area += refined.mesh.area[e];
    }
    EXPECT_NEAR(area, mesh.area[parent], 1e-15 * mesh.area[parent]);
  }
}

TEST(AdaptiveRefinement, ChildrenCoverTheirParentExactly) {
  // Far from the origin, where corner positions round but the weights stay exact.
  Scene scene = jittered_terrain(4, 3u);
  for (dvec3& p : scene.corner_position) p += dvec3(1e6, -2e6, 3e5);
  const ElementMesh mesh = mesh_with(scene, 0.5);
  const RefinedMesh refined = refine(scene, mesh, random_elements(mesh, 40, 1));
  std::vector<double> covered(mesh.element_count(), 0.0);
  for (std::size_t e = 0; e < refined.mesh.element_count(); ++e) {
    covered[refined.parent[e]] += refined.mesh.area[e];
    EXPECT_EQ(refined.mesh.element_source_triangle[e],
              mesh.element_source_triangle[refined.parent[e]]);
    EXPECT_EQ(refined.mesh.normal[e], mesh.normal[refined.parent[e]]);
    EXPECT_EQ(refined.mesh.element_patch[e], mesh.element_patch[refined.parent[e]]);
  }
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    EXPECT_NEAR(covered[e], mesh.area[e], 1e-14 * mesh.area[e]);
  }
  // The vertex adjacency is the one the mesher builds: every corner lists its element.
  for (std::uint32_t e = 0; e < refined.mesh.element_count(); ++e) {
    for (std::uint32_t v : refined.mesh.element_vertices[e]) {
      const auto first =
          refined.mesh.vertex_elements.begin() + refined.mesh.vertex_element_offset[v];
      const auto last =
          refined.mesh.vertex_elements.begin() + refined.mesh.vertex_element_offset[v + 1];
      EXPECT_NE(std::find(first, last, e), last);
    }
  }
}

TEST(AdaptiveRefinement, ChildrenTakeTheirOwnTextureAndColourMeans) {
  Scene scene;
  test::add_material(scene, "textured", dvec3(0.8, 0.6, 0.4));
  Texture checker;
  checker.width = checker.height = 8;
  for (int k = 0; k < 64; ++k) {
    checker.texels.push_back(((k % 8) + (k / 8)) % 2 ? glm::vec3(1.0f)
                                                     : glm::vec3(0.1f, 0.2f, 0.3f));
  }
  scene.textures.push_back(checker);
  scene.materials[0].base_color_texture = 0;
  add_quad(scene, {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, 0);
  scene.corner_base_color_uv = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
  scene.corner_color = {dvec3(1.0), dvec3(0.2), dvec3(0.6), dvec3(1.0), dvec3(0.6), dvec3(0.4)};
  const ElementMesh mesh = mesh_with(scene, 1.0);
  const RefinedMesh refined = refine(scene, mesh, random_elements(mesh, 4, 2));
  ASSERT_GT(refined.mesh.element_count(), mesh.element_count());
  for (std::size_t e = 0; e < refined.mesh.element_count(); ++e) {
    const std::uint32_t t = refined.mesh.element_source_triangle[e];
    const auto& w = refined.mesh.element_weights[e];
    std::array<dvec2, 3> uv;
    dvec3 color(0.0);
    for (int k = 0; k < 3; ++k) {
      const auto at = [&](const auto& corner) {
        return corner[3 * t] + w[k].x * (corner[3 * t + 1] - corner[3 * t]) +
               w[k].y * (corner[3 * t + 2] - corner[3 * t]);
      };
      uv[k] = at(scene.corner_base_color_uv);
      color += at(scene.corner_color) / 3.0;
      // The weights place the corner where it is.
      const dvec3 p = at(scene.corner_position);
      EXPECT_LT(glm::length(p - refined.mesh.corner(e, k)), 1e-14);
    }
    const dvec3 expected = scene.materials[0].base_color * texture_mean(checker, uv) * color;
    EXPECT_LT(glm::length(refined.mesh.reflectance[e] - expected), 1e-12) << e;
  }
}

TEST(AdaptiveRefinement, BudgetIsHonouredAndTheMeshLeftConforming) {
  const Scene scene = jittered_terrain(6, 11u);
  const ElementMesh mesh = mesh_with(scene, 0.6);
  const std::size_t budget = mesh.element_count() + 25;
  std::vector<std::uint32_t> all(mesh.element_count());
  std::iota(all.begin(), all.end(), 0u);
  const RefinedMesh refined = refine(scene, mesh, all, budget);
  EXPECT_LE(refined.mesh.element_count(), budget);
  EXPECT_GE(refined.mesh.element_count(), budget - 6);  // a skipped split adds only a few
  EXPECT_LT(refined.split_requested, all.size());
  EXPECT_EQ(count_cracks(refined.mesh), 0u);
  expect_valid_patches(mesh, refined.mesh);
}

TEST(AdaptiveRefinement, CriterionHonoursBudgetAndMinimumEdge) {
  const Scene scene = jittered_terrain(5, 5u);
  ElementMesh mesh = mesh_with(scene, 0.8);
  AdaptiveOptions options;
  options.threshold = 0.1;
  options.min_edge = 0.15;
  options.element_budget = 20 * mesh.element_count();
  // A radiosity that jumps everywhere: alternating by element, so everything qualifies.
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<dvec3> radiosity(mesh.element_count());
    for (std::size_t e = 0; e < radiosity.size(); ++e) radiosity[e] = dvec3(e % 2 ? 1.0 : 0.1);
    const std::vector<std::uint32_t> marked = elements_to_split(mesh, radiosity, options);
    for (std::uint32_t e : marked) {
      EXPECT_GE(test::longest_element_edge_of(mesh, e), 2.0 * options.min_edge);
    }
    if (marked.empty()) break;
    mesh = std::move(refine(scene, mesh, marked, options.element_budget).mesh);
  }
  EXPECT_GE(test::shortest_longest_edge(mesh), options.min_edge);
  EXPECT_LE(mesh.element_count(), options.element_budget);
  EXPECT_EQ(count_cracks(mesh), 0u);

  // A small budget: no more marked than can fit, the largest differences first.
  std::vector<dvec3> radiosity(mesh.element_count(), dvec3(1.0));
  radiosity[0] = dvec3(0.0);
  radiosity[1] = dvec3(0.5);
  options.min_edge = 1e-9;
  options.element_budget = mesh.element_count() + 1;
  const std::vector<std::uint32_t> marked = elements_to_split(mesh, radiosity, options);
  ASSERT_EQ(marked.size(), 1u);
}

TEST(AdaptiveRefinement, UniformRadiosityMarksNothing) {
  const Scene scene = jittered_terrain(4, 9u);
  const ElementMesh mesh = mesh_with(scene, 0.5);
  const std::vector<dvec3> radiosity(mesh.element_count(), dvec3(0.3, 0.2, 0.1));
  EXPECT_TRUE(elements_to_split(mesh, radiosity, AdaptiveOptions{}).empty());
  EXPECT_TRUE(elements_to_split(mesh, std::vector<dvec3>(mesh.element_count(), dvec3(0.0)),
                                AdaptiveOptions{})
                  .empty());
}

TEST(AdaptiveRefinement, PatchesStayWhileTheirElementsRefine) {
  const Scene scene = jittered_terrain(4, 13u);
  const ElementMesh mesh = mesh_with(scene, 0.3, 0.9);
  ASSERT_FALSE(mesh.single_level());
  const RefinedMesh refined = refine(scene, mesh, random_elements(mesh, 60, 4));
  EXPECT_EQ(count_cracks(refined.mesh), 0u);
  expect_valid_patches(mesh, refined.mesh);
  EXPECT_EQ(refined.mesh.patch_corners, mesh.patch_corners);
  EXPECT_EQ(refined.mesh.max_edge, mesh.max_edge);
  EXPECT_EQ(refined.mesh.patch_max_edge, mesh.patch_max_edge);
}

// What refinement must make of element groups: a group none of whose triangles was listed or
// cut is again one group of the same triangles; every other group's triangles are alone.
void expect_groups_kept(const ElementMesh& mesh, const RefinedMesh& refined,
                        std::span<const std::uint32_t> listed) {
  const ElementMesh& out = refined.mesh;
  std::vector<std::uint32_t> pieces(mesh.element_count(), 0);
  for (std::uint32_t parent : refined.parent) ++pieces[parent];
  std::vector<char> whole(mesh.group_count(), 1);
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (pieces[e] != 1) whole[mesh.element_group[e]] = 0;
  }
  for (std::uint32_t e : listed) whole[mesh.element_group[e]] = 0;
  auto alone = [&](std::uint32_t e) {
    return !out.grouped() || out.group_first_element[out.element_group[e] + 1] -
                                     out.group_first_element[out.element_group[e]] ==
                                 1;
  };
  for (std::uint32_t e = 0; e < out.element_count(); ++e) {
    const std::uint32_t g = mesh.element_group[refined.parent[e]];
    const std::uint32_t size = mesh.group_first_element[g + 1] - mesh.group_first_element[g];
    if (size < 2 || !whole[g]) {
      EXPECT_TRUE(alone(e)) << "element " << e;
      continue;
    }
    ASSERT_TRUE(out.grouped());
    const std::uint32_t h = out.element_group[e];
    ASSERT_EQ(out.group_first_element[h + 1] - out.group_first_element[h], size) << "element " << e;
    // The same triangles, in the same order: the run starts at the group's first one.
    const std::uint32_t offset = e - out.group_first_element[h];
    EXPECT_EQ(refined.parent[e], mesh.group_first_element[g] + offset);
  }
}

TEST(AdaptiveRefinement, AGroupAskedToBeFinerBecomesItsTrianglesAndTheOthersStay) {
  // A floor of 30 x 30 quads under elements of 0.1: groups of a few triangles each, but for one
  // triangle of another material, alone.
  Scene scene;
  const auto floor = test::add_material(scene, "floor", dvec3(0.5));
  test::add_grid_quad(scene, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, floor, 30);
  scene.triangle_material[2 * (15 * 30 + 15)] = test::add_material(scene, "patch", dvec3(0.3));
  const ElementMesh mesh = mesh_with(scene, 0.1, 0.2, true);
  ASSERT_TRUE(mesh.grouped());
  std::uint32_t big = 0, single = mesh.element_count();
  for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
    const std::uint32_t size = mesh.group_first_element[g + 1] - mesh.group_first_element[g];
    if (size > mesh.group_first_element[big + 1] - mesh.group_first_element[big]) big = g;
    if (size == 1 && single == mesh.element_count()) single = mesh.group_first_element[g];
  }
  // One triangle of the largest group listed: the group becomes its triangles, unsplit.
  const std::vector<std::uint32_t> one{mesh.group_first_element[big] + 1};
  const RefinedMesh refined = refine(scene, mesh, one);
  EXPECT_EQ(refined.split_requested, 1u);
  EXPECT_EQ(refined.mesh.element_count(), mesh.element_count()) << "no triangle split";
  EXPECT_EQ(refined.mesh.group_count(), mesh.group_count() - 1 + mesh.group_first_element[big + 1] -
                                            mesh.group_first_element[big]);
  expect_groups_kept(mesh, refined, one);
  expect_valid_patches(mesh, refined.mesh);
  EXPECT_EQ(count_cracks(refined.mesh), 0u);
  // A triangle alone, split: its split runs on across its longest edge into a neighbour, whose
  // group is then cut and its triangles alone; the rest stay groups. And again from there.
  ASSERT_LT(single, mesh.element_count()) << "the floor has a triangle alone";
  const std::vector<std::uint32_t> lone{single};
  const RefinedMesh cut = refine(scene, mesh, lone);
  EXPECT_GT(cut.mesh.element_count(), mesh.element_count());
  expect_groups_kept(mesh, cut, lone);
  expect_valid_patches(mesh, cut.mesh);
  EXPECT_EQ(count_cracks(cut.mesh), 0u);
  ASSERT_TRUE(cut.mesh.grouped());
  const std::vector<std::uint32_t> many = random_elements(cut.mesh, 100, 7);
  const RefinedMesh again = refine(scene, cut.mesh, many);
  expect_groups_kept(cut.mesh, again, many);
  EXPECT_EQ(count_cracks(again.mesh), 0u);
}

// A block on a floor under a light high up and off to one side: the shadow the block casts
// has a sharp edge on the floor, which the criterion must find, while the floor away from it,
// lit almost evenly from far away, is left alone.
TEST(AdaptiveRefinement, ShadowEdgeIsRefinedAndUniformFloorIsNot) {
  Scene scene;
  const auto floor = test::add_material(scene, "floor", dvec3(0.5));
  const auto block = test::add_material(scene, "block", dvec3(0.5));
  const auto light = test::add_material(scene, "light", dvec3(0.0), dvec3(50.0));
  add_quad(scene, {-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}, floor);
  test::add_block_outside(scene, {-0.5, -0.5, 0}, {0.5, 0.5, 1}, block);
  // 2 x 2, facing down, 8 above x = 2: the block's shadow falls towards -x. The shadow of its
  // top edge at x = -0.5 lies at x = -0.5 - 2.5 / 7 = -0.86, blurred by 2 / 7 by the light's
  // size; its sides' shadows at y = +-0.5, from x = -0.5 to there.
  add_quad(scene, {1, -1, 8}, {1, 1, 8}, {3, 1, 8}, {3, -1, 8}, light);
  const ElementMesh mesh = mesh_with(scene, 0.5);
  ReferenceFormFactors exact(mesh);
  ProgressiveSolver solver(mesh, exact, true);
  SolverOptions until;
  until.max_shots = 10;  // the light shoots first; its direct shadow is what matters here
  solver.run(until);
  AdaptiveOptions options;
  const std::vector<std::uint32_t> marked = elements_to_split(mesh, solver.radiosity(), options);
  int on_shadow_edge = 0, far_from_shadow = 0;
  for (std::uint32_t e : marked) {
    if (mesh.element_material[e] != floor) continue;
    const dvec3 c = mesh.centroid[e];
    if (c.x < -0.5 && c.x > -1.4 && std::abs(c.y) < 1.0) ++on_shadow_edge;
    if (std::abs(c.y) > 2.0 || c.x > 2.0 || c.x < -2.5) ++far_from_shadow;
  }
  EXPECT_GE(on_shadow_edge, 3);
  EXPECT_EQ(far_from_shadow, 0);

  const RefinedMesh refined = refine(scene, mesh, marked);
  EXPECT_EQ(count_cracks(refined.mesh), 0u);
  EXPECT_GT(refined.mesh.element_count(), mesh.element_count());
  EXPECT_LT(refined.mesh.element_count(), 2 * mesh.element_count());
}

}  // namespace
}  // namespace rad
