// Direct light from punctual lights (radiosity/solve/light_rays.h) on a real scene: the time of
// the BVH and of the shadow rays for a point light above the scene and a sun, against the time a
// depth map of the same scene takes to render on this GL (one orthographic pass at M = 1024, and
// six at 512, the faces of a depth cube), which a depth-map visibility would pay before sampling
// anything. Results in BENCHMARKS.md ("Direct light by closed form").
//
//   bench_lights SCENE.gltf [--levels L]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/solve/light_rays.h"
#include "radiosity/solve/lights.h"
#include "renderer/gl/gl_context.h"
#include "renderer/lights/light_buffers.h"

namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_lights SCENE.gltf [--levels L]\n");
    return 2;
  }
  rad::LightRayOptions options;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--levels" && i + 1 < argc) {
      options.levels = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "bench_lights: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  const rad::Scene scene = rad::load_gltf(argv[1]);
  rad::MeshingOptions meshing;
  meshing.group_elements = false;  // each element's own light against its closed form
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  glm::dvec3 low(INFINITY), high(-INFINITY);
  for (const dvec3& p : mesh.vertex_position) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  std::printf("%zu elements, levels %d (%d shadow rays per element and light)\n",
              mesh.element_count(), options.levels, 1 << (2 * options.levels));

  auto start = Clock::now();
  rad::LightRays rays(mesh, options);
  std::printf("bvh: %.3f s\n", seconds_since(start));

  rad::PunctualLight bulb;  // a quarter of the way down from the top, over the centre
  bulb.position = 0.5 * (low + high) + dvec3(0.0, 0.25 * (high.y - low.y), 0.0);
  bulb.intensity = 100.0;
  rad::PunctualLight sun;
  sun.type = rad::PunctualLight::Type::Directional;
  sun.direction = glm::normalize(dvec3(0.3, -1.0, 0.2));
  sun.intensity = 3.0;
  for (const auto& [name, light] : {std::pair{"point light", bulb}, std::pair{"sun", sun}}) {
    const std::uint64_t before = rays.rays_cast();
    start = Clock::now();
    const std::vector<dvec3> irradiance = rad::light_irradiance(mesh, {light}, rays);
    const double seconds = seconds_since(start);
    std::size_t lit = 0;
    for (const dvec3& h : irradiance) lit += h.x > 0.0;
    std::printf("%s: %.3f s, %llu rays (%.2f M rays/s), %zu elements lit\n", name, seconds,
                static_cast<unsigned long long>(rays.rays_cast() - before),
                (rays.rays_cast() - before) / seconds * 1e-6, lit);
  }

  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  for (const int m : {1024, 512}) {
    rad::gl::LightBufferOptions buffer_options;
    buffer_options.parallel_resolution = m;
    rad::gl::LightBuffers buffers(mesh, buffer_options);
    buffers.render_parallel(sun.direction, false, true);  // warm: shaders, buffers
    const int passes = m == 1024 ? 1 : 6;
    start = Clock::now();
    for (int k = 0; k < passes; ++k) buffers.render_parallel(sun.direction, false, true);
    std::printf("depth map render and read back, %d x %d pixels: %d pass(es) %.3f s\n", m, m,
                passes, seconds_since(start));
  }
  return 0;
}
