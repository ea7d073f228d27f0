// The contour formula and the hemisphere clip against Howell's closed forms
// (tests/support/analytic_form_factors.h) and against conservation: a point enclosed by
// polygons sees exactly its whole hemisphere.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "radiosity/form_factors/polygon_form_factor.h"
#include "tests/support/analytic_form_factors.h"

namespace rad {
namespace {

using glm::dvec3;
using Polygon = std::vector<dvec3>;

Polygon rectangle(dvec3 origin, dvec3 u, dvec3 v) {
  return {origin, origin + u, origin + u + v, origin + v};
}

Polygon regular_polygon(int sides, double circumradius, double height) {
  Polygon polygon;
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    polygon.emplace_back(circumradius * std::cos(angle), circumradius * std::sin(angle), height);
  }
  return polygon;
}

double clipped_form_factor(dvec3 point, dvec3 normal, const Polygon& polygon) {
  const Polygon visible = clip_polygon_to_hemisphere(point, normal, polygon);
  return visible.empty() ? 0.0 : point_to_polygon_form_factor(point, normal, visible);
}

// The six inward faces of the box [low, high], each a rectangle.
std::vector<Polygon> box_faces(dvec3 low, dvec3 high) {
  const dvec3 size = high - low;
  const dvec3 x(size.x, 0, 0), y(0, size.y, 0), z(0, 0, size.z);
  return {rectangle(low, x, y),     rectangle(low + z, x, y), rectangle(low, x, z),
          rectangle(low + y, x, z), rectangle(low, y, z),     rectangle(low + x, y, z)};
}

TEST(PolygonFormFactor, MatchesCornerRectangle) {
  const double cases[][3] = {{1, 1, 1}, {2, 0.5, 1}, {0.1, 3, 0.7}, {5, 5, 0.2}, {1, 2, 10}};
  for (const auto& [a, b, c] : cases) {
    const Polygon target = rectangle(dvec3(0, 0, c), dvec3(a, 0, 0), dvec3(0, b, 0));
    EXPECT_NEAR(point_to_polygon_form_factor(dvec3(0), dvec3(0, 0, 1), target),
                test::differential_to_parallel_rectangle_corner(a, b, c), 1e-13)
        << a << " x " << b << " at " << c;
  }
}

TEST(PolygonFormFactor, MatchesCenteredRectangle) {
  const double cases[][3] = {{1, 1, 1}, {2, 0.5, 1}, {4, 3, 0.25}};
  for (const auto& [a, b, c] : cases) {
    const dvec3 point(0.3, -0.2, 1.5);
    const Polygon target =
        rectangle(point + dvec3(-a / 2, -b / 2, c), dvec3(a, 0, 0), dvec3(0, b, 0));
    EXPECT_NEAR(point_to_polygon_form_factor(point, dvec3(0, 0, 1), target),
                test::differential_to_parallel_rectangle_centered(a, b, c), 1e-13);
  }
}

// An inscribed N-gon falls short of the disk by the missing segments. Scaling it to the disk's
// area (circumradius r sqrt(phi / sin phi), phi = 2 pi / N) removes the first-order difference;
// what remains is of order phi^4, about 1e-8 for N = 256.
TEST(PolygonFormFactor, MatchesCoaxialDiskAsPolygon) {
  const int sides = 256;
  const double phi = 2.0 * std::numbers::pi / sides;
  const double cases[][2] = {{1, 1}, {0.5, 2}, {3, 0.4}};
  for (const auto& [radius, height] : cases) {
    const double disk = test::differential_to_coaxial_disk(radius, height);
    const double equal_area_radius = radius * std::sqrt(phi / std::sin(phi));
    const double inscribed = point_to_polygon_form_factor(dvec3(0), dvec3(0, 0, 1),
                                                          regular_polygon(sides, radius, height));
    const double circumscribed = point_to_polygon_form_factor(
        dvec3(0), dvec3(0, 0, 1), regular_polygon(sides, radius / std::cos(phi / 2), height));
    const double equal_area = point_to_polygon_form_factor(
        dvec3(0), dvec3(0, 0, 1), regular_polygon(sides, equal_area_radius, height));
    EXPECT_LT(inscribed, disk);
    EXPECT_GT(circumscribed, disk);
    EXPECT_NEAR(equal_area, disk, 1e-7) << "r " << radius << " h " << height;
  }
}

TEST(PolygonFormFactor, WindingAndStartingVertexDoNotMatter) {
  const Polygon pentagon = {dvec3(0, 0, 2), dvec3(1, 0, 2.5), dvec3(1.5, 1, 2.2),
                            dvec3(0.5, 1.8, 1.9), dvec3(-0.4, 1, 2)};
  const dvec3 point(0.2, 0.3, 0.1), normal = glm::normalize(dvec3(0.1, -0.2, 1.0));
  const double forward = point_to_polygon_form_factor(point, normal, pentagon);
  Polygon reversed(pentagon.rbegin(), pentagon.rend());
  EXPECT_NEAR(point_to_polygon_form_factor(point, normal, reversed), forward, 1e-15);
  Polygon rotated = pentagon;
  std::rotate(rotated.begin(), rotated.begin() + 2, rotated.end());
  EXPECT_NEAR(point_to_polygon_form_factor(point, normal, rotated), forward, 1e-15);
  EXPECT_GT(forward, 0.05);
}

TEST(PolygonFormFactor, ClipLeavesAPolygonInFrontUntouched) {
  const Polygon triangle = {dvec3(0, 0, 1), dvec3(1, 0, 1), dvec3(0, 1, 2)};
  EXPECT_EQ(clip_polygon_to_hemisphere(dvec3(0), dvec3(0, 0, 1), triangle), triangle);
}

TEST(PolygonFormFactor, ClipRemovesAPolygonBehind) {
  const Polygon triangle = {dvec3(0, 0, -1), dvec3(1, 0, -1), dvec3(0, 1, -0.1)};
  EXPECT_TRUE(clip_polygon_to_hemisphere(dvec3(0), dvec3(0, 0, 1), triangle).empty());
}

TEST(PolygonFormFactor, ClipCutsAStraddlingSquareAtThePlane) {
  // A wall from z = -1 to z = 3 keeps z in [0, 3]: four vertices, two of them new, on the plane.
  const Polygon wall = rectangle(dvec3(0, 2, -1), dvec3(1, 0, 0), dvec3(0, 0, 4));
  const Polygon clipped = clip_polygon_to_hemisphere(dvec3(0), dvec3(0, 0, 1), wall);
  ASSERT_EQ(clipped.size(), 4u);
  int on_plane = 0;
  for (const dvec3& vertex : clipped) {
    EXPECT_GE(vertex.z, 0.0);
    EXPECT_DOUBLE_EQ(vertex.y, 2.0);
    on_plane += vertex.z == 0.0;
  }
  EXPECT_EQ(on_plane, 2);
  const Polygon upper = rectangle(dvec3(0, 2, 0), dvec3(1, 0, 0), dvec3(0, 0, 3));
  EXPECT_NEAR(point_to_polygon_form_factor(dvec3(0), dvec3(0, 0, 1), clipped),
              point_to_polygon_form_factor(dvec3(0), dvec3(0, 0, 1), upper), 1e-15);
}

// A point on the floor of a room whose walls reach below the floor: the clipped walls and the
// ceiling (closed form) must add up to the whole hemisphere.
TEST(PolygonFormFactor, ClippedWallsAndCeilingSumToOne) {
  const dvec3 point(0.4, 0.7, 0.0), normal(0, 0, 1);
  const std::vector<Polygon> faces = box_faces(dvec3(0, 0, -1.5), dvec3(2, 1.5, 1.2));
  double walls = 0.0;
  for (int face = 2; face < 6; ++face) walls += clipped_form_factor(point, normal, faces[face]);
  // The ceiling split at the point into four corner rectangles (Howell B-3 each).
  const double x0 = point.x, x1 = 2.0 - point.x, y0 = point.y, y1 = 1.5 - point.y, c = 1.2;
  const double ceiling_exact = test::differential_to_parallel_rectangle_corner(x0, y0, c) +
                               test::differential_to_parallel_rectangle_corner(x1, y0, c) +
                               test::differential_to_parallel_rectangle_corner(x0, y1, c) +
                               test::differential_to_parallel_rectangle_corner(x1, y1, c);
  EXPECT_NEAR(clipped_form_factor(point, normal, faces[1]), ceiling_exact, 1e-13);
  EXPECT_NEAR(walls + ceiling_exact, 1.0, 1e-12);
  EXPECT_EQ(clipped_form_factor(point + dvec3(0, 0, 1e-3), normal, faces[0]), 0.0);
}

TEST(PolygonFormFactor, TiltedPointInsideABoxSeesItsWholeHemisphere) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const dvec3 point =
        dvec3(1.0, 0.5, 0.8) + 0.4 * dvec3(unit(random), unit(random), unit(random));
    const dvec3 normal = glm::normalize(dvec3(unit(random), unit(random), unit(random)));
    double sum = 0.0;
    for (const Polygon& face : box_faces(dvec3(0), dvec3(2, 1, 1.6))) {
      sum += clipped_form_factor(point, normal, face);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << "trial " << trial;
  }
}

