// Meshing scene triangles into radiosity elements: sizes, conformity, welding, adjacency and the
// per-element material values. Every scene is built in code.

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <tuple>
#include <unordered_map>

#include <gtest/gtest.h>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/texture_mean.h"
#include "tests/support/mesh_checks.h"

namespace rad {
namespace {

using test::count_cracks;
using test::longest_element_edge;

using glm::dvec2;
using glm::dvec3;

Scene scene_with_materials(int count) {
  Scene scene;
  scene.materials.resize(count);
  return scene;
}

void add_triangle(Scene& scene, dvec3 a, dvec3 b, dvec3 c, std::uint32_t material = 0) {
  scene.corner_position.insert(scene.corner_position.end(), {a, b, c});
  scene.triangle_material.push_back(material);
}

// The parallelogram origin, origin + u, origin + u + v, origin + v as two triangles split along
// the diagonal from the origin; its front is the side u x v points to.
void add_quad(Scene& scene, dvec3 origin, dvec3 u, dvec3 v, std::uint32_t material = 0) {
  add_triangle(scene, origin, origin + u, origin + u + v, material);
  add_triangle(scene, origin, origin + u + v, origin + v, material);
}

// 12 triangles facing outwards.
Scene cube(double size = 1.0, dvec3 origin = dvec3(0.0)) {
  Scene scene = scene_with_materials(1);
  const dvec3 x(size, 0, 0), y(0, size, 0), z(0, 0, size);
  add_quad(scene, origin, y, x);
  add_quad(scene, origin + z, x, y);
  add_quad(scene, origin, x, z);
  add_quad(scene, origin + y, z, x);
  add_quad(scene, origin, z, y);
  add_quad(scene, origin + x, y, z);
  return scene;
}

// A triangle fan around the origin whose spokes range from 0.01 to 4 long, so neighbours of very
// different sizes share edges; the rim is lifted to make it non-planar.
Scene fan_of_mixed_sizes() {
  Scene scene = scene_with_materials(1);
  const double spoke_length[] = {0.01, 4.0, 0.3, 2.5, 0.05, 1.0, 3.7, 0.02, 0.8};
  const int spokes = std::size(spoke_length);
  std::vector<dvec3> rim;
  for (int k = 0; k < spokes; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / spokes;
    const double r = spoke_length[k];
    rim.push_back({r * std::cos(angle), r * std::sin(angle), 0.3 * r * (k % 3)});
  }
  for (int k = 0; k < spokes; ++k) add_triangle(scene, dvec3(0.0), rim[k], rim[(k + 1) % spokes]);
  return scene;
}

// A height field over a jittered grid: a conforming mesh of irregular triangles.
Scene jittered_terrain(int cells, unsigned seed) {
  Scene scene = scene_with_materials(1);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<dvec3> point((cells + 1) * (cells + 1));
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      point[j * (cells + 1) + i] = {i + jitter(random), j + jitter(random), 2.0 * jitter(random)};
    }
  }
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const dvec3& p00 = point[j * (cells + 1) + i];
      const dvec3& p10 = point[j * (cells + 1) + i + 1];
      const dvec3& p01 = point[(j + 1) * (cells + 1) + i];
      const dvec3& p11 = point[(j + 1) * (cells + 1) + i + 1];
      add_triangle(scene, p00, p10, p11);
      add_triangle(scene, p00, p11, p01);
    }
  }
  return scene;
}

// A latitude-longitude sphere whose corners come from one vertex table, so shared corners are
// bit-identical.
Scene uv_sphere(int rings, int segments) {
  Scene scene = scene_with_materials(1);
  const auto at = [&](int ring, int segment) {
    const double polar = std::numbers::pi * ring / rings;
    const double azimuth = 2.0 * std::numbers::pi * (segment % segments) / segments;
    if (ring == 0) return dvec3(0, 0, 1);
    if (ring == rings) return dvec3(0, 0, -1);
    return dvec3(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                 std::cos(polar));
  };
  for (int ring = 0; ring < rings; ++ring) {
    for (int s = 0; s < segments; ++s) {
      if (ring > 0) add_triangle(scene, at(ring, s), at(ring + 1, s), at(ring, s + 1));
      if (ring + 1 < rings)
        add_triangle(scene, at(ring, s + 1), at(ring + 1, s), at(ring + 1, s + 1));
    }
  }
  return scene;
}

