// radiosity-bake: load a glTF scene, mesh it, solve it by progressive refinement with GPU
// hemicube form factors, headless, and write the results.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "app/cli/bake_options.h"
#include "app/cli/progress_bar.h"
#include "radiosity/common/atomic_file.h"
#include "radiosity/common/errors.h"
#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/adaptive_refinement.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/exposure.h"
#include "radiosity/output/gltf_export.h"
#include "radiosity/output/png_io.h"
#include "radiosity/output/result_files.h"
#include "radiosity/output/vertex_colors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/display/display_pass.h"
#include "renderer/display/gpu_mesh.h"
#include "renderer/display/snapshot.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"

namespace {

constexpr int kExitBadInput = 1;
constexpr int kExitBadUsage = 2;
constexpr std::uint64_t kLogEveryShots = 100;

void warn(const rad::app::BakeOptions& options, const std::string& message) {
  if (!options.quiet) std::fprintf(stderr, "radiosity-bake: warning: %s\n", message.c_str());
}

// The form factors the solver asks for: the exact CPU reference, or the GPU hemicube; and the
// rows they have computed (reference rows, or hemicubes rendered), for the summary.
class FormFactors {
 public:
  FormFactors(const rad::app::BakeOptions& options, const rad::ElementMesh& mesh) {
    if (options.form_factors == rad::app::FormFactorMethod::Reference) {
      reference_ = std::make_unique<rad::ReferenceFormFactors>(mesh);
      return;
    }
    rad::gl::HemicubeOptions settings;
    settings.resolution = options.solver.hemicube;
    settings.random_rotation = options.solver.rotate_hemicube;
    // Rows at the receivers take every receiver's factor exactly; the hemicube says only which
    // receivers the shooter sees, and a coarser one misses more of them, while every row is kept
    // anyway (the single-level furnace of 12,288 patches at N = 64: 0.53% off with the coarser
    // hemicubes, 0.15% without, in 372 s against 396 s).
    settings.adaptive_resolution = rad::app::coarser_weak_shots(options.solver);
    settings.single_draw = options.single_draw;
    rad::ReceiverSideOptions receiver_side;
    receiver_side.weak_rows = options.solver.receivers_every_shot;
    hemicube_ = std::make_unique<rad::gl::HemicubeFormFactors>(
        mesh, settings, rad::app::row_cache_budget(options.solver, mesh), rad::SetupProgress{},
        receiver_side);
  }
  rad::FormFactorSource& source() {
    return reference_ ? static_cast<rad::FormFactorSource&>(*reference_) : *hemicube_;
  }
  std::uint64_t rows_computed() const {
    return reference_ ? reference_->rows_computed() : hemicube_->hemicubes_rendered();
  }

