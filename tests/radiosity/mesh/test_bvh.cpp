// The bounding volume hierarchy under the shadow rays and the hemicube's culling: hand-made
// occlusion cases, boxes, and brute force on random triangles.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/element_mesh_builder.h"

namespace rad {
namespace {

using glm::dvec3;
using test::MeshBuilder;
using test::perpendicular_rectangles;
using test::RectanglePair;

ElementMesh stacked_triangles(const std::vector<double>& heights) {
  MeshBuilder builder;
  for (double z : heights) builder.add_triangle(dvec3(0, 0, z), dvec3(2, 0, z), dvec3(0, 2, z));
  return builder.finish();
}

TEST(Bvh, SegmentsThroughATriangleAreOccluded) {
  const ElementMesh mesh = stacked_triangles({1.0});
  const Bvh bvh(mesh);
  EXPECT_TRUE(bvh.occluded(dvec3(0.5, 0.5, 0), dvec3(0.5, 0.5, 2)));
  EXPECT_TRUE(bvh.occluded(dvec3(0.5, 0.5, 2), dvec3(0.2, 0.6, 0)));      // either direction
  EXPECT_FALSE(bvh.occluded(dvec3(0.5, 0.5, 0), dvec3(0.5, 0.5, 2), 0));  // ignored
  EXPECT_FALSE(bvh.occluded(dvec3(0.5, 0.5, 0), dvec3(0.5, 0.5, 0.9)));   // ends before
  EXPECT_FALSE(bvh.occluded(dvec3(1.5, 1.5, 0), dvec3(1.5, 1.5, 2)));     // passes beside
  EXPECT_FALSE(bvh.occluded(dvec3(0.5, 0.5, 0), dvec3(0.5, 0.5, 1)));     // ends on it
  EXPECT_FALSE(bvh.occluded(dvec3(0.5, 0.5, 1), dvec3(0.7, 0.2, 3)));     // starts on it
}

TEST(Bvh, RaysThroughSharedEdgesAndVerticesAreBlocked) {
  MeshBuilder builder;
  builder.add_quad(dvec3(0, 0, 1), dvec3(1, 0, 0), dvec3(0, 1, 0), 4);
  const ElementMesh mesh = builder.finish();
  const Bvh bvh(mesh);
  for (const dvec3 through : {dvec3(0.5, 0.5, 1), dvec3(0.25, 0.5, 1), dvec3(0.375, 0.375, 1),
                              dvec3(0.625, 0.125, 1), dvec3(0.75, 0.3, 1)}) {
    EXPECT_TRUE(bvh.occluded(dvec3(through.x, through.y, 0), dvec3(through.x, through.y, 2)));
    EXPECT_TRUE(bvh.occluded(dvec3(0.1, 0.9, 0), 2.0 * through - dvec3(0.1, 0.9, 0)));
  }
}

// A floor and a wall, each of several elements, meeting at an edge: rays between points of the
// two near the edge pass no element but the ones they start and end on.
TEST(Bvh, SurfacesMeetingAtAnEdgeDoNotBlockEachOther) {
  const RectanglePair rectangles = perpendicular_rectangles(1, 1, 1, 4, 4);
  const Bvh bvh(rectangles.mesh);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, -6.0 * unit(random));  // down to 1e-6 from the edge
    const dvec3 on_floor(scale * unit(random), unit(random), 0.0);
    const dvec3 on_wall(0.0, unit(random), scale * unit(random));
    ASSERT_FALSE(bvh.occluded(on_floor, on_wall)) << trial;
  }
}

TEST(Bvh, IntersectFindsTheNearestHit) {
  const ElementMesh mesh = stacked_triangles({3.0, 1.0, 2.0});
  const Bvh bvh(mesh);
  const auto up = bvh.intersect(dvec3(0.5, 0.25, 0), dvec3(0, 0, 2));
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(up->element, 1u);
  EXPECT_DOUBLE_EQ(up->t, 0.5);
  EXPECT_NEAR(up->barycentric.x, 0.25, 1e-15);
  EXPECT_NEAR(up->barycentric.y, 0.125, 1e-15);
  EXPECT_FALSE(bvh.intersect(dvec3(0.5, 0.25, 0), dvec3(0, 0, 2), 0.4).has_value());
  EXPECT_EQ(bvh.intersect(dvec3(0.5, 0.25, 0), dvec3(0, 0, 1), 10.0, 1)->element, 2u);
  EXPECT_EQ(bvh.intersect(dvec3(0.5, 0.25, 5), dvec3(0, 0, -1))->element, 0u);
  EXPECT_FALSE(bvh.intersect(dvec3(0.5, 0.25, 5), dvec3(0, 0, 1)).has_value());  // away
  EXPECT_FALSE(bvh.intersect(dvec3(-1, 0.5, 1), dvec3(1, 0, 0)).has_value());    // in-plane
  EXPECT_FALSE(bvh.intersect(dvec3(3, 3, 0), dvec3(0, 0, 1)).has_value());       // beside
}

