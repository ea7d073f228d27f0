#pragma once
// Vertex clustering (Rossignac & Borrel 1993): the vertices that fall in one cube of a grid are
// merged into one at their mean, and the triangles that collapse are dropped. For the sky's
// depth maps (renderer/lights/sky.h), which see a scene at a known pixel size: a dense mesh
// (a scan, a sculpt, a game asset) draws many triangles per pixel, each costing a software
// rasteriser what a large one does, while the depths a map stores move by at most about a cube
// when the cube is a pixel. Where no two vertices share a cube the mesh comes back as it was.
//
// The merged surface is connected as the mesh was (an edge shared stays shared), lies within a
// cube of it, and keeps the flat parts flat (the mean of points on a plane lies on it). With
// normals given, only vertices that also face about the same way merge (one of 96 bins of
// directions, about 21 degrees across), so that across a crease (a floor meeting a wall, a foot
// on the floor) nothing moves out of its surface: the floor's vertex drawn up to the wall's would
// lift the floor's edge in front of the floor itself. What is lost is detail finer than a cube:
// a rod thinner than one becomes a line, which a map does not reliably see at its pixels'
// centres anyway.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace rad {

struct ClusteredTriangles {
  std::vector<glm::dvec3> positions;
  std::vector<std::uint32_t> indices;  // three per triangle, into positions
  // Per triangle: the input triangle it is (the first of those on its merged corners), and 1
  // where all of those ran the corners the same way round, 0 where one faced the other way (a
  // thin plate's two sides merged into one triangle, which then stands for both).
  std::vector<std::uint32_t> source;
  std::vector<std::uint8_t> one_winding;
};

// The triangles `indices` (three per triangle, into `positions`) with their vertices merged per
// cube of edge `cell`, the grid's corner at the bounds of the vertices they use, and where
// `normals` (one per position, or empty) are given per bin of direction too. A triangle with two
// corners merged is dropped, and of triangles on the same three merged vertices (in either
// winding) one is kept. Only the vertices the triangles use come back, in the order of first
// use. `cell` <= 0, or a grid of more than 2^19 cubes along an axis: the triangles as given
// (their vertices renumbered the same way).
ClusteredTriangles cluster_vertices(std::span<const glm::dvec3> positions,
                                    std::span<const std::uint32_t> indices, double cell,
                                    std::span<const glm::dvec3> normals = {});

// The bin (0 .. 6 bands^2 - 1) of a direction: the cube's face it points through, and a
// bands x bands grid on it (4 x 4 for clustering, 96 bins about 21 degrees across).
int direction_bin(glm::dvec3 direction, int bands = 4);

}  // namespace rad
