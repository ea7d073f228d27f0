// Element values to vertex colours (radiosity/output/vertex_colors.h): the area-weighted mean of
// the elements at each vertex, and on a mesh of element groups each group's slope across it, so
// that a group is not shown as a flat blot with a step at its edge.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/vertex_colors.h"
#include "tests/support/scene_builder.h"

namespace rad {
namespace {

using glm::dvec3;

// A unit floor of 90 x 90 quads (triangles of 1/90) in elements of 0.1, patches of 0.2: groups
// of up to 6 x 6 cells.
ElementMesh dense_floor(bool group_elements) {
  Scene scene;
  test::add_grid_quad(scene, dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0),
                      test::add_material(scene, "floor", dvec3(0.5)), 90);
  MeshingOptions options;
  options.max_edge = 0.1;
  options.patch_edge_ratio = 2.0;
  options.group_elements = group_elements;
  return mesh_scene(scene, options);
}

double field(const dvec3& p) {
  return 1.0 + p.x + 0.5 * p.y;
}

// The largest difference between a vertex's colour and the field at the vertex, over the
// vertices at least `margin` inside the floor's edge.
double worst_inside(const ElementMesh& mesh, const std::vector<glm::vec3>& colors, double margin) {
  double worst = 0.0;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const dvec3 p = mesh.vertex_position[v];
    if (std::min({p.x, p.y, 1.0 - p.x, 1.0 - p.y}) < margin) continue;
    worst = std::max(worst, std::abs(double(colors[v].x) - field(p)));
  }
  return worst;
}

TEST(VertexColors, AnElementGroupShowsItsSlopeNotAFlatBlot) {
  // Every group at the field's value at its centre, as a solve would give it, each of its
  // triangles the same: shown as they are, the vertices inside a group all take its one value
  // and miss the field by up to its slope times the group's half width (0.05 x 1.1). With the
  // slopes, a linear field comes back exactly inside (its least-squares gradient is exact, and
  // each vertex's triangles centre on it), except where the limiter holds a slope back.
  const ElementMesh mesh = dense_floor(true);
  ASSERT_TRUE(mesh.grouped());
  std::vector<dvec3> values(mesh.element_count());
  for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
    double area = 0.0;
    dvec3 centre(0.0);
    for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1]; ++e) {
      area += mesh.area[e];
      centre += mesh.area[e] * mesh.centroid[e];
    }
    for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1]; ++e) {
      values[e] = dvec3(field(centre / area));
    }
  }
  ElementMesh flat = mesh;
  flat.group_first_element.clear();
  flat.element_group.clear();
  const double as_they_are = worst_inside(flat, element_to_vertex_colors(flat, values), 0.15);
  const double sloped = worst_inside(mesh, element_to_vertex_colors(mesh, values), 0.15);
  EXPECT_GT(as_they_are, 0.03);
  EXPECT_LT(sloped, 0.01);
}

TEST(VertexColors, SlopesNeverLeaveTheNeighboursRangeNorTouchAnUngroupedMesh) {
  // A step: the left half 1, the right half 3. No vertex may show less than 1 or more than 3,
  // and a mesh without groups is the plain mean of the elements at each vertex.
  for (const bool grouped : {true, false}) {
    const ElementMesh mesh = dense_floor(grouped);
    ASSERT_EQ(mesh.grouped(), grouped);
    std::vector<dvec3> values(mesh.element_count());
    for (std::uint32_t g = 0; g < (grouped ? mesh.group_count() : mesh.element_count()); ++g) {
      const std::uint32_t first = grouped ? mesh.group_first_element[g] : g;
      const std::uint32_t last = grouped ? mesh.group_first_element[g + 1] : g + 1;
      const double value = mesh.centroid[first].x < 0.5 ? 1.0 : 3.0;
      for (std::uint32_t e = first; e < last; ++e) values[e] = dvec3(value);
    }
    const std::vector<glm::vec3> colors = element_to_vertex_colors(mesh, values);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      EXPECT_GE(colors[v].x, 1.0f - 1e-6f) << "vertex " << v;
      EXPECT_LE(colors[v].x, 3.0f + 1e-6f) << "vertex " << v;
      if (!grouped) {
        double weighted = 0.0, area = 0.0;
        for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
             ++k) {
          weighted += mesh.area[mesh.vertex_elements[k]] * values[mesh.vertex_elements[k]].x;
          area += mesh.area[mesh.vertex_elements[k]];
        }
        EXPECT_FLOAT_EQ(colors[v].x, float(weighted / area)) << "vertex " << v;
      }
    }
  }
}

TEST(VertexColors, OneMadeOnceGivesEveryCallWhatAFreshOneGives) {
  // The viewer's worker keeps one per geometry and calls it several times a second, with the
  // values of a mesh whose materials were edited: what it keeps must not depend on the values.
  const ElementMesh mesh = dense_floor(true);
  ASSERT_TRUE(mesh.grouped());
  const VertexColors kept(mesh);
  for (int call = 0; call < 3; ++call) {
    std::vector<dvec3> values(mesh.element_count());
    for (std::size_t e = 0; e < values.size(); ++e) {
      const dvec3 c = mesh.centroid[e];
      values[e] = dvec3(1.0 + call + c.x * c.y, std::sin(5.0 * c.x + call), c.y * c.y);
    }
    EXPECT_EQ(kept(values), element_to_vertex_colors(mesh, values)) << "call " << call;
    ElementMesh edited = mesh;
    for (dvec3& rho : edited.reflectance) rho = dvec3(0.25 * call);
    EXPECT_EQ(kept(values), element_to_vertex_colors(edited, values)) << "call " << call;
  }
}

}  // namespace
}  // namespace rad