double source_area(const Scene& scene) {
  double sum = 0.0;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const dvec3* p = &scene.corner_position[3 * t];
    sum += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
  }
  return sum;
}

double total_area(const ElementMesh& mesh) {
  double sum = 0.0;
  for (double area : mesh.area) sum += area;
  return sum;
}

std::size_t unique_positions(const ElementMesh& mesh) {
  std::set<std::tuple<double, double, double>> seen;
  for (const dvec3& p : mesh.vertex_position) seen.insert({p.x, p.y, p.z});
  return seen.size();
}

// The element cap follows the memory: kBytesPerElement bytes an element, and never past 2^30
// (32-bit ids). A mesh of exactly the cap is made; one element more is refused before meshing, in
// one line naming --max-edge, the count it would make and the memory.
TEST(MeshingLimit, ElementCapFollowsTheMemory) {
  EXPECT_EQ(element_count_limit(5 * kBytesPerElement + kBytesPerElement - 1), 5u);
  EXPECT_EQ(element_count_limit(std::uint64_t{1} << 50), std::size_t{1} << 30);
  EXPECT_EQ(element_count_limit(std::uint64_t{128} << 30), (std::uint64_t{128} << 30) / 1100);
  EXPECT_GT(physical_memory_bytes(), std::uint64_t{1} << 28);

  const Scene scene = cube();
  MeshingOptions options;
  options.max_edge = 0.1;
  options.gather_patches = false;
  const std::size_t count = mesh_scene(scene, options).element_count();
  ASSERT_GT(count, 1000u);
  options.memory_bytes = count * kBytesPerElement;
  EXPECT_EQ(mesh_scene(scene, options).element_count(), count);

  options.memory_bytes = (count - 1) * kBytesPerElement;
  try {
    mesh_scene(scene, options);
    ADD_FAILURE() << "a mesh past the cap was made";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("--max-edge 0.1 would make about "), std::string::npos) << message;
    EXPECT_NE(message.find("elements, past the limit of " + std::to_string(count - 1) + " for "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("GiB of memory at about 1100 bytes an element"), std::string::npos)
        << message;
  }
}

TEST(Meshing, DefaultMaxEdgeIsASixteenthOfTheBoundingBoxDiagonal) {
  Scene scene = scene_with_materials(1);
  add_triangle(scene, {1, 1, 1}, {3, 1, 1}, {3, 4, 7});  // a 2 x 3 x 6 box, diagonal 7
  EXPECT_DOUBLE_EQ(default_max_edge(scene), 7.0 / 16.0);
  EXPECT_DOUBLE_EQ(mesh_scene(scene).max_edge, 7.0 / 16.0);
  EXPECT_EQ(default_max_edge(Scene{}), 0.0);
  EXPECT_EQ(mesh_scene(Scene{}).element_count(), 0u);
}