// Whether an element other than the ignored ones has a box overlapping [low, high].
bool any_other_in_box(const Bvh& bvh, dvec3 low, dvec3 high, std::uint32_t ignore_a = no_element,
                      std::uint32_t ignore_b = no_element) {
  return bvh.any_element_in_box(low, high, [&](std::uint32_t element, dvec3, dvec3, dvec3) {
    return element != ignore_a && element != ignore_b;
  });
}

TEST(Bvh, EmptyMeshHitsNothing) {
  const ElementMesh mesh;
  const Bvh bvh(mesh);
  EXPECT_FALSE(bvh.occluded(dvec3(0), dvec3(1)));
  EXPECT_FALSE(bvh.intersect(dvec3(0), dvec3(1)).has_value());
  EXPECT_FALSE(any_other_in_box(bvh, dvec3(-1), dvec3(1)));
}

TEST(Bvh, FindsElementsOverlappingABox) {
  const ElementMesh mesh = stacked_triangles({1.0, 2.0});
  const Bvh bvh(mesh);
  EXPECT_TRUE(any_other_in_box(bvh, dvec3(0.5, 0.5, 0.5), dvec3(0.6, 0.6, 1.5)));
  EXPECT_FALSE(any_other_in_box(bvh, dvec3(0.5, 0.5, 0.5), dvec3(0.6, 0.6, 1.5), 0));
  EXPECT_FALSE(any_other_in_box(bvh, dvec3(0.5, 0.5, 1.1), dvec3(0.6, 0.6, 1.9)));
  EXPECT_FALSE(any_other_in_box(bvh, dvec3(2.5, 2.5, 0), dvec3(3, 3, 3)));
  EXPECT_TRUE(any_other_in_box(bvh, dvec3(0), dvec3(3), 0));
  EXPECT_FALSE(any_other_in_box(bvh, dvec3(0), dvec3(3), 0, 1));
  // The corners handed to the predicate are the element's own (to rounding).
  bool corners_match = true;
  bvh.any_element_in_box(dvec3(0), dvec3(3), [&](std::uint32_t element, dvec3 a, dvec3 b, dvec3 c) {
    corners_match &= glm::distance(a, mesh.corner(element, 0)) < 1e-14 &&
                     glm::distance(b, mesh.corner(element, 1)) < 1e-14 &&
                     glm::distance(c, mesh.corner(element, 2)) < 1e-14;
    return false;
  });
  EXPECT_TRUE(corners_match);
}

// Where origin + t direction, t_min < t < t_max, crosses element e, by plain plane intersection
// and inside-edge tests; nothing where it does not.
std::optional<double> crossing(const ElementMesh& mesh, std::uint32_t e, dvec3 origin,
                               dvec3 direction, double t_min, double t_max) {
  const dvec3 a = mesh.corner(e, 0), b = mesh.corner(e, 1), c = mesh.corner(e, 2);
  const dvec3 normal = glm::cross(b - a, c - a);
  const double along = glm::dot(normal, direction);
  if (along == 0.0) return std::nullopt;
  const double t = glm::dot(normal, a - origin) / along;
  if (!(t > t_min && t < t_max)) return std::nullopt;
  const dvec3 p = origin + t * direction;
  if (glm::dot(glm::cross(b - a, p - a), normal) < 0.0 ||
      glm::dot(glm::cross(c - b, p - b), normal) < 0.0 ||
      glm::dot(glm::cross(a - c, p - c), normal) < 0.0) {
    return std::nullopt;
  }
  return t;
}

bool crosses(const ElementMesh& mesh, std::uint32_t e, dvec3 origin, dvec3 direction, double t_min,
             double t_max) {
  return crossing(mesh, e, origin, direction, t_min, t_max).has_value();
}

