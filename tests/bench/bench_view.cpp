// What choosing the view costs, on a room of 250,000 triangles (a 6 x 2.8 x 5 m box whose walls
// are grids of 144 x 144 cells): the enclosure rays behind initial_view (once per scene opened,
// on the viewer's UI thread) and the automatic exposure (whenever the picture changes). Run from
// the build folder:
//   bin/bench_view --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/exposure.h"
#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"
#include "tests/support/scene_builder.h"

namespace {

struct Room {
  Room() {
    const auto wall = rad::test::add_material(scene, "wall", glm::dvec3(0.8));
    rad::test::add_box_inside(scene, glm::dvec3(-3.0, 0.0, -2.5), glm::dvec3(3.0, 2.8, 2.5), {wall},
                              144);
    rad::MeshingOptions options;
    options.max_edge = 0.1;  // the grid's cells are smaller: one element each
    options.group_elements = false;
    mesh = rad::mesh_scene(scene, options);
    colors.resize(mesh.vertex_count());
    for (std::size_t v = 0; v < colors.size(); ++v) colors[v] = glm::vec3(0.01f * (v % 97));
    view = rad::initial_view(scene, 1.5);
  }
  rad::Scene scene;
  rad::ElementMesh mesh;
  std::vector<glm::vec3> colors;
  rad::View view;
};

Room& room() {
  static Room instance;
  return instance;
}

void BM_InitialView(benchmark::State& state) {
  const Room& r = room();
  for (auto _ : state) benchmark::DoNotOptimize(rad::initial_view(r.scene, 1.5));
  state.counters["triangles"] = static_cast<double>(r.scene.triangle_count());
}
BENCHMARK(BM_InitialView)->Unit(benchmark::kMillisecond);

void BM_AutoExposure(benchmark::State& state) {
  const Room& r = room();
  for (auto _ : state) benchmark::DoNotOptimize(rad::auto_exposure(r.mesh, r.colors, r.view, 1.5));
  state.counters["elements"] = static_cast<double>(r.mesh.element_count());
}
BENCHMARK(BM_AutoExposure)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
