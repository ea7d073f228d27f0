// The sky by parallel passes (renderer/lights/sky.h): error against K and time, on the open box
// of test_lights.cpp's Sky.FloorOfAnOpenBoxSeesTheSkyThroughItsOpening (closed form: the floor's
// mean irradiance is S F, F = parallel_opposed_rectangles(1, 1, 1)) and on a dense scene of
// blocks on a floor against the hemicube sky (one hemicube per element, N = 256). Also the
// alternative estimator: V_k from counted pixels (LightBuffers::add_parallel_flux) instead of the
// depth map. Results in BENCHMARKS.md ("The sky by parallel passes").
//
//   bench_sky [--city-edge L] [--directions 16,32,...] [--seeds S] [--skip-hemicube]
//
// With --scene FILE, a glTF file meshed as the bake meshes it instead: the sky's passes with
// their maps' vertices merged per cube of each of --cluster P,... pixels (SkyOptions::
// cluster_pixels; 0, the elements as they are, first), their time and triangles per pass, and
// each one's sky against the first one's, per element.
//
//   bench_sky --scene FILE [--cluster 0,1,2] [--directions 256]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/solve/lights.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "renderer/lights/sky.h"
#include "tests/support/analytic_form_factors.h"
#include "tests/support/scene_builder.h"
#include "tests/support/sky_rays.h"

namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One element per triangle piece, ungrouped: each element's own sky, as the rays see it.
rad::MeshingOptions ungrouped(double max_edge = 0.0) {
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  meshing.group_elements = false;
  return meshing;
}

rad::ElementMesh mesh_of(const rad::Scene& scene, double max_edge) {
  return rad::mesh_scene(scene, ungrouped(max_edge));
}

// An 8 x 8 floor with a 3 x 3 grid of blocks of different heights: partial sky everywhere
// between them, fronts and backs of walls, and the blocks' roofs fully open.
rad::Scene city() {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_quad(scene, {-4, -4, 0}, {4, -4, 0}, {4, 4, 0}, {-4, 4, 0}, grey);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const dvec3 low(-3.2 + 2.3 * i, -3.0 + 2.2 * j, 0.0);
      rad::test::add_block_outside(scene, low, low + dvec3(1.3, 1.1, 0.4 + 0.35 * (3 * i + j)),
                                   grey);
    }
  }
  return scene;
}

// The pixel-counting estimator: V_k = visible projected area / (A cos theta), with the same
// directions and the same ratio.
// The passes' sky, one channel of it (these scenes have no glass: the three are equal).
std::vector<double> pass_fractions(const rad::ElementMesh& mesh,
                                   const rad::gl::SkyOptions& options) {
  std::vector<double> grey;
  for (const glm::dvec3& f : rad::gl::sky_fractions(mesh, options)) grey.push_back(f.x);
  return grey;
}

std::vector<double> counted_fractions(const rad::ElementMesh& mesh, int directions) {
  rad::gl::LightBufferOptions options;
  options.items = true;
  rad::gl::LightBuffers buffers(mesh, options);
  std::vector<dvec3> flux(mesh.element_count(), dvec3(0.0));
  std::vector<double> weight(mesh.element_count(), 0.0);
  for (const dvec3& w : rad::gl::sky_directions(directions, 1)) {
    buffers.add_parallel_flux(-w, dvec3(1.0), flux);
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      weight[e] += std::max(0.0, glm::dot(mesh.normal[e], w));
    }
  }
  std::vector<double> fraction(mesh.element_count());
  for (std::size_t e = 0; e < fraction.size(); ++e) {
    fraction[e] = weight[e] > 0 ? flux[e].x / mesh.area[e] / weight[e] : 0.0;
  }
  return fraction;
}

// The hemicube sky, one hemicube per element (each its own patch).
std::vector<double> hemicube_fractions(const rad::ElementMesh& mesh, int resolution) {
  rad::gl::HemicubeOptions options;
  options.resolution = resolution;
  rad::gl::HemicubeFormFactors rows(mesh, options);
  std::vector<dvec3> irradiance(mesh.element_count(), dvec3(0.0));
  rad::add_sky_irradiance(mesh, dvec3(1.0), rows, irradiance);
  std::vector<double> fraction(mesh.element_count());
  for (std::size_t e = 0; e < fraction.size(); ++e) fraction[e] = irradiance[e].x;
  return fraction;
}

struct Compared {
  double mean = 0.0;   // relative error of sum A H
  double l1 = 0.0;     // sum A |H - H_ref| / sum A H_ref
  double worst = 0.0;  // largest |H - H_ref| of one element (in units of S)
};