TEST(Meshing, KnownTriangleKeepsItsCornersAreaNormalAndCentroid) {
  Scene scene = scene_with_materials(2);
  const dvec3 a(1, 2, 3), b(3, 2, 3), c(1, 4, 5);  // edges (2,0,0) and (0,2,2) from a
  add_triangle(scene, a, b, c, 1);
  const ElementMesh whole = mesh_scene(scene, {.max_edge = 4.0});
  ASSERT_EQ(whole.element_count(), 1u);
  EXPECT_EQ(whole.corner(0, 0), a);
  EXPECT_EQ(whole.corner(0, 1), b);
  EXPECT_EQ(whole.corner(0, 2), c);
  EXPECT_NEAR(whole.area[0], 2.0 * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(glm::length(whole.normal[0] - dvec3(0, -1, 1) / std::sqrt(2.0)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(whole.centroid[0] - dvec3(5, 8, 11) / 3.0), 0.0, 1e-15);
  EXPECT_EQ(whole.element_material[0], 1u);
  EXPECT_EQ(whole.element_source_triangle[0], 0u);

  // Max edge 3 splits only the longest edge, b-c (length sqrt 12), at its middle (2, 3, 4).
  const ElementMesh halves = mesh_scene(scene, {.max_edge = 3.0});
  ASSERT_EQ(halves.element_count(), 2u);
  ASSERT_EQ(halves.vertex_count(), 4u);
  EXPECT_NE(std::find(halves.vertex_position.begin(), halves.vertex_position.end(), dvec3(2, 3, 4)),
            halves.vertex_position.end());
  for (std::size_t e = 0; e < 2; ++e) {
    const dvec3 p0 = halves.corner(e, 0), p1 = halves.corner(e, 1), p2 = halves.corner(e, 2);
    const dvec3 cross = glm::cross(p1 - p0, p2 - p0);
    EXPECT_NEAR(halves.area[e], std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(0.5 * glm::length(cross), halves.area[e], 1e-15);
    EXPECT_NEAR(glm::length(glm::normalize(cross) - halves.normal[e]), 0.0, 1e-15);  // still CCW
    EXPECT_NEAR(glm::length(halves.centroid[e] - (p0 + p1 + p2) / 3.0), 0.0, 1e-15);
  }

  Scene flipped = scene_with_materials(1);
  add_triangle(flipped, a, c, b);
  EXPECT_NEAR(glm::length(mesh_scene(flipped).normal[0] - dvec3(0, 1, -1) / std::sqrt(2.0)), 0.0,
              1e-15);
}

TEST(Meshing, TotalAreaIsPreservedAndEdgesStayWithinTheBound) {
  Scene thin = scene_with_materials(1);
  add_triangle(thin, {0, 0, 0}, {100, 0, 0}, {50, 0.01, 0});
  struct Case {
    const char* name;
    Scene scene;
    double max_edge;
  };
  const Case cases[] = {
      {"cube", cube(), 0.1},
      {"long thin triangle", thin, 0.5},
      {"small cube far away", cube(1e-3, {1e5, -1e5, 1e5}), 0.0},
      {"mixed fan", fan_of_mixed_sizes(), 0.15},
      {"terrain", jittered_terrain(8, 7), 0.2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const ElementMesh mesh = mesh_scene(c.scene, {.max_edge = c.max_edge});
    ASSERT_GT(mesh.element_count(), 100u);
    const double expected = source_area(c.scene);
    EXPECT_NEAR(total_area(mesh), expected, 1e-9 * expected);
    EXPECT_LE(longest_element_edge(mesh), mesh.max_edge);
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      const dvec3 p0 = mesh.corner(e, 0), p1 = mesh.corner(e, 1), p2 = mesh.corner(e, 2);
      const dvec3 cross = glm::cross(p1 - p0, p2 - p0);
      ASSERT_NEAR(0.5 * glm::length(cross), mesh.area[e], 1e-6 * mesh.area[e]);
      ASSERT_GT(glm::dot(cross, mesh.normal[e]), 0.0);  // corners counter-clockwise from the front
    }
  }
}

TEST(Meshing, NeighboursOfVeryDifferentSizesConform) {
  for (const Scene& scene : {fan_of_mixed_sizes(), jittered_terrain(6, 3), cube()}) {
    const ElementMesh mesh = mesh_scene(scene, {.max_edge = 0.07});
    ASSERT_GT(mesh.element_count(), 1000u);
    EXPECT_EQ(count_cracks(mesh), 0u);
  }
  Scene thin_beside_large = scene_with_materials(1);
  add_triangle(thin_beside_large, {0, 0, 0}, {1, 0, 0}, {0.5, 0.001, 0});
  add_triangle(thin_beside_large, {1, 0, 0}, {0, 0, 0}, {0.3, -20, 5});
  EXPECT_EQ(count_cracks(mesh_scene(thin_beside_large, {.max_edge = 0.3})), 0u);
}

TEST(Meshing, CrackCheckFindsATJunctionInTheInput) {
  // The check above is only worth something if it sees a crack: one edge against two halves.
  Scene scene = scene_with_materials(1);
  add_triangle(scene, {0, 0, 0}, {2, 0, 0}, {1, 1, 0});
  add_triangle(scene, {1, 0, 0}, {0, 0, 0}, {0.5, -1, 0});
  add_triangle(scene, {2, 0, 0}, {1, 0, 0}, {1.5, -1, 0});
  EXPECT_EQ(count_cracks(mesh_scene(scene, {.max_edge = 10.0})), 1u);
}

TEST(Meshing, CubeIsClosedEveryEdgeSharedByTwoElementsInOppositeDirections) {
  const ElementMesh mesh = mesh_scene(cube(), {.max_edge = 0.1});
  using Point = std::tuple<double, double, double>;
  std::map<std::pair<Point, Point>, int> directed_uses;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (int k = 0; k < 3; ++k) {
      const dvec3 a = mesh.corner(e, k), b = mesh.corner(e, (k + 1) % 3);
      ++directed_uses[{{a.x, a.y, a.z}, {b.x, b.y, b.z}}];
    }
  }
  for (const auto& [edge, uses] : directed_uses) {
    ASSERT_EQ(uses, 1);
    ASSERT_EQ(directed_uses.count({edge.second, edge.first}), 1u);
  }
}

// Each face of the cube is two right isosceles triangles. Bisecting a right isosceles triangle
// across its hypotenuse gives two right isosceles triangles with hypotenuse shorter by sqrt 2, so
// after 2m levels a face is 2^(2m+1) triangles on the regular n x n grid, n = 2^m (each cell cut
// by a diagonal), with (n + 1)^2 vertices; the odd levels in between add the cells' centres. Max
// edge 1.5 / n stops exactly at level 2m: the hypotenuse there is sqrt(2) / n <= 1.5 / n, one level
// up it is 2 / n.
TEST(Meshing, CubeWeldsWithinFacesButNotAcrossItsRightAngles) {
  for (int m = 0; m <= 3; ++m) {
    const int n = 1 << m;
    const ElementMesh mesh = mesh_scene(cube(), {.max_edge = 1.5 / n});
    EXPECT_EQ(mesh.element_count(), 6u * (2u << (2 * m)));
    EXPECT_EQ(mesh.vertex_count(), 6u * (n + 1) * (n + 1));
    // With a crease angle above 90 degrees the faces weld too, leaving the grid points on the
    // surface of an n x n x n block of cells.
    const ElementMesh rounded =
        mesh_scene(cube(), {.max_edge = 1.5 / n, .crease_angle_degrees = 100});
    EXPECT_EQ(rounded.vertex_count(),
              std::size_t((n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1)));
  }
  // The default, sqrt(3) / 16 = 0.108, lies between sqrt(2) / 16 and 2 / 16: n = 16.
  EXPECT_EQ(mesh_scene(cube()).vertex_count(), 6u * 17u * 17u);
}

TEST(Meshing, BackToBackFacesDoNotWeld) {
  Scene wall = scene_with_materials(1);
  add_quad(wall, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  add_quad(wall, {0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  const ElementMesh mesh = mesh_scene(wall, {.max_edge = 0.4});  // 4 x 4 grid per side
  EXPECT_EQ(mesh.vertex_count(), 2u * 25u);
  EXPECT_EQ(unique_positions(mesh), 25u);
}

TEST(Meshing, CoplanarQuadWeldsAlongItsDiagonalUnlessTheMaterialsDiffer) {
  Scene one_material = scene_with_materials(1);
  add_quad(one_material, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(mesh_scene(one_material, {.max_edge = 0.4}).vertex_count(), 25u);  // 4 x 4 grid
  one_material.corner_position[3] = {-0.0, -0.0, 0.0};  // the same place as +0
  EXPECT_EQ(mesh_scene(one_material, {.max_edge = 0.4}).vertex_count(), 25u);

  // Each half-square holds the (n + 1)(n + 2) / 2 grid points on or below its diagonal, n = 4.
  Scene two_materials = scene_with_materials(2);
  add_triangle(two_materials, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, 0);
  add_triangle(two_materials, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}, 1);
  const ElementMesh mesh = mesh_scene(two_materials, {.max_edge = 0.4});
  EXPECT_EQ(mesh.vertex_count(), 2u * 15u);
  EXPECT_EQ(count_cracks(mesh), 0u);
}

TEST(Meshing, FoldedPairWeldsOnlyBelowTheCreaseAngle) {
  const auto folded = [](double degrees) {
    const double angle = glm::radians(degrees);
    Scene scene = scene_with_materials(1);
    add_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0.5, 1, 0});
    add_triangle(scene, {1, 0, 0}, {0, 0, 0}, {0.5, -std::cos(angle), std::sin(angle)});
    return scene;
  };
  EXPECT_EQ(mesh_scene(folded(30), {.max_edge = 10}).vertex_count(), 4u);
  EXPECT_EQ(mesh_scene(folded(59), {.max_edge = 10}).vertex_count(), 4u);
  EXPECT_EQ(mesh_scene(folded(61), {.max_edge = 10}).vertex_count(), 6u);
  EXPECT_EQ(mesh_scene(folded(90), {.max_edge = 10}).vertex_count(), 6u);
  EXPECT_EQ(mesh_scene(folded(90), {.max_edge = 10, .crease_angle_degrees = 100}).vertex_count(),
            4u);
}

TEST(Meshing, FinelyTessellatedSphereWeldsEverywhere) {
  const Scene sphere = uv_sphere(16, 32);
  EXPECT_EQ(mesh_scene(sphere, {.max_edge = 10}).vertex_count(), 2u + 15u * 32u);
  const ElementMesh fine = mesh_scene(sphere, {.max_edge = 0.05});
  EXPECT_GT(fine.element_count(), 5000u);
  EXPECT_EQ(fine.vertex_count(), unique_positions(fine));
  EXPECT_EQ(count_cracks(fine), 0u);
}

TEST(Meshing, EachElementIsListedAtItsThreeVerticesAndNowhereElse) {
  const ElementMesh mesh = mesh_scene(fan_of_mixed_sizes(), {.max_edge = 0.2});
  ASSERT_EQ(mesh.vertex_element_offset.size(), mesh.vertex_count() + 1);
  EXPECT_EQ(mesh.vertex_element_offset.front(), 0u);
  EXPECT_EQ(mesh.vertex_element_offset.back(), 3 * mesh.element_count());
  EXPECT_EQ(mesh.vertex_elements.size(), 3 * mesh.element_count());
  std::vector<int> listed(mesh.element_count(), 0);
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    ASSERT_LT(mesh.vertex_element_offset[v], mesh.vertex_element_offset[v + 1]);  // none unused
    for (std::uint32_t i = mesh.vertex_element_offset[v]; i < mesh.vertex_element_offset[v + 1];
         ++i) {
      const std::uint32_t e = mesh.vertex_elements[i];
      const auto& corners = mesh.element_vertices[e];
      ASSERT_NE(std::find(corners.begin(), corners.end(), v), corners.end());
      ++listed[e];
    }
  }
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto& corners = mesh.element_vertices[e];
    ASSERT_TRUE(corners[0] != corners[1] && corners[1] != corners[2] && corners[0] != corners[2]);
    ASSERT_EQ(listed[e], 3);
  }
}

TEST(Meshing, IsDeterministicAndSkipsZeroAreaTriangles) {
  Scene scene = fan_of_mixed_sizes();
  add_triangle(scene, {0, 0, 0}, {1, 1, 1}, {2, 2, 2});
  const ElementMesh first = mesh_scene(scene, {.max_edge = 0.2});
  const ElementMesh second = mesh_scene(scene, {.max_edge = 0.2});
  EXPECT_EQ(first.vertex_position, second.vertex_position);
  EXPECT_EQ(first.element_vertices, second.element_vertices);
  EXPECT_EQ(first.area, second.area);
  const std::uint32_t collinear = scene.triangle_count() - 1;
  EXPECT_EQ(std::count(first.element_source_triangle.begin(), first.element_source_triangle.end(),
                       collinear),
            0);
}

Texture checker_2x2() {
  Texture texture;
  texture.width = texture.height = 2;
  texture.texels = {glm::vec3(0), glm::vec3(1), glm::vec3(1), glm::vec3(0)};
  return texture;
}

// The unit square with texture coordinates equal to x and y, all materials textured.
Scene textured_square(const Texture& texture) {
  Scene scene = scene_with_materials(1);
  scene.textures = {texture};
  scene.materials[0].base_color = {0.8, 0.6, 0.4};
  scene.materials[0].base_color_texture = 0;
  add_quad(scene, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  for (const dvec3& p : scene.corner_position) scene.corner_base_color_uv.push_back({p.x, p.y});
  return scene;
}

TEST(Meshing, LargeElementsTakeTheTexturesMean) {
  const ElementMesh mesh = mesh_scene(textured_square(checker_2x2()), {.max_edge = 2});
  ASSERT_EQ(mesh.element_count(), 2u);
  for (const dvec3& reflectance : mesh.reflectance) {
    EXPECT_NEAR(glm::length(reflectance - 0.5 * dvec3(0.8, 0.6, 0.4)), 0.0, 0.01);
  }
}

TEST(Meshing, SmallElementsFollowTheChecker) {
  const Texture checker = checker_2x2();
  const ElementMesh mesh = mesh_scene(textured_square(checker), {.max_edge = 0.1});  // 1/16 grid
  // Repeat-wrapped bilinear filtering spreads each texel: over its own square the mean is
  // |dx| + |dy| - 2 |dx| |dy| averaged over the texel (0.375) for a dark texel, 0.625 for a bright.
  double area_in[2][2] = {}, reflectance_in[2][2] = {};
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const dvec2 uv(mesh.centroid[e].x, mesh.centroid[e].y);
    const double red = mesh.reflectance[e].r / 0.8;
    EXPECT_NEAR(red, checker.sample(uv).r, 0.05);
    const int i = uv.x > 0.5, j = uv.y > 0.5;
    area_in[i][j] += mesh.area[e];
    reflectance_in[i][j] += mesh.area[e] * red;
  }
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(reflectance_in[i][j] / area_in[i][j], (i + j) % 2 ? 0.625 : 0.375, 0.005);
    }
  }
}

