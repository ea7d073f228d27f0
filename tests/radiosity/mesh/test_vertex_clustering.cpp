// Vertex clustering for depth maps (radiosity/mesh/vertex_clustering.h): what is merged, what
// stays, and that a dense flat mesh stays flat and covers what it covered.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/mesh/vertex_clustering.h"

namespace {

using glm::dvec3;

// A grid of n x n quads over [0, 1]^2 at height z, two triangles each.
struct Grid {
  std::vector<dvec3> positions;
  std::vector<std::uint32_t> indices;
};
Grid grid(int n, double z) {
  Grid g;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) g.positions.emplace_back(double(i) / n, double(j) / n, z);
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      g.indices.insert(g.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      g.indices.insert(g.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return g;
}

// Each triangle's corners, in order.
std::vector<std::array<dvec3, 3>> corners(const std::vector<dvec3>& positions,
                                          const std::vector<std::uint32_t>& indices) {
  std::vector<std::array<dvec3, 3>> out;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    out.push_back({positions[indices[t]], positions[indices[t + 1]], positions[indices[t + 2]]});
  }
  return out;
}

// Whether (x, y) lies in one of the triangles, seen from above.
bool covered(const rad::ClusteredTriangles& mesh, double x, double y) {
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                c = mesh.positions[mesh.indices[t + 2]];
    const auto edge = [&](dvec3 p, dvec3 q) {
      return (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x);
    };
    const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
    if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0)) return true;
  }
  return false;
}

TEST(VertexClustering, ACoarseMeshComesBackAsItWas) {
  // Vertices 0.1 apart, cubes of 0.05: none shares one.
  const Grid g = grid(10, 0.5);
  const rad::ClusteredTriangles out = rad::cluster_vertices(g.positions, g.indices, 0.05);
  EXPECT_EQ(out.positions.size(), g.positions.size());
  EXPECT_EQ(corners(out.positions, out.indices), corners(g.positions, g.indices));
}

TEST(VertexClustering, ADenseFlatGridDrawsFewTrianglesAndStaysFlatAndCovered) {
  // 200 x 200 quads (80,000 triangles) in cubes of 0.02: about four vertices to a cube.
  const double z = 0.3;
  const Grid g = grid(200, z);
  const double cell = 0.02;
  const rad::ClusteredTriangles out = rad::cluster_vertices(g.positions, g.indices, cell);
  EXPECT_LT(out.indices.size(), g.indices.size() / 3) << "a third of the triangles or fewer";
  EXPECT_GT(out.indices.size(), 0u);
  for (const dvec3& p : out.positions) {
    EXPECT_NEAR(p.z, z, 1e-15);  // the mean of points on a plane lies on it
    EXPECT_GE(p.x, 0.0);
    EXPECT_LE(p.x, 1.0);
  }
  // Everything more than a cube inside the square is still covered.
  int holes = 0;
  for (int j = 0; j <= 40; ++j) {
    for (int i = 0; i <= 40; ++i) {
      const double x = cell + (1.0 - 2 * cell) * i / 40.0, y = cell + (1.0 - 2 * cell) * j / 40.0;
      holes += !covered(out, x, y);
    }
  }
  EXPECT_EQ(holes, 0);
}

TEST(VertexClustering, CollapsedAndRepeatedTrianglesAreDropped) {
  // Vertices 0 and 1 share a cube; triangle 0 collapses. Triangles 1 and 2 are one triangle in
  // both windings, and 3 repeats 1: one of the three stays, the first.
  const std::vector<dvec3> positions = {
      {0.0, 0.0, 0.0}, {0.001, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {5.0, 5.0, 5.0}};
  const std::vector<std::uint32_t> indices = {0, 1, 3, 1, 2, 3, 1, 3, 2, 2, 3, 1};
  const rad::ClusteredTriangles out = rad::cluster_vertices(positions, indices, 0.1);
  ASSERT_EQ(out.indices.size(), 3u);
  ASSERT_EQ(out.positions.size(), 3u) << "vertex 4 is not used";
  EXPECT_EQ(out.positions[out.indices[0]], dvec3(0.0005, 0.0, 0.0));  // 0 and 1 at their mean
  EXPECT_EQ(out.positions[out.indices[1]], dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(out.positions[out.indices[2]], dvec3(0.0, 1.0, 0.0));
  // The one kept is triangle 1, and it stood for a face of the other winding too (triangle 2).
  ASSERT_EQ(out.source.size(), 1u);
  EXPECT_EQ(out.source[0], 1u);
  EXPECT_EQ(out.one_winding[0], 0u);
}

TEST(VertexClustering, RepeatsOfOneWindingKeepIt) {
  // Triangles 0 and 1 are the same corners the same way round (1 turned); 2 stands alone.
  const std::vector<dvec3> positions = {
      {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {3.0, 0.0, 0.0}, {3.0, 1.0, 0.0}};
  const std::vector<std::uint32_t> indices = {0, 1, 2, 1, 2, 0, 1, 3, 4};
  const rad::ClusteredTriangles out = rad::cluster_vertices(positions, indices, 0.1);
  ASSERT_EQ(out.source, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_EQ(out.one_winding, (std::vector<std::uint8_t>{1, 1}));
}

TEST(VertexClustering, AcrossACreaseVerticesStayOnTheirOwnSurfaces) {
  // A floor's triangle and a wall's, with a corner each in one cube: facing up and facing +x,
  // they do not merge, while the same two facing alike do.
  const std::vector<dvec3> positions = {{0.0, 0.0, 0.0},  {-1.0, 0.0, 0.0}, {-1.0, 1.0, 0.0},
                                        {0.01, 0.0, 0.0}, {0.01, 1.0, 0.0}, {0.01, 0.0, 1.0}};
  const std::vector<std::uint32_t> indices = {0, 1, 2, 3, 4, 5};
  const std::vector<dvec3> crease = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1},
                                     {1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(rad::cluster_vertices(positions, indices, 0.1, crease).positions.size(), 6u);
  const std::vector<dvec3> alike(6, dvec3(0, 0, 1));
  const rad::ClusteredTriangles merged = rad::cluster_vertices(positions, indices, 0.1, alike);
  EXPECT_EQ(merged.positions.size(), 5u);
  EXPECT_EQ(merged.positions[0], dvec3(0.005, 0.0, 0.0));
  // The bins: a face of the cube and a 4 x 4 grid on it, 96 in all.
  EXPECT_NE(rad::direction_bin({0, 0, 1}), rad::direction_bin({1, 0, 0}));
  EXPECT_NE(rad::direction_bin({0, 0, 1}), rad::direction_bin({0, 0, -1}));
  EXPECT_EQ(rad::direction_bin({0.01, 0.01, 1}), rad::direction_bin({0.02, 0.0, 1}));
  int most = 0;
  for (const dvec3& d :
       {dvec3(1, 1, 1), dvec3(-1, -1, -1), dvec3(0, -1, 0), dvec3(-0.2, 0.1, -1)}) {
    const int bin = rad::direction_bin(d);
    EXPECT_GE(bin, 0);
    most = std::max(most, bin);
  }
  EXPECT_LT(most, 96);
}

TEST(VertexClustering, NoCellOrTooFineAGridMergesNothing) {
  const Grid g = grid(20, 0.0);
  for (const double cell : {0.0, -1.0, 1e-9}) {  // 1e-9: 1e9 cubes along an axis, over 2^21
    const rad::ClusteredTriangles out = rad::cluster_vertices(g.positions, g.indices, cell);
    EXPECT_EQ(corners(out.positions, out.indices), corners(g.positions, g.indices)) << cell;
  }
}

}  // namespace
