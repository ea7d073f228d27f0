// Hemicube throughput and time to convergence on the Cornell box, on whatever GL the machine
// has (llvmpipe here). Run from the build folder:
//   tests/bench/bench_hemicube --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include <sys/resource.h>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube_form_factors.h"

namespace {

// The Cornell box at a max edge of 70 mm: 1,948 elements ("about 2,000").
constexpr double kMaxEdge = 70.0;

struct CornellFixture {
  CornellFixture(double max_edge = kMaxEdge) {
    const char* backend = std::getenv("RADIOSITY_BENCH_GL");
    context = rad::gl::create_headless_context(
        rad::gl::parse_headless_backend(backend ? backend : "osmesa"));
    scene = rad::load_gltf(std::filesystem::path(RADIOSITY_ASSETS_DIR) / "cornell_box.gltf");
    rad::MeshingOptions options;
    options.max_edge = max_edge;
    mesh = rad::mesh_scene(scene, options);
  }
  std::unique_ptr<rad::gl::Context> context;
  rad::Scene scene;
  rad::ElementMesh mesh;
};

CornellFixture& cornell() {
  static CornellFixture fixture;
  return fixture;
}

// One batch of hemicubes (the solver's batch size) per iteration, shooters spread over all
// elements.
void BM_Hemicube(benchmark::State& state) {
  CornellFixture& fixture = cornell();
  rad::gl::HemicubeOptions options;
  options.resolution = static_cast<int>(state.range(0));
  options.batch = static_cast<int>(state.range(1));
  options.single_draw = state.range(2) != 0;
  rad::gl::Hemicube hemicube(fixture.mesh, options);
  std::vector<std::uint32_t> shooters(hemicube.traits().preferred_batch);
  std::vector<rad::FormFactorRow> rows(shooters.size());
  std::uint32_t next = 0;
  for (auto _ : state) {
    for (std::uint32_t& shooter : shooters) {
      shooter = next;
      next = (next + 97) % fixture.mesh.element_count();
    }
    hemicube.compute_rows(shooters, rows);
    benchmark::DoNotOptimize(rows[0].factors.data());
  }
  state.counters["elements"] = static_cast<double>(fixture.mesh.element_count());
  state.counters["hemicubes/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * shooters.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Hemicube)
    ->ArgNames({"N", "batch", "one_draw"})
    ->ArgsProduct({{64, 128, 256}, {1, 4}, {0, 1}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// The whole solve to an unshot fraction of 1e-3, at hemicube N = 128.
void BM_SolveToUnshot1e3(benchmark::State& state) {
  static CornellFixture fixture(static_cast<double>(state.range(0)));
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  std::uint64_t shots = 0, hemicubes = 0;
  for (auto _ : state) {
    // As radiosity-bake does it, from a cold start: no rows cached yet.
    rad::gl::HemicubeFormFactors form_factors(fixture.mesh, options);
    rad::ProgressiveSolver solver(fixture.mesh, form_factors, /*overshoot=*/state.range(1) != 0);
    rad::SolverOptions stop;
    stop.stop_unshot = 1e-3;
    solver.run(stop);
    shots = solver.shots();
    hemicubes = form_factors.hemicubes_rendered();
  }
  state.counters["elements"] = static_cast<double>(fixture.mesh.element_count());
  state.counters["shots"] = static_cast<double>(shots);
  state.counters["hemicubes"] = static_cast<double>(hemicubes);
}
BENCHMARK(BM_SolveToUnshot1e3)
    ->ArgNames({"max_edge", "overshoot"})
    ->Args({80, 1})
    ->Args({80, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// About 100,000 elements: shots per second and the process's peak memory (run this one alone,
// --benchmark_filter=BM_LargeScene, so the peak is its own).
void BM_LargeScene(benchmark::State& state) {
  static CornellFixture fixture(10.0);
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  rad::gl::HemicubeFormFactors form_factors(fixture.mesh, options);
  rad::ProgressiveSolver solver(fixture.mesh, form_factors, true);
  for (auto _ : state) solver.shoot();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["elements"] = static_cast<double>(fixture.mesh.element_count());
  state.counters["peak_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  state.counters["shots/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LargeScene)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1500);

// Hemicubes on the same 110,748 elements with no cache, culled through the element hierarchy
// or element by element: hemicubes per second and the time culling takes per hemicube.
void BM_LargeSceneCulling(benchmark::State& state) {
  static CornellFixture fixture(10.0);
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  options.hierarchical_culling = state.range(0) != 0;
  rad::gl::Hemicube hemicube(fixture.mesh, options);
  std::vector<std::uint32_t> shooters(hemicube.traits().preferred_batch);
  std::vector<rad::FormFactorRow> rows(shooters.size());
  std::uint32_t next = 0;
  std::size_t triangles = 0;
  for (auto _ : state) {
    for (std::uint32_t& shooter : shooters) {
      shooter = next;
      next = (next + 9973) % fixture.mesh.patch_count();
    }
    hemicube.compute_rows(shooters, rows);
    triangles += hemicube.last_drawn_triangles();
  }
  const auto hemicubes = static_cast<double>(hemicube.rows_computed());
  state.counters["elements"] = static_cast<double>(fixture.mesh.element_count());
  state.counters["hemicubes/s"] = benchmark::Counter(hemicubes, benchmark::Counter::kIsRate);
  state.counters["cull_ms"] = 1e3 * hemicube.cull_seconds() / hemicubes;
  state.counters["triangles"] = static_cast<double>(triangles) / state.iterations();
}
BENCHMARK(BM_LargeSceneCulling)
    ->ArgName("hierarchy")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(200);

// A material edit as the viewer makes it: the red wall turns blue (and back), and the solver
// starts again from the rows it has kept, at the bake's defaults (3,152 elements, N = 128,
// rotation on). Each iteration is one edit to a converged image (unshot fraction 1e-3).
void BM_MaterialEdit(benchmark::State& state) {
  static CornellFixture fixture(0.0);
  rad::ElementMesh& mesh = fixture.mesh;
  std::uint32_t red = 0;
  while (red < fixture.scene.materials.size() && fixture.scene.materials[red].name != "Red") ++red;
  rad::gl::HemicubeOptions options;
  options.resolution = 128;
  options.random_rotation = true;
  rad::gl::HemicubeFormFactors form_factors(mesh, options);
  rad::ProgressiveSolver solver(mesh, form_factors, true);
  rad::SolverOptions stop;
  stop.stop_unshot = 1e-3;
  solver.run(stop);  // the first solve fills the cache, as the viewer's would
  const std::uint64_t hemicubes_before = form_factors.hemicubes_rendered();
  bool blue = false;
  for (auto _ : state) {
    blue = !blue;
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (mesh.element_material[e] == red) {
        mesh.reflectance[e] =
            blue ? glm::dvec3(0.1, 0.1, 0.6) : fixture.scene.materials[red].base_color;
      }
    }
    solver.reset();
    solver.run(stop);
  }
  state.counters["elements"] = static_cast<double>(mesh.element_count());
  state.counters["hemicubes_per_edit"] =
      static_cast<double>(form_factors.hemicubes_rendered() - hemicubes_before) /
      state.iterations();
}
BENCHMARK(BM_MaterialEdit)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
