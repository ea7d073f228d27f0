// Where a hemicube's time goes on a real scene (issue #11 item 3): the scene meshed as the bake
// meshes it, hemicubes shot from its largest patches (the ones a solve shoots first), each phase
// timed (HemicubeOptions::measure_phases), and the ratio of the whole hemicube to the bare
// rasterising of the same culled triangles (the draws and the wait for their pixels). Results in
// BENCHMARKS.md ("Where a hemicube's time goes").
//
//   bench_hemicube_phases SCENE.gltf [--shots S] [--resolution N] [--batch B] [--culling on|off]
//                         [--backs on|off]
// --culling: through the element hierarchy or by a test of every element; --backs: whether the
// backs of closed solids turned away from the eye are left out (HemicubeOptions).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

#include "radiosity/form_factors/near_field.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube.h"

namespace {

using Clock = std::chrono::steady_clock;

// This process's resident memory, from /proc/self/statm.
double resident_megabytes() {
  std::FILE* file = std::fopen("/proc/self/statm", "r");
  if (!file) return 0.0;
  unsigned long long size = 0, resident = 0;
  const int read = std::fscanf(file, "%llu %llu", &size, &resident);
  std::fclose(file);
  return read == 2
             ? static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6
             : 0.0;
}

struct Arguments {
  std::string scene;
  int shots = 64;
  int resolution = 128;
  int batch = 4;
  bool culling = true;
  bool backs = true;
};

Arguments parse(int argc, char** argv) {
  Arguments arguments;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
    if (flag.rfind("--", 0) != 0) {
      arguments.scene = flag;
      continue;
    }
    if (!value) {
      std::fprintf(stderr, "bench_hemicube_phases: %s needs a value\n", flag.c_str());
      std::exit(2);
    }
    ++i;
    if (flag == "--shots") {
      arguments.shots = std::atoi(value);
    } else if (flag == "--resolution") {
      arguments.resolution = std::atoi(value);
    } else if (flag == "--batch") {
      arguments.batch = std::atoi(value);
    } else if (flag == "--culling") {
      arguments.culling = std::string(value) != "off";
    } else if (flag == "--backs") {
      arguments.backs = std::string(value) != "off";
    } else {
      std::fprintf(stderr, "bench_hemicube_phases: unknown flag %s\n", flag.c_str());
      std::exit(2);
    }
  }
  if (arguments.scene.empty() || arguments.shots < 1) {
    std::fprintf(stderr,
                 "usage: bench_hemicube_phases SCENE.gltf [--shots S] [--resolution N] "
                 "[--batch B] [--culling on|off] [--backs on|off]\n");
    std::exit(2);
  }
  return arguments;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments arguments = parse(argc, argv);
  auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  const double at_start = resident_megabytes();
  const rad::Scene scene = rad::load_gltf(arguments.scene);
  const double after_load = resident_megabytes();
  rad::MeshingOptions meshing;
  meshing.patch_edge_ratio = 2.0;  // the bake's default
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  const double after_mesh = resident_megabytes();

  rad::gl::HemicubeOptions options;
  options.resolution = arguments.resolution;
  options.batch = arguments.batch;
  options.hierarchical_culling = arguments.culling;
  options.cull_closed_backs = arguments.backs;
  options.random_rotation = true;
  options.measure_phases = true;
  rad::gl::Hemicube hemicube(mesh, options);
  const double after_hemicube = resident_megabytes();

  // The largest patches first, as the solve's first shots under a sky or a large light.
  std::vector<std::uint32_t> patches(mesh.patch_count());
  std::iota(patches.begin(), patches.end(), 0u);
  std::sort(patches.begin(), patches.end(), [&](std::uint32_t a, std::uint32_t b) {
    return mesh.patch_area[a] > mesh.patch_area[b];
  });
  patches.resize(std::min<std::size_t>(patches.size(), static_cast<std::size_t>(arguments.shots)));

  const std::size_t batch = hemicube.traits().preferred_batch;
  std::vector<rad::FormFactorRow> rows(batch);
  std::size_t drawn = 0;
  const Clock::time_point start = Clock::now();
  for (std::size_t first = 0; first < patches.size(); first += batch) {
    const std::size_t size = std::min(batch, patches.size() - first);
    hemicube.compute_rows(std::span(patches).subspan(first, size), std::span(rows).first(size));
    drawn += hemicube.last_drawn_triangles() * size;  // the batch's last, as an estimate
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double after_shots = resident_megabytes();

  const rad::gl::HemicubePhaseSeconds& phases = hemicube.phase_seconds();
  const double per_shot = 1e3 / static_cast<double>(patches.size());
  const double bare = phases.submit + phases.raster;
  std::size_t in_solids = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) in_solids += mesh.in_solid(e);
  std::printf(
      "%s: %zu triangles, %zu elements (%zu in closed solids), %zu patches; N = %d, batch %zu, "
      "culling %s, closed solids' backs %s\n",
      arguments.scene.c_str(), scene.triangle_count(), mesh.element_count(), in_solids,
      mesh.patch_count(), arguments.resolution, batch, arguments.culling ? "on" : "off",
      arguments.backs ? "left out" : "drawn");
  std::printf("%zu hemicubes in %.2f s (%.1f ms each), about %.0f triangles drawn each\n",
              patches.size(), wall, wall * per_shot,
              static_cast<double>(drawn) / static_cast<double>(patches.size()));
  std::printf(
      "per hemicube, ms: cull %.2f, submit %.2f, raster %.2f, read-back %.2f, "
      "accumulate %.2f\n",
      phases.cull * per_shot, phases.submit * per_shot, phases.raster * per_shot,
      phases.read_back * per_shot, phases.accumulate * per_shot);
  std::printf("hemicube / bare rasterising (submit + raster) = %.3f\n", phases.total() / bare);

  // The same shots again through the exact near field (radiosity/form_factors/near_field.h), as
  // the solve takes them: what it adds to a hemicube on first sight of a patch's neighbours.
  rad::NearFieldCorrection near_field(mesh, hemicube);
  const Clock::time_point near_start = Clock::now();
  for (std::size_t first = 0; first < patches.size(); first += batch) {
    const std::size_t size = std::min(batch, patches.size() - first);
    near_field.compute_rows(std::span(patches).subspan(first, size), std::span(rows).first(size));
  }
  const double near_wall = std::chrono::duration<double>(Clock::now() - near_start).count();
  std::printf("with the near field: %.1f ms each, %llu exact pairs\n", near_wall * per_shot,
              static_cast<unsigned long long>(near_field.exact_pairs_computed()));
  const double triangles = static_cast<double>(scene.triangle_count());
  auto per_triangle = [&](double megabytes) { return megabytes * 1e6 / triangles; };
  std::printf(
      "resident memory, bytes per triangle: scene %.0f, mesh %.0f, hemicube %.0f, its "
      "first shots %.0f, the near field %.0f; %.0f MB in all\n",
      per_triangle(after_load - at_start), per_triangle(after_mesh - after_load),
      per_triangle(after_hemicube - after_mesh), per_triangle(after_shots - after_hemicube),
      per_triangle(resident_megabytes() - after_shots), resident_megabytes());
  return 0;
}