// The nearest hit, for every triangle.
std::optional<Hit> brute_force_intersect(const ElementMesh& mesh, dvec3 origin, dvec3 direction,
                                         double t_min, double t_max) {
  std::optional<Hit> nearest;
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    const std::optional<double> t = crossing(mesh, e, origin, direction, t_min, t_max);
    if (t && (!nearest || *t < nearest->t)) nearest = Hit{e, *t, {}};
  }
  return nearest;
}

ElementMesh random_triangles(int count, std::mt19937& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-0.08, 0.08);
  MeshBuilder builder;
  for (int k = 0; k < count; ++k) {
    const dvec3 a(unit(random), unit(random), unit(random));
    builder.add_triangle(a, a + dvec3(offset(random), offset(random), offset(random)),
                         a + dvec3(offset(random), offset(random), offset(random)));
  }
  return builder.finish();
}

TEST(Bvh, AgreesWithBruteForceOnRandomTriangles) {
  std::mt19937 random(11);
  const ElementMesh mesh = random_triangles(3000, random);
  const Bvh bvh(mesh);
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  int hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const dvec3 origin(unit(random), unit(random), unit(random));
    const dvec3 target(unit(random), unit(random), unit(random));
    const auto expected = brute_force_intersect(mesh, origin, target - origin, 0.0, 1.0);
    const auto actual = bvh.intersect(origin, target - origin, 1.0);
    ASSERT_EQ(actual.has_value(), expected.has_value()) << trial;
    if (expected) {
      ++hits;
      EXPECT_EQ(actual->element, expected->element) << trial;
      EXPECT_NEAR(actual->t, expected->t, 1e-12) << trial;
    }
    const auto inner = brute_force_intersect(mesh, origin, target - origin, 1e-7, 1.0 - 1e-7);
    ASSERT_EQ(bvh.occluded(origin, target), inner.has_value()) << trial;
  }
  EXPECT_GT(hits, 1000);  // both outcomes are well represented
  EXPECT_LT(hits, 2900);
}

TEST(Bvh, ASubtreesElementsAreItsLeavesAndTheCrossingsAreTheHits) {
  std::mt19937 random(7);
  const ElementMesh mesh = random_triangles(2000, random);
  const Bvh bvh(mesh, 8);
  // The root's subtree is every element once, and a leaf's subtree is its own elements.
  const auto root = bvh.subtree_elements(0);
  std::vector<std::uint32_t> all(root.begin(), root.end());
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), mesh.element_count());
  for (std::uint32_t e = 0; e < all.size(); ++e) ASSERT_EQ(all[e], e);
  std::uint32_t classified = 0;  // the node classified last, which a leaf visited is
  std::size_t leaves = 0;
  bvh.cull(
      1u,
      [&](std::uint32_t node, const dvec3&, const dvec3&, std::uint32_t state) {
        classified = node;
        return state;
      },
      [&](std::span<const std::uint32_t> leaf, std::uint32_t) {
        ++leaves;
        const auto last = bvh.subtree_elements(classified);
        EXPECT_EQ(leaf.data(), last.data());
        EXPECT_EQ(leaf.size(), last.size());
      });
  EXPECT_GT(leaves, 100u);
  // crossings() lists every element crossing the open segment, its whole length, as a plain test
  // of each finds.
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  std::size_t crossings = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const dvec3 origin(unit(random), unit(random), unit(random));
    const dvec3 target(unit(random), unit(random), unit(random));
    std::vector<std::uint32_t> crossed, expected;
    bvh.crossings(origin, target, crossed);
    std::sort(crossed.begin(), crossed.end());
    for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
      if (crosses(mesh, e, origin, target - origin, 0.0, 1.0)) expected.push_back(e);
    }
    EXPECT_EQ(crossed, expected) << trial;
    crossings += expected.size();
  }
  EXPECT_GT(crossings, 300u);
}

TEST(Bvh, StaysShallowAtAHundredThousandElements) {
  // Its build time is a benchmark's business, not a test's (shared machines are noisy).
  std::mt19937 random(5);
  const ElementMesh mesh = random_triangles(100000, random);
  const Bvh bvh(mesh);
  ::testing::Test::RecordProperty("bvh_depth_100k", bvh.depth());
  EXPECT_LT(bvh.depth(), 60);
  EXPECT_LT(bvh.node_count(), 2 * mesh.element_count());
}

}  // namespace
}  // namespace rad