// Gauss-Legendre nodes and weights on [0, 1] by Newton's method on the Legendre polynomial.
void gauss_legendre(int order, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(order, 0.0);
  weights.assign(order, 0.0);
  for (int i = 0; i < order; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (order + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int n = 2; n <= order; ++n) {
        const double p2 = ((2.0 * n - 1.0) * x * p1 - (n - 1.0) * p0) / n;
        p0 = p1;
        p1 = p2;
      }
      derivative = order * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    nodes[i] = 0.5 * (1.0 - x);
    weights[i] = 1.0 / ((1.0 - x * x) * derivative * derivative);
  }
}

// The contour formula integrated over a square shooter by a tensor Gauss rule reproduces the
// area-to-area closed form: the integrand is smooth when the squares are apart.
TEST(PolygonFormFactor, IntegratedOverASquareMatchesOpposedSquares) {
  std::vector<double> nodes, weights;
  gauss_legendre(12, nodes, weights);
  const double cases[][3] = {{1, 1, 1}, {2, 1, 0.5}, {1, 3, 2}};
  for (const auto& [a, b, c] : cases) {
    const Polygon receiver = rectangle(dvec3(0, 0, c), dvec3(a, 0, 0), dvec3(0, b, 0));
    double integral = 0.0;
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 12; ++j) {
        integral += weights[i] * weights[j] *
                    point_to_polygon_form_factor(dvec3(a * nodes[i], b * nodes[j], 0),
                                                 dvec3(0, 0, 1), receiver);
      }
    }
    EXPECT_NEAR(integral, test::parallel_opposed_rectangles(a, b, c), 1e-9)
        << a << " x " << b << " at " << c;
  }
}

}  // namespace
}  // namespace rad
