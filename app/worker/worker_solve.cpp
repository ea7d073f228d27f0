#include "app/worker/worker_solve.h"

#include <algorithm>
#include <utility>

#include "radiosity/common/errors.h"
#include "radiosity/output/vertex_colors.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "renderer/lights/sky.h"

namespace rad::app {
namespace {

// GL work under the driver lock, for the renderer's set-up that needs long CPU work besides.
gl::GlSection under_driver_lock() {
  return [](const std::function<void()>& work) {
    const auto lock = DriverLock::hold();
    work();
  };
}

bool any_nonzero(const std::vector<glm::dvec3>& values) {
  return std::any_of(values.begin(), values.end(),
                     [](const glm::dvec3& v) { return v != glm::dvec3(0.0); });
}

}  // namespace

void apply_surface_edits(ElementMesh& mesh, const SurfaceEdits& edits) {
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::uint32_t material = mesh.element_material[e];
    if (material >= edits.size() || !edits[material]) continue;
    mesh.reflectance[e] =
        glm::clamp(edits[material]->reflectance, glm::dvec3(0.0), glm::dvec3(0.99));
    mesh.emission[e] = glm::max(edits[material]->emission, glm::dvec3(0.0));
  }
}

void BuildProgress::begin(const char* phase, double fraction) const {
  if (cancelled && cancelled()) throw BuildCancelled{};
  if (report) report(phase, fraction);
}

bool needs_new_mesh(const SolverSettings& built, const SolverSettings& wanted) {
  return built.max_edge != wanted.max_edge || built.patch_max_edge != wanted.patch_max_edge ||
         built.gather_patches != wanted.gather_patches ||
         built.group_elements != wanted.group_elements;
}

bool needs_new_form_factors(const SolverSettings& built, const SolverSettings& wanted) {
  return built.hemicube != wanted.hemicube || built.overshoot != wanted.overshoot ||
         built.rotate_hemicube != wanted.rotate_hemicube ||
         built.receivers_every_shot != wanted.receivers_every_shot ||
         built.adaptive_resolution != wanted.adaptive_resolution;
}

std::unique_ptr<Solve> Solve::build(std::shared_ptr<const Scene> scene,
                                    std::shared_ptr<const ElementMesh> geometry,
                                    const SolverSettings& settings, const SurfaceEdits& edits,
                                    std::optional<glm::dvec3> sky, const BuildProgress& progress) {
  std::unique_ptr<Solve> solve(new Solve());
  solve->scene_ = std::move(scene);
  solve->settings_ = settings;
  if (geometry) {
    solve->geometry_ = std::move(geometry);
    if (!edits.empty()) {
      // The geometry is published: the edits go on a copy of its own.
      solve->surfaced_ = std::make_unique<ElementMesh>(*solve->geometry_);
      apply_surface_edits(*solve->surfaced_, edits);
    }
  } else {
    progress.begin("meshing", 0.1);
    auto mesh =
        std::make_shared<ElementMesh>(mesh_scene(*solve->scene_, meshing_options(settings)));
    const auto warnings = clamp_reflectance(*mesh, solve->scene_->materials);
    if (!warnings.empty()) solve->notice = warnings.front();
    apply_surface_edits(*mesh, edits);  // not yet published: written here, then never again
    solve->geometry_ = std::move(mesh);
  }
  progress.begin("form factors", 0.2);
  gl::HemicubeOptions hemicube;
  hemicube.resolution = settings.hemicube;
  hemicube.random_rotation = settings.rotate_hemicube;
  hemicube.adaptive_resolution = coarser_weak_shots(settings);  // as the bake's
  // The lock goes around the hemicube's GL work alone: its making and dropping, and each
  // batch's draws and read-back, letting a waiting frame in between the draws. Its culling and
  // accumulation, the near field's set-up (the search for coincident faces, which reports and
  // can be cancelled) and its exact factors, the receivers' and the cache run outside it.
  hemicube.between_draws = [] { DriverLock::yield(); };
  hemicube.gl_section = under_driver_lock();
  ReceiverSideOptions receiver_side;
  receiver_side.weak_rows = settings.receivers_every_shot;
  solve->form_factors_ = std::make_unique<gl::HemicubeFormFactors>(
      *solve->geometry_, hemicube, row_cache_budget(settings, *solve->geometry_),
      [&](double done) { progress.begin("form factors", 0.2 + 0.2 * done); }, receiver_side);
  solve->rows_ = std::make_unique<HookedRows>(*solve->form_factors_);
  progress.begin("lights", 0.5);
  // The lights' direct light is shadow rays through the BVH: no GL, so no lock.
  solve->light_irradiance_ = gl::direct_irradiance(*solve->geometry_, solve->scene_->lights,
                                                   std::nullopt, *solve->form_factors_);
  solve->relight(sky, progress);
  return solve;
}

const VertexColors& Solve::vertex_colors() {
  if (!vertex_colors_) vertex_colors_ = std::make_unique<VertexColors>(*geometry_);
  return *vertex_colors_;
}

const std::vector<glm::vec3>& Solve::surface_colors() {
  if (surface_colors_.empty())
    surface_colors_ = vertex_colors()(emission_plus_reflectance(surfaced()));
  return surface_colors_;
}

Solve::~Solve() {
  solver_.reset();
  rows_.reset();
  form_factors_.reset();  // drops its hemicube under the lock itself
  const auto lock = DriverLock::hold();
  sky_passes_.reset();
}