TEST(Meshing, EmissionIsTheFactorTimesTheEmissiveTexture) {
  Texture half;
  half.width = half.height = 1;
  half.texels = {glm::vec3(0.5f)};
  Scene scene = textured_square(half);
  scene.materials[0].base_color_texture = -1;
  scene.materials[0].emission = {4, 2, 0};
  scene.materials[0].emissive_texture = 0;
  scene.corner_emissive_uv = scene.corner_base_color_uv;
  const ElementMesh mesh = mesh_scene(scene, {.max_edge = 0.3});
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    EXPECT_NEAR(glm::length(mesh.emission[e] - dvec3(2, 1, 0)), 0.0, 1e-6);
    EXPECT_EQ(mesh.reflectance[e], dvec3(0.8, 0.6, 0.4));
  }
}

TEST(Meshing, TextureMeanOfAConstantIsThatConstant) {
  Texture texture;
  texture.width = 64;
  texture.height = 32;
  texture.texels.assign(64 * 32, glm::vec3(0.25f, 0.5f, 1.0f));
  const dvec3 mean = texture_mean(texture, {dvec2(-3, 0.1), dvec2(5, 0.2), dvec2(0.4, 9)});
  EXPECT_NEAR(glm::length(mean - dvec3(0.25, 0.5, 1.0)), 0.0, 1e-6);
}