 private:
  std::unique_ptr<rad::ReferenceFormFactors> reference_;
  std::unique_ptr<rad::gl::HemicubeFormFactors> hemicube_;
};

// Wall-clock seconds since construction.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Where a bake's time goes, phase by phase, summed over its passes.
struct PhaseSeconds {
  double load = 0.0, mesh = 0.0, light = 0.0, solve = 0.0, output = 0.0;
};

// What one solve leaves for the outputs, with the totals of every pass so far.
struct Solution {
  std::vector<glm::dvec3> radiosity;
  std::vector<glm::dvec3> radiosity_with_ambient;
  std::vector<glm::dvec3> unshot;
  rad::StopReason reason = rad::StopReason::Running;
  double unshot_fraction = 1.0;
  std::uint64_t total_shots = 0;
  std::uint64_t total_rows = 0;
  double total_seconds = 0.0;  // solving
  double light_seconds = 0.0;  // the lights and the sky, before the shots
};

// Solves the mesh from the start (the lights and the sky first), within `seconds_left` when
// there is a time limit, and continues the log after the passes before (`before`).
Solution solve(const rad::app::BakeOptions& options, const rad::Scene& scene,
               const rad::ElementMesh& mesh, double seconds_left, const Solution& before,
               rad::ConvergenceLog& log) {
  rad::app::ProgressBar progress(options.solver.stop_unshot);
  if (!options.quiet) progress.phase("lighting: the scene's lights and the sky");
  const Stopwatch lighting;
  FormFactors form_factors(options, mesh);
  // The lights and the sky shoot first: their first bounce is where the solve starts.
  rad::ProgressiveSolver solver(
      mesh, form_factors.source(), options.solver.overshoot,
      rad::gl::direct_irradiance(mesh, scene.lights, options.sky, form_factors.source()));
  const double light_seconds = lighting.seconds();

  rad::SolverOptions stop;
  stop.stop_unshot = options.solver.stop_unshot;
  stop.max_shots = options.solver.max_shots;
  stop.time_limit_seconds = options.time_limit > 0.0 ? std::max(seconds_left, 1e-9) : 0.0;
  const auto add_to_log = [&](const rad::ProgressiveSolver& s) {
    log.add(before.total_shots + s.shots(), before.total_seconds + s.elapsed_seconds(),
            s.last_shooter() ? std::int64_t(*s.last_shooter()) : -1, s.unshot_fraction(),
            before.total_rows + form_factors.rows_computed());
  };
  Solution solution;
  solution.reason = solver.run(stop, [&](const rad::ProgressiveSolver& s) {
    // Log before the next batch could take the gap past kLogEveryShots.
    const std::uint64_t batch = std::max<std::size_t>(1, s.form_factors().traits().preferred_batch);
    if (before.total_shots + s.shots() - log.last_shot() + batch > kLogEveryShots) add_to_log(s);
    if (!options.quiet) {
      progress.update(s.shots(), s.unshot_fraction(), form_factors.rows_computed(),
                      s.elapsed_seconds());
    }
  });
  progress.finish();
  if (log.last_shot() != before.total_shots + solver.shots()) add_to_log(solver);

  solution.radiosity = solver.radiosity();
  solution.radiosity_with_ambient = solver.radiosity_with_ambient();
  solution.unshot = solver.unshot();
  solution.unshot_fraction = solver.unshot_fraction();
  solution.total_shots = before.total_shots + solver.shots();
  solution.total_rows = before.total_rows + form_factors.rows_computed();
  solution.total_seconds = before.total_seconds + solver.elapsed_seconds();
  solution.light_seconds = before.light_seconds + light_seconds;
  return solution;
}

// The picture's size and the view it shows: the camera's, or without cameras the scene seen
// from inside or framed from outside (rad::initial_view).
struct Framing {
  int width = 0;
  int height = 0;
  rad::View view;
  double aspect() const { return static_cast<double>(width) / height; }
};

Framing framing(const rad::app::BakeOptions& options, const rad::Scene& scene, std::size_t camera) {
  const double camera_aspect = scene.cameras.empty() ? 0.0 : scene.cameras[camera].aspect;
  Framing result;
  result.width = options.width;
  result.height = options.height.value_or(
      camera_aspect > 0.0
          ? std::max(1, static_cast<int>(std::lround(options.width / camera_aspect)))
          : options.width);
  result.view = rad::initial_view(scene, result.aspect(), camera);
  return result;
}

// --exposure X as given, else the automatic exposure of what the picture shows, compensated.
float exposure(const rad::app::BakeOptions& options, const rad::ElementMesh& mesh,
               const std::vector<glm::vec3>& vertex_colors, const Framing& framing) {
  if (options.exposure) return *options.exposure;
  const double automatic = rad::auto_exposure(mesh, vertex_colors, framing.view, framing.aspect());
  return static_cast<float>(automatic * std::exp2(options.exposure_compensation));
}

// The solved scene seen from the camera (or a framing of the scene), for --out-png.
rad::Image picture(const rad::app::BakeOptions& options, const rad::Scene& scene,
                   const rad::ElementMesh& mesh, const Framing& framing, float exposure,
                   const std::vector<glm::vec3>& vertex_colors) {
  rad::gl::GpuMesh gpu_mesh(mesh, scene.bounds().center(), scene.materials);
  gpu_mesh.set_colors(vertex_colors);
  const rad::gl::DisplayPass display;
  rad::gl::DisplaySettings settings;
  settings.exposure = exposure;
  settings.tone_map = options.tone_map;
  return rad::gl::render_snapshot(display, gpu_mesh, framing.view, settings, framing.width,
                                  framing.height);
}

int bake(const rad::app::BakeOptions& options) {
  // Checked before the solve, so that an unwritable output does not cost the whole bake.
  rad::OutputFiles files;
  for (const auto* output :
       {&options.out_png, &options.out_gltf, &options.out_elements, &options.log}) {
    if (!output->empty()) files.add(*output);
  }
  const Stopwatch wall;
  PhaseSeconds phases;
  rad::app::ProgressBar phase_line(options.solver.stop_unshot);
  if (!options.quiet) phase_line.phase("loading");
  const rad::Scene scene =
      rad::load_gltf(options.scene, rad::app::loading_options(options.selection));
  phases.load = wall.seconds();
  phase_line.finish();
  for (const std::string& warning : scene.warnings) warn(options, warning);
  // Checked before the solve, so that a mistyped camera does not cost the whole bake.
  const std::size_t camera =
      options.selection.camera.empty() ? 0 : rad::find_camera(scene, options.selection.camera);
  if (!scene.has_emission() && scene.lights.empty() && !options.sky) {
    throw rad::InputError(options.scene.string() +
                          ": nothing lights the scene: no surface emits light (every "
                          "emissiveFactor is zero) and it has no KHR_lights_punctual lights; "
                          "add one, or light it with a uniform sky: --sky 1,1,1");
  }
  if (!options.quiet) phase_line.phase("meshing");
  const rad::MeshingOptions meshing = rad::app::meshing_options(options.solver);
  rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  phases.mesh = wall.seconds() - phases.load;
  phase_line.finish();
  for (const std::string& warning : rad::clamp_reflectance(mesh, scene.materials)) {
    warn(options, warning);
  }

  // One headless context serves the hemicube and the picture.
  const auto context = rad::gl::create_headless_context(options.gl);
  rad::ConvergenceLog log;
  log.add(0, 0.0, -1, 1.0, 0);
  // Without --adaptive one pass; with it, each pass after the first solves again, from the
  // start, on the mesh refined where the last solution changed quickly. The patches (and so the
  // hemicubes a pass costs) stay those of the first mesh.
  const int passes = options.adaptive ? 1 + options.refinement.passes : 1;
  rad::AdaptiveOptions refinement = options.refinement;
  if (refinement.element_budget == 0) refinement.element_budget = 4 * mesh.element_count();
  // A mesh's elements and its groups, as the summary counts them, each pass's too (refinement
  // may change only the groups).
  auto mesh_size = [](const rad::ElementMesh& m) {
    return std::to_string(m.element_count()) + " elements" +
           (m.grouped() ? " (" + std::to_string(m.group_count()) + " groups)" : "");
  };
  std::string mesh_sizes = mesh_size(mesh);
  Solution solution;
  for (int pass = 0;; ++pass) {
    solution =
        solve(options, scene, mesh, options.time_limit - solution.total_seconds, solution, log);
    if (pass + 1 == passes || solution.reason == rad::StopReason::TimeLimit) break;
    const Stopwatch refining;
    const std::vector<std::uint32_t> marked =
        rad::elements_to_split(mesh, solution.radiosity, refinement);
    rad::RefinedMesh refined = rad::refine(scene, mesh, marked, refinement.element_budget);
    phases.mesh += refining.seconds();
    if (refined.split_requested == 0) break;  // nothing left to split, or no room
    mesh = std::move(refined.mesh);
    rad::clamp_reflectance(mesh, scene.materials);  // warned about once, above
    mesh_sizes += " -> " + mesh_size(mesh);
  }

  phases.light = solution.light_seconds;
  phases.solve = solution.total_seconds;
  const double before_output = wall.seconds();
  const std::vector<glm::dvec3> shown =
      options.ambient ? solution.radiosity_with_ambient : solution.radiosity;
  const std::vector<glm::vec3> vertex_colors = rad::element_to_vertex_colors(mesh, shown);

  const Framing view = framing(options, scene, camera);
  const float chosen_exposure = exposure(options, mesh, vertex_colors, view);
  if (!options.out_png.empty()) {
    files.write(options.out_png, rad::encode_png(picture(options, scene, mesh, view,
                                                         chosen_exposure, vertex_colors)));
  }
  if (!options.out_gltf.empty()) {
    files.write(options.out_gltf, rad::encode_baked_gltf(options.out_gltf, scene, mesh,
                                                         vertex_colors, chosen_exposure));
  }
  if (!options.out_elements.empty()) {
    files.write(options.out_elements, rad::elements_csv(mesh, solution.radiosity, solution.unshot));
  }
  if (!options.log.empty()) files.write(options.log, log.text());
  // Every output is staged by now: they replace the old files together, or none does.
  files.commit();

  phases.output = wall.seconds() - before_output;

  if (!options.quiet) {
    const std::string patches =
        mesh.single_level() ? "" : " in " + std::to_string(mesh.patch_count()) + " patches";
    const std::string adaptive = options.adaptive ? " (adaptive: " + mesh_sizes + ")" : "";
    // Every row counts, the sky's included, and so does every second, the wall clock's.
    const double row_seconds = phases.light + phases.solve;
    std::fprintf(stderr,
                 "radiosity-bake: %s: %s%s%s, %llu shots, %llu %s (%.0f/s), unshot "
                 "fraction %.3g (%s), exposure %.4g (%s); %.2f s in all: load %.2f, mesh %.2f, "
                 "lights and sky %.2f, solve %.2f, output %.2f\n",
                 options.scene.filename().c_str(), mesh_size(mesh).c_str(), patches.c_str(),
                 adaptive.c_str(), static_cast<unsigned long long>(solution.total_shots),
                 static_cast<unsigned long long>(solution.total_rows),
                 options.form_factors == rad::app::FormFactorMethod::Reference ? "reference rows"
                                                                               : "hemicubes",
                 row_seconds > 0 ? solution.total_rows / row_seconds : 0.0,
                 solution.unshot_fraction, rad::to_string(solution.reason), chosen_exposure,
                 options.exposure ? "as given" : "automatic", wall.seconds(), phases.load,
                 phases.mesh, phases.light, phases.solve, phases.output);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  rad::app::BakeOptions options;
  try {
    options = rad::app::parse_bake_options(argc, argv);
  } catch (const rad::app::UsageError& error) {
    std::fprintf(stderr, "radiosity-bake: error: %s (see radiosity-bake --help)\n", error.what());
    return kExitBadUsage;
  }
  if (options.help) {
    std::fputs(rad::app::bake_usage().c_str(), stdout);
    return 0;
  }
  try {
    return bake(options);
  } catch (const rad::InputError& error) {
    std::fprintf(stderr, "radiosity-bake: error: %s\n", error.what());
  } catch (const rad::gl::GlError& error) {
    std::fprintf(stderr, "radiosity-bake: error: %s\n", error.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "radiosity-bake: error: out of memory; use a larger --max-edge for fewer "
                 "elements\n");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "radiosity-bake: error: %s\n", error.what());
  }
  return kExitBadInput;
}
