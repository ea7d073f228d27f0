// The area-to-area triangle form factor (radiosity/form_factors/element_form_factor.h): its error
// and its time per pair against the quadrature's depth, on the pairs the near field meets. Results
// in BENCHMARKS.md ("The near field's area integrals").
//
//   bench_area_quadrature
//
// - touching: two triangles sharing an edge, folded 5 to 55 degrees, random third corners;
// - apart: the same at 30 degrees with a gap of 0.2 to 3 edge lengths between them;
// - Howell: the unit floor and a wall over its edge, 0.1 or 1 high, on it or a little above it,
//   against the closed form (C-14, by additivity for a wall off the floor).
// The first two kinds' errors are relative to the same pair at 6 x the near ratio and 8 splits.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "radiosity/form_factors/element_form_factor.h"
#include "tests/support/analytic_form_factors.h"

namespace {

using glm::dvec3;
using rad::AreaQuadrature;
using rad::Triangle;

dvec3 normal_of(const Triangle& t) {
  return glm::normalize(glm::cross(t[1] - t[0], t[2] - t[0]));
}

struct Pair {
  Triangle from, to;
};

void report(const char* kind, const std::vector<Pair>& pairs, const AreaQuadrature& q) {
  double worst = 0.0, sum = 0.0, seconds = 0.0;
  for (const Pair& p : pairs) {
    const dvec3 nf = normal_of(p.from), nt = normal_of(p.to);
    const double reference = rad::triangle_form_factor(p.from, nf, p.to, nt, {6.0, 8});
    const auto start = std::chrono::steady_clock::now();
    const double factor = rad::triangle_form_factor(p.from, nf, p.to, nt, q);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double error = std::abs(factor / reference - 1.0);
    worst = std::max(worst, error);
    sum += error;
  }
  std::printf("| %s | %.1f | %d | %.2e | %.2e | %.1f |\n", kind, q.near_field_ratio, q.max_depth,
              sum / pairs.size(), worst, 1e6 * seconds / pairs.size());
}

}  // namespace

int main() {
  std::mt19937 random(1);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  std::vector<Pair> touching, apart;
  for (int i = 0; i < 300; ++i) {
    const double fold = (5.0 + 50.0 * (i % 10) / 9.0) * std::numbers::pi / 180.0;
    const dvec3 third(0.5 + 0.3 * jitter(random), 0.8 + 0.3 * jitter(random), 0.0);
    const double out = 0.8 + 0.3 * jitter(random);
    const dvec3 other(0.5 + 0.3 * jitter(random), -out * std::cos(fold), out * std::sin(fold));
    touching.push_back(
        {{dvec3(0, 0, 0), dvec3(1, 0, 0), third}, {dvec3(1, 0, 0), dvec3(0, 0, 0), other}});
  }
  for (int i = 0; i < 300; ++i) {
    const double gap = 0.2 + 2.8 * (i % 10) / 9.0;
    const double fold = 30.0 * std::numbers::pi / 180.0;
    const dvec3 o(0, -gap, 0);
    apart.push_back(
        {{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(0.5 + 0.3 * jitter(random), 0.8, 0)},
         {o + dvec3(1, 0, 0), o,
          o + dvec3(0.5 + 0.3 * jitter(random), -0.8 * std::cos(fold), 0.8 * std::sin(fold))}});
  }
  std::printf(
      "| pairs | near ratio | splits | mean error | worst | us a pair |\n| --- | ---: | ---: | "
      "---: | ---: | ---: |\n");
  const AreaQuadrature settings[] = {{2.0, 4}, {2.0, 3}, {2.0, 2}, {2.0, 1},
                                     {1.0, 4}, {0.5, 4}, {0.0, 0}};
  for (const AreaQuadrature& q : settings) report("touching", touching, q);
  for (const AreaQuadrature& q : settings) report("apart", apart, q);
  // Howell's floor and wall: the floor (1 x 1 at z = 0) to a wall over its edge y = 0 from
  // z = low to z = high, each as two triangles.
  std::printf("\n| wall | near ratio | splits | error |\n| --- | ---: | ---: | ---: |\n");
  for (const double height : {0.1, 1.0}) {
    for (const double low : {0.0, 0.003, 0.01, 0.05}) {
      const double high = low + height;
      const Triangle floor[2] = {{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0)},
                                 {dvec3(0, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0)}};
      const Triangle wall[2] = {{dvec3(0, 0, low), dvec3(0, 0, high), dvec3(1, 0, high)},
                                {dvec3(0, 0, low), dvec3(1, 0, high), dvec3(1, 0, low)}};
      using rad::test::perpendicular_rectangles_common_edge;
      const double exact = perpendicular_rectangles_common_edge(1, 1, high) -
                           (low > 0.0 ? perpendicular_rectangles_common_edge(1, 1, low) : 0.0);
      for (const AreaQuadrature& q : {AreaQuadrature{2.0, 4}, AreaQuadrature{2.0, 2}}) {
        double factor = 0.0;
        for (const Triangle& from : floor) {
          for (const Triangle& to : wall) {
            factor += 0.5 * rad::triangle_form_factor(from, dvec3(0, 0, 1), to, dvec3(0, 1, 0), q);
          }
        }
        std::printf("| %.1f high, %.3f above the floor | %.1f | %d | %.2e |\n", height, low,
                    q.near_field_ratio, q.max_depth, factor / exact - 1.0);
      }
    }
  }
  return 0;
}