std::vector<glm::dvec3> Solve::sky_fractions_in_stages(const gl::SkyOptions& options,
                                                       const BuildProgress& progress) {
  auto sky = std::make_unique<gl::SkyPasses>(*geometry_, options);
  try {
    while (!sky->complete()) {
      progress.begin("sky", 0.6 + 0.3 * sky->done() / sky->total());
      {
        const auto lock = DriverLock::hold();  // its GL buffers go with the last pass
        sky->draw_next();
      }
      sky->sample_drawn();  // no GL: the window may draw meanwhile
    }
  } catch (...) {
    const auto lock = DriverLock::hold();  // its GL buffers go under the lock
    sky.reset();
    throw;
  }
  return sky->fractions();
}

bool Solve::refine_sky() {
  if (!sky_passes_) return false;
  {
    const auto lock = DriverLock::hold();
    sky_passes_->draw_next();  // its GL buffers go with the last pass
  }
  sky_passes_->sample_drawn();
  if (!sky_passes_->complete()) return false;
  // The full sky replaces the coarse one in a single correction.
  std::vector<glm::dvec3> fractions = sky_passes_->fractions();
  sky_passes_.reset();
  bool changed = false;
  if (sky_) {
    std::vector<glm::dvec3> change(fractions.size());
    for (std::size_t e = 0; e < change.size(); ++e) {
      change[e] = *sky_ * (fractions[e] - sky_fractions_[e]);
      irradiance_[e] += change[e];
    }
    solver_->add_direct_irradiance(change);
    changed = true;
  }
  sky_fractions_ = std::move(fractions);
  return changed;
}

std::pair<int, int> Solve::sky_passes() const {
  if (sky_passes_) return {sky_passes_->done(), sky_passes_->total()};
  return {0, 0};
}

std::uint64_t Solve::hemicubes() const {
  return form_factors_->hemicubes_rendered();
}

std::vector<glm::dvec3> Solve::irradiance_under(std::optional<glm::dvec3> sky,
                                                const BuildProgress& progress) {
  std::vector<glm::dvec3> irradiance = light_irradiance_;
  if (!sky) return irradiance;
  progress.begin("sky", 0.6);
  if (gl::sky_from_rows(*geometry_)) {
    // A row for every patch: on a large mesh the longest phase of a load, so it reports its
    // progress and can be cancelled between batches. Rows left in the cache: the solve
    // renders hemicubes only for the rest.
    const double patches =
        static_cast<double>(std::max<std::size_t>(geometry_->shooter_count(), 1));
    rows_->set_between_batches(
        [&](std::size_t done) { progress.begin("sky", 0.6 + 0.3 * double(done) / patches); });
    try {
      add_sky_irradiance(*geometry_, *sky, *rows_, irradiance);
    } catch (...) {
      rows_->set_between_batches({});
      throw;
    }
    rows_->set_between_batches({});
  } else {
    if (sky_fractions_.empty()) {
      // The passes are GL work outside the rows, each drawn under the lock. The first picture
      // comes from a coarser sky of kCoarseSkyDirections; refine_sky() renders the full one
      // while the solver shoots.
      gl::SkyOptions full;
      full.between_draws = [] { DriverLock::yield(); };  // a frame waits for one draw
      full.gl_section = under_driver_lock();
      gl::SkyOptions coarse = full;
      coarse.directions = kCoarseSkyDirections;
      sky_fractions_ = sky_fractions_in_stages(coarse, progress);
      sky_passes_ = std::make_unique<gl::SkyPasses>(*geometry_, full);
    }
    gl::add_sky_fractions(*sky, sky_fractions_, irradiance);
  }
  return irradiance;
}

void Solve::relight(std::optional<glm::dvec3> sky, const BuildProgress& progress) {
  if (sky) sky = glm::max(*sky, glm::dvec3(0.0));
  std::vector<glm::dvec3> irradiance = irradiance_under(sky, progress);
  if (!any_nonzero(surfaced().emission) && !any_nonzero(irradiance)) {
    throw InputError(
        "nothing lights the scene now; turn on the sky or give a material an emission");
  }
  progress.begin("solving", 0.9);
  make_solver(std::move(irradiance));
  sky_ = sky;
}

void Solve::resurface(const SurfaceEdits& edits) {
  if (!surfaced_) surfaced_ = std::make_unique<ElementMesh>(*geometry_);
  apply_surface_edits(*surfaced_, edits);
  surface_colors_.clear();
  if (!any_nonzero(surfaced_->emission) && !any_nonzero(irradiance_)) {
    // The last solution stays shown; the worker shoots no more until something lights it.
    throw InputError("nothing emits light now; give a material an emission or turn on the sky");
  }
  // Form factors depend on geometry alone: the cached rows stay, so the new solution needs
  // hemicubes only for shooters never seen before.
  make_solver(irradiance_);
}

void Solve::make_solver(std::vector<glm::dvec3> irradiance) {
  auto solver =
      std::make_unique<ProgressiveSolver>(surfaced(), *rows_, settings_.overshoot, irradiance);
  solver_ = std::move(solver);
  irradiance_ = std::move(irradiance);
  hemicubes_at_restart_ = hemicubes();
  history.clear();
  history_seconds.clear();
}

void Solve::restart() {
  solver_->reset();
  hemicubes_at_restart_ = hemicubes();
  history.clear();
  history_seconds.clear();
}

}  // namespace rad::app