Compared compare(const rad::ElementMesh& mesh, const std::vector<double>& got,
                 const std::vector<double>& reference) {
  double got_total = 0, reference_total = 0, difference = 0;
  Compared c;
  for (std::size_t e = 0; e < got.size(); ++e) {
    got_total += mesh.area[e] * got[e];
    reference_total += mesh.area[e] * reference[e];
    difference += mesh.area[e] * std::abs(got[e] - reference[e]);
    c.worst = std::max(c.worst, std::abs(got[e] - reference[e]));
  }
  c.mean = got_total / reference_total - 1.0;
  c.l1 = difference / reference_total;
  return c;
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(std::stoi(item));
  return values;
}

std::vector<double> parse_doubles(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(std::stod(item));
  return values;
}

// The mean, the 99th percentile and the largest of |a - b|.
struct Spread {
  double mean = 0.0, p99 = 0.0, worst = 0.0;
};
Spread spread(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t k = 0; k < a.size(); ++k) d.push_back(std::abs(a[k] - b[k]));
  if (d.empty()) return {};
  std::sort(d.begin(), d.end());
  double sum = 0.0;
  for (const double x : d) sum += x;
  return {sum / d.size(), d[d.size() * 99 / 100], d.back()};
}

// --scene: the sky of a file's mesh with its maps' vertices merged at each cluster size, against
// the first size's on every element, and against exact visibility (rays, the same directions and
// points) on 2,000 elements drawn at random.
int bench_scene(const std::string& file, const std::vector<double>& clusters, int directions) {
  const rad::Scene scene = rad::load_gltf(file);
  const rad::ElementMesh mesh = rad::mesh_scene(scene, ungrouped());
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("%s: %zu triangles, %zu elements, K = %d\n", file.c_str(), scene.triangle_count(),
              mesh.element_count(), directions);
  std::mt19937_64 random(7);
  std::vector<std::uint32_t> sample;
  for (int k = 0; k < 2000 && mesh.element_count() > 0; ++k) {
    sample.push_back(static_cast<std::uint32_t>(random() % mesh.element_count()));
  }
  const auto rays_start = Clock::now();
  const std::vector<double> exact = rad::test::ray_sky_fractions(mesh, sample, directions);
  std::printf("rays on %zu elements: %.2f s\n", sample.size(), seconds_since(rays_start));
  std::printf(
      "cluster_pixels,triangles_per_pass,seconds,mean_error,l1,p99_abs,worst_abs,"
      "rays_mean_abs,rays_p99_abs,rays_worst_abs\n");
  std::vector<double> reference;
  for (const double pixels : clusters) {
    rad::gl::SkyOptions options;
    options.directions = directions;
    options.cluster_pixels = pixels;
    const auto start = Clock::now();
    rad::gl::SkyPasses passes(mesh, options);
    const std::size_t triangles = passes.triangles_per_pass();
    passes.render(passes.total());
    std::vector<double> fraction;
    for (const glm::dvec3& f : passes.fractions()) fraction.push_back(f.x);
    fraction.resize(mesh.element_count());  // the fronts (no back sides compared)
    const double seconds = seconds_since(start);
    if (reference.empty()) reference = fraction;
    const Compared c = compare(mesh, fraction, reference);
    std::vector<double> differences;
    for (std::size_t e = 0; e < fraction.size(); ++e) {
      differences.push_back(std::abs(fraction[e] - reference[e]));
    }
    std::sort(differences.begin(), differences.end());
    const double p99 = differences.empty() ? 0.0 : differences[differences.size() * 99 / 100];
    std::vector<double> sampled;
    for (const std::uint32_t e : sample) sampled.push_back(fraction[e]);
    const Spread rays = spread(sampled, exact);
    std::printf("%g,%zu,%.2f,%+.2e,%.2e,%.2e,%.2e,%.2e,%.2e,%.2e\n", pixels, triangles, seconds,
                c.mean, c.l1, p99, c.worst, rays.mean, rays.p99, rays.worst);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double city_edge = 0.2;
  std::vector<int> directions = {16, 32, 64, 128, 256, 512};
  bool hemicube = true;
  int seeds = 0;
  std::string scene_file;
  std::vector<double> clusters = {0.0, 1.0, 2.0};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scene" && i + 1 < argc) {
      scene_file = argv[++i];
    } else if (arg == "--cluster" && i + 1 < argc) {
      clusters = parse_doubles(argv[++i]);
    } else if (arg == "--city-edge" && i + 1 < argc) {
      city_edge = std::atof(argv[++i]);
    } else if (arg == "--directions" && i + 1 < argc) {
      directions = parse_list(argv[++i]);
    } else if (arg == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (arg == "--skip-hemicube") {
      hemicube = false;
    } else {
      std::fprintf(stderr,
                   "usage: bench_sky [--city-edge L] [--directions K,...] "
                   "[--seeds S] [--skip-hemicube]\n"
                   "       bench_sky --scene FILE [--cluster P,...] [--directions K]\n");
      return 2;
    }
  }
  if (!scene_file.empty()) {
    return bench_scene(scene_file, clusters, directions.size() == 1 ? directions[0] : 256);
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);

  // (a) The open box: the floor's mean against S F.
  const rad::ElementMesh box = mesh_of(rad::test::open_box(), 0.1);
  const double f = rad::test::parallel_opposed_rectangles(1, 1, 1);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress when piped
  std::printf("open box, %zu elements; floor mean against F = %.6f\n", box.element_count(), f);
  std::printf("method,K,samples,seconds,floor_mean_error\n");
  auto floor_mean = [&](const std::vector<double>& fraction) {
    double power = 0, area = 0;
    for (std::size_t e = 0; e < box.element_count(); ++e) {
      if (box.element_material[e] != 1) continue;
      power += box.area[e] * fraction[e];
      area += box.area[e];
    }
    return power / area / f - 1.0;
  };
  {
    const auto start = Clock::now();
    const std::vector<double> rows = hemicube_fractions(box, 128);
    std::printf("hemicube N=128,-,-,%.3f,%+.2e\n", seconds_since(start), floor_mean(rows));
  }
  for (const int k : directions) {
    for (const int samples : {1, 3}) {
      rad::gl::SkyOptions options;
      options.directions = k;
      options.samples = samples;
      const auto start = Clock::now();
      const std::vector<double> fraction = pass_fractions(box, options);
      std::printf("depth,%d,%d,%.3f,%+.2e\n", k, samples, seconds_since(start),
                  floor_mean(fraction));
    }
    const auto start = Clock::now();
    const std::vector<double> counted = counted_fractions(box, k);
    std::printf("pixels,%d,-,%.3f,%+.2e\n", k, seconds_since(start), floor_mean(counted));
  }

  // The box's error is the directions' quadrature error, whose sign and size depend on the
  // turn: its spread over seeds 1..S.
  if (seeds > 0) std::printf("\nK,samples,rms_over_seeds,worst_over_seeds\n");
  for (const int k : seeds > 0 ? directions : std::vector<int>{}) {
    for (const int samples : {1, 3}) {
      double squares = 0, worst = 0;
      for (int seed = 1; seed <= seeds; ++seed) {
        rad::gl::SkyOptions options;
        options.directions = k;
        options.samples = samples;
        options.seed = static_cast<std::uint64_t>(seed);
        const double error = floor_mean(pass_fractions(box, options));
        squares += error * error;
        worst = std::max(worst, std::abs(error));
      }
      std::printf("%d,%d,%.2e,%.2e\n", k, samples, std::sqrt(squares / seeds), worst);
    }
  }

  // (b) The dense scene against the hemicube sky at N = 256 per element.
  const rad::ElementMesh dense = mesh_of(city(), city_edge);
  std::printf("\ncity, %zu elements\n", dense.element_count());
  if (!hemicube) {
    // Only the passes' time, at the default samples.
    std::printf("method,K,seconds\n");
    for (const int k : directions) {
      rad::gl::SkyOptions options;
      options.directions = k;
      const auto t = Clock::now();
      pass_fractions(dense, options);
      std::printf("depth,%d,%.3f\n", k, seconds_since(t));
    }
    return 0;
  }
  const auto start = Clock::now();
  const std::vector<double> reference = hemicube_fractions(dense, 256);
  std::printf("hemicube N=256 per element: %.2f s\n", seconds_since(start));
  {
    const auto start128 = Clock::now();
    const std::vector<double> rows = hemicube_fractions(dense, 128);
    const Compared c = compare(dense, rows, reference);
    std::printf("hemicube N=128 per element: %.2f s, mean %+.2e, L1 %.2e, worst %.3f\n",
                seconds_since(start128), c.mean, c.l1, c.worst);
  }
  std::printf("method,K,samples,seconds,mean_error,L1,worst\n");
  for (const int k : directions) {
    for (const int samples : {1, 3}) {
      rad::gl::SkyOptions options;
      options.directions = k;
      options.samples = samples;
      const auto t = Clock::now();
      const std::vector<double> fraction = pass_fractions(dense, options);
      const double seconds = seconds_since(t);
      const Compared c = compare(dense, fraction, reference);
      std::printf("depth,%d,%d,%.3f,%+.2e,%.2e,%.3f\n", k, samples, seconds, c.mean, c.l1, c.worst);
    }
    const auto t = Clock::now();
    const std::vector<double> counted = counted_fractions(dense, k);
    const double seconds = seconds_since(t);
    const Compared c = compare(dense, counted, reference);
    std::printf("pixels,%d,-,%.3f,%+.2e,%.2e,%.3f\n", k, seconds, c.mean, c.l1, c.worst);
  }
  return 0;
}