TEST(Meshing, BadMaxEdgeIsRefused) {
  const Scene scene = cube();
  for (double bad : {-1.0, std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    EXPECT_THROW(mesh_scene(scene, {.max_edge = bad}), InputError) << bad;
  }
  EXPECT_THROW(mesh_scene(scene, {.crease_angle_degrees = -5}), InputError);
  try {
    mesh_scene(scene, {.max_edge = 1e-5});
    FAIL() << "a max edge that makes ~10^11 elements must be refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--max-edge"), std::string::npos) << error.what();
  }
  // Bisection keeps a needle's shape: this one would become some 10^8 needles, though its area
  // alone suggests 2 * 10^6 elements.
  Scene needle = scene_with_materials(1);
  add_triangle(needle, {0, 0, 0}, {100, 0, 0}, {50, 0.01, 0});
  EXPECT_THROW(mesh_scene(needle, {.max_edge = 0.001}), InputError);
  // Fine for the cube's size, but below the precision of coordinates near 10^9.
  EXPECT_THROW(mesh_scene(cube(1e-2, dvec3(1e9)), {.max_edge = 1e-5}), InputError);
}

TEST(Meshing, InconsistentScenesAreRefused) {
  Scene bad_material = cube();
  bad_material.triangle_material[3] = 1;
  EXPECT_THROW(mesh_scene(bad_material), InputError);
  Scene not_finite = cube();
  not_finite.corner_position[5].y = std::nan("");
  EXPECT_THROW(mesh_scene(not_finite), InputError);
}

TEST(Meshing, PatchesHoldExactlyTheElementsOfASingleLevelMesh) {
  // Bisecting to the patch bound first changes nothing about the elements: the same ones, in the
  // same order, so the mesh conforms just as well; each patch is the union of its own run.
  for (const Scene& scene : {cube(), fan_of_mixed_sizes(), jittered_terrain(8, 7)}) {
    const ElementMesh single = mesh_scene(scene, {.max_edge = 0.1});
    const ElementMesh two_level = mesh_scene(scene, {.max_edge = 0.1, .patch_max_edge = 0.35});
    ASSERT_EQ(two_level.element_count(), single.element_count());
    EXPECT_TRUE(single.single_level());
    EXPECT_FALSE(two_level.single_level());
    EXPECT_LT(4 * two_level.patch_count(), two_level.element_count());
    EXPECT_EQ(two_level.centroid, single.centroid);
    EXPECT_EQ(two_level.element_vertices, single.element_vertices);
    EXPECT_EQ(count_cracks(two_level), 0u);
    ASSERT_EQ(two_level.patch_first_element.front(), 0u);
    ASSERT_EQ(two_level.patch_first_element.back(), two_level.element_count());
    for (std::uint32_t p = 0; p < two_level.patch_count(); ++p) {
      const auto first = two_level.patch_first_element[p];
      const auto last = two_level.patch_first_element[p + 1];
      ASSERT_LT(first, last) << "every patch has elements";
      const auto& corners = two_level.patch_corners[p];
      double area = 0.0;
      for (auto e = first; e < last; ++e) {
        ASSERT_EQ(two_level.element_patch[e], p);
        ASSERT_EQ(two_level.normal[e], two_level.patch_normal[p]);
        area += two_level.area[e];
      }
      EXPECT_NEAR(area, two_level.patch_area[p], 1e-12 * area);
      EXPECT_NEAR(0.5 * glm::length(glm::cross(corners[1] - corners[0], corners[2] - corners[0])),
                  two_level.patch_area[p], 1e-9 * area);
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(glm::length(corners[(k + 1) % 3] - corners[k]), two_level.patch_max_edge);
      }
    }
  }
}

TEST(Meshing, APatchBoundNotAboveTheElementBoundIsSingleLevel) {
  const ElementMesh mesh = mesh_scene(cube(), {.max_edge = 0.2, .patch_max_edge = 0.1});
  EXPECT_TRUE(mesh.single_level());
  EXPECT_EQ(mesh.patch_max_edge, mesh.max_edge);
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) EXPECT_EQ(mesh.element_patch[e], e);
}

TEST(Meshing, APatchWhoseCentreIsUnderABoxShootsFromAPointInTheOpen) {
  // A floor with a unit box standing on it, without a bottom face (as the Cornell box's blocks
  // are published). Floor patches across the box's edge whose centre lies under it move their
  // centre, where their hemicube's eye goes, to a point of theirs in the open; the others keep
  // theirs.
  Scene scene = scene_with_materials(1);
  add_quad(scene, dvec3(-1.1, -1.3, 0.0), dvec3(3.4, 0, 0), dvec3(0, 3.2, 0));  // the floor
  const dvec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  add_quad(scene, z, x, y);  // the top, then the sides, all facing out
  add_quad(scene, dvec3(0.0), x, z);
  add_quad(scene, y, z, x);
  add_quad(scene, dvec3(0.0), z, y);
  add_quad(scene, x, y, z);
  const ElementMesh mesh = mesh_scene(scene, {.max_edge = 0.4, .patch_max_edge = 1.2});
  auto under_the_box = [](dvec3 p) {
    return p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0 && p.z < 1e-9;
  };
  int moved = 0, kept = 0;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const auto& corners = mesh.patch_corners[p];
    const dvec3 centre = (corners[0] + corners[1] + corners[2]) / 3.0;
    const dvec3 now = mesh.patch_centroid[p];
    if (!under_the_box(centre)) {
      EXPECT_EQ(now, centre) << "patch " << p;
      ++kept;
      continue;
    }
    ++moved;
    EXPECT_FALSE(under_the_box(now)) << "patch " << p;
    EXPECT_EQ(now.z, 0.0);
    // On the patch: inside its triangle.
    const dvec3 normal = mesh.patch_normal[p];
    for (int k = 0; k < 3; ++k) {
      const dvec3 edge = corners[(k + 1) % 3] - corners[k];
      EXPECT_GE(glm::dot(glm::cross(edge, now - corners[k]), normal), 0.0) << "patch " << p;
    }
  }
  EXPECT_GT(moved, 0);
  EXPECT_GT(kept, moved);
}

}  // namespace
}  // namespace rad
