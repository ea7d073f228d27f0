#include "app/worker/solver_worker.h"

#include <algorithm>
#include <chrono>
#include <exception>

#include <sys/resource.h>
#include <unistd.h>

#include "app/worker/driver_lock.h"
#include "radiosity/common/errors.h"
#include "radiosity/output/vertex_colors.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "renderer/lights/light_buffers.h"
#include "renderer/lights/sky.h"

namespace rad::app {
namespace {
constexpr int kNiceness = 5;

bool any_nonzero(const std::vector<glm::dvec3>& values) {
  return std::any_of(values.begin(), values.end(),
                     [](const glm::dvec3& v) { return v != glm::dvec3(0.0); });
}
}  // namespace

const char* to_string(WorkerState state) {
  switch (state) {
    case WorkerState::Loading:
      return "loading";
    case WorkerState::Running:
      return "running";
    case WorkerState::Paused:
      return "paused";
    case WorkerState::Converged:
      return "converged";
    case WorkerState::Failed:
      return "failed";
  }
  return "?";
}

// What the worker solves. The mesh's geometry never changes once built (the UI reads it from
// snapshots); material edits change only its reflectance and emission, which only the worker
// reads.
struct SolverWorker::Solve {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<ElementMesh> mesh;
  std::unique_ptr<gl::HemicubeFormFactors> form_factors;
  std::unique_ptr<DriverLockedRows> locked_rows;  // what the solver and the sky ask for rows
  std::vector<glm::dvec3> light_irradiance;       // from the scene's punctual lights, per element
  // The part of each element's hemisphere that sees the sky (gl::sky_fractions), on a mesh of
  // many patches: computed once per mesh at the first sky, so a sky edit renders nothing.
  std::vector<double> sky_fractions;
  std::unique_ptr<ProgressiveSolver> solver;
};

SolverWorker::SolverWorker(std::unique_ptr<gl::Context> context, SolverSettings settings)
    : context_(std::move(context)), settings_(settings) {
  snapshot_ = std::make_shared<const SolverSnapshot>();
  thread_ = std::thread([this] { loop(); });
}

SolverWorker::~SolverWorker() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void SolverWorker::post(std::function<void()> action) {
  {
    std::lock_guard lock(mutex_);
    commands_.push_back(std::move(action));
  }
  wake_.notify_all();
}

void SolverWorker::open(std::filesystem::path scene, LoadOptions options) {
  post([this, scene = std::move(scene), options] { load(scene, options); });
}

void SolverWorker::run() {
  post([this] {
    if (state_ == WorkerState::Paused) state_ = WorkerState::Running;
  });
}

void SolverWorker::pause() {
  post([this] {
    if (state_ == WorkerState::Running) state_ = WorkerState::Paused;
    steps_left_ = 0;
  });
}

void SolverWorker::step(std::uint64_t shots) {
  post([this, shots] {
    if (state_ == WorkerState::Running) state_ = WorkerState::Paused;
    if (state_ == WorkerState::Paused) steps_left_ += shots;
  });
}

void SolverWorker::reset() {
  post([this] {
    if (!solve_ || !solve_->solver) return;
    restart();
  });
}

void SolverWorker::apply(const SolverSettings& settings) {
  post([this, settings] {
    const bool remesh = settings.max_edge != settings_.max_edge ||
                        settings.patch_max_edge != settings_.patch_max_edge ||
                        settings.gather_patches != settings_.gather_patches;
    const bool new_form_factors = settings.hemicube != settings_.hemicube ||
                                  settings.overshoot != settings_.overshoot ||
                                  settings.rotate_hemicube != settings_.rotate_hemicube;
    const bool new_stop =
        settings.stop_unshot != settings_.stop_unshot || settings.max_shots != settings_.max_shots;
    settings_ = settings;
    if (!solve_ || !solve_->scene) return;
    if (remesh || new_form_factors) {
      rebuild(remesh);
    } else if (new_stop && state_ == WorkerState::Converged) {
      state_ = WorkerState::Running;  // a stricter threshold: carry on from here
    }
  });
}

void SolverWorker::set_material(std::uint32_t material, glm::dvec3 reflectance,
                                glm::dvec3 emission) {
  post([this, material, reflectance, emission] {
    if (!solve_ || !solve_->mesh) return;
    ElementMesh& mesh = *solve_->mesh;
    const glm::dvec3 rho = glm::clamp(reflectance, glm::dvec3(0.0), glm::dvec3(0.99));
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (mesh.element_material[e] == material) {
        mesh.reflectance[e] = rho;
        mesh.emission[e] = glm::max(emission, glm::dvec3(0.0));
      }
    }
    if (!any_nonzero(mesh.emission) && !any_nonzero(solve_->solver->direct_irradiance())) {
      message_ = "nothing emits light now; give a material an emission or turn on the sky";
      state_ = WorkerState::Paused;
      return;
    }
    // Form factors depend on geometry alone: the cached rows stay, so the new solution
    // needs hemicubes only for shooters never seen before.
    restart();
    message_.clear();
  });
}

void SolverWorker::set_sky(std::optional<glm::dvec3> sky) {
  post([this, sky] {
    sky_ = sky ? std::optional(glm::max(*sky, glm::dvec3(0.0))) : std::nullopt;
    if (!solve_ || !solve_->solver) return;
    relight();
    if (state_ == WorkerState::Running) message_.clear();
  });
}

std::shared_ptr<const SolverSnapshot> SolverWorker::latest() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

void SolverWorker::load(const std::filesystem::path& path, const LoadOptions& options) {
  try {
    auto scene = std::make_shared<const Scene>(load_gltf(path, options));
    const std::optional<glm::dvec3> previous_sky = sky_;
    // A scene brings its own lights; one with none is shown under a white sky, which the
    // Lighting panel can change.
    const bool unlit = !scene->has_emission() && scene->lights.empty();
    sky_ = unlit ? std::optional(glm::dvec3(1.0)) : std::nullopt;
    const WorkerState previous = state_;
    state_ = WorkerState::Loading;
    publish();
    auto solve = std::make_unique<Solve>();
    solve->scene = std::move(scene);
    std::swap(solve_, solve);
    message_ =
        unlit ? "no light in this scene: lit by a uniform sky of radiosity 1 (see Lighting)" : "";
    // Whichever solve is left over holds GL objects: they go under the driver lock.
    auto discard = [](std::unique_ptr<Solve>& unused) {
      const auto lock = DriverLock::hold();
      unused.reset();
    };
    try {
      rebuild(true);
    } catch (...) {
      std::swap(solve_, solve);  // keep the scene that was there
      discard(solve);
      state_ = previous;
      sky_ = previous_sky;
      throw;
    }
    discard(solve);
  } catch (const std::exception& error) {
    message_ = error.what();
    if (!solve_) state_ = WorkerState::Failed;
  }
}

void SolverWorker::rebuild(bool remesh) {
  Solve& solve = *solve_;
  solve.solver.reset();
  solve.locked_rows.reset();
  {
    const auto lock = DriverLock::hold();
    solve.form_factors.reset();
  }
  if (remesh || !solve.mesh) {
    const MeshingOptions meshing = meshing_options(settings_);
    auto mesh = std::make_shared<ElementMesh>(mesh_scene(*solve.scene, meshing));
    const auto warnings = clamp_reflectance(*mesh, solve.scene->materials);
    if (!warnings.empty()) message_ = warnings.front();
    solve.mesh = std::move(mesh);
    solve.sky_fractions.clear();
  }
  gl::HemicubeOptions hemicube;
  hemicube.resolution = settings_.hemicube;
  hemicube.random_rotation = settings_.rotate_hemicube;
  {
    const auto lock = DriverLock::hold();
    solve.form_factors = std::make_unique<gl::HemicubeFormFactors>(*solve.mesh, hemicube);
    solve.light_irradiance =
        gl::direct_irradiance(*solve.mesh, solve.scene->lights, std::nullopt, *solve.form_factors);
  }
  solve.locked_rows = std::make_unique<DriverLockedRows>(*solve.form_factors);
  relight();
}

void SolverWorker::relight() {
  Solve& solve = *solve_;
  const std::uint64_t hemicubes_before = solve.form_factors->hemicubes_rendered();
  std::vector<glm::dvec3> irradiance = solve.light_irradiance;
  if (sky_ && gl::sky_from_rows(*solve.mesh)) {
    add_sky_irradiance(*solve.mesh, *sky_, *solve.locked_rows, irradiance);
  } else if (sky_) {
    if (solve.sky_fractions.empty()) {
      // The passes are GL work outside the rows: the whole sky under one hold of the lock, as
      // the lights' passes are.
      const auto lock = DriverLock::hold();
      solve.sky_fractions = gl::sky_fractions(*solve.mesh);
    }
    gl::add_sky_fractions(*sky_, solve.sky_fractions, irradiance);
  }
  if (!any_nonzero(solve.mesh->emission) && !any_nonzero(irradiance)) {
    message_ = "nothing lights the scene now; turn on the sky or give a material an emission";
    state_ = WorkerState::Paused;
    if (solve.solver) return;  // keep showing the last solution
  }
  // A sky from rows leaves them in the cache: the solve renders hemicubes only for the rest.
  solve.solver = std::make_unique<ProgressiveSolver>(*solve.mesh, *solve.locked_rows,
                                                     settings_.overshoot, std::move(irradiance));
  hemicubes_at_reset_ = hemicubes_before;
  history_.clear();
  history_seconds_.clear();
  state_ = WorkerState::Running;
}

void SolverWorker::restart() {
  solve_->solver->reset();
  hemicubes_at_reset_ = solve_->form_factors->hemicubes_rendered();
  history_.clear();
  history_seconds_.clear();
  state_ = WorkerState::Running;
}

void SolverWorker::shoot_for(double seconds) {
  ProgressiveSolver& solver = *solve_->solver;
  SolverOptions options;
  options.stop_unshot = settings_.stop_unshot;
  options.max_shots = settings_.max_shots;
  if (steps_left_ > 0) {
    const std::uint64_t target = solver.shots() + steps_left_;
    options.max_shots = options.max_shots ? std::min(options.max_shots, target) : target;
  }
  options.time_limit_seconds = solver.elapsed_seconds() + seconds;
  const std::uint64_t before = solver.shots();
  const StopReason reason = solver.run(options);
  const std::uint64_t made = solver.shots() - before;
  steps_left_ -= std::min(steps_left_, made);
  const bool settings_limit = settings_.max_shots > 0 && solver.shots() >= settings_.max_shots;
  if (reason == StopReason::Converged || reason == StopReason::NothingToShoot || settings_limit) {
    state_ = WorkerState::Converged;
    steps_left_ = 0;
  }
}

void SolverWorker::publish() {
  auto snapshot = std::make_shared<SolverSnapshot>();
  snapshot->generation = ++generation_;
  snapshot->state = state_;
  snapshot->settings = settings_;
  snapshot->message = message_;
  if (solve_ && solve_->solver) {
    const ProgressiveSolver& solver = *solve_->solver;
    const ElementMesh& mesh = *solve_->mesh;
    snapshot->scene = solve_->scene;
    snapshot->mesh = solve_->mesh;
    snapshot->radiosity_with_ambient =
        element_to_vertex_colors(mesh, solver.radiosity_with_ambient());
    snapshot->radiosity = element_to_vertex_colors(mesh, solver.radiosity());
    snapshot->unshot = element_to_vertex_colors(mesh, solver.unshot());
    snapshot->surface = element_to_vertex_colors(mesh, emission_plus_reflectance(mesh));
    float largest = 0.0f;
    for (const glm::vec3& u : snapshot->unshot) {
      largest = std::max({largest, std::abs(u.x), std::abs(u.y), std::abs(u.z)});
    }
    snapshot->unshot_scale = largest > 0.0f ? largest : 1.0f;
    snapshot->shots = solver.shots();
    snapshot->hemicubes = solve_->form_factors->hemicubes_rendered();
    snapshot->unshot_fraction = solver.unshot_fraction();
    snapshot->seconds = solver.elapsed_seconds();
    snapshot->new_hemicubes = snapshot->hemicubes - hemicubes_at_reset_;
    snapshot->hemicubes_per_second =
        snapshot->seconds > 0 ? snapshot->new_hemicubes / snapshot->seconds : 0.0;
    snapshot->emitted_power = solver.ledger().emitted;
    snapshot->sky = sky_;
    snapshot->last_shooter = solver.last_shooter() ? std::int64_t(*solver.last_shooter()) : -1;
    if (history_.empty() || history_.back().first != solver.shots()) {
      history_.emplace_back(solver.shots(), solver.unshot_fraction());
      history_seconds_.push_back(solver.elapsed_seconds());
    }
    snapshot->history = history_;
    snapshot->history_seconds = history_seconds_;
  }
  std::lock_guard lock(mutex_);
  snapshot_ = std::move(snapshot);
}

void SolverWorker::loop() {
  // Below the UI thread: on a machine with few cores the window stays responsive, and the
  // solver still gets every cycle the UI leaves (Linux applies nice values per thread).
  setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), kNiceness);
  {
    const auto lock = DriverLock::hold();
    context_->make_current();
  }
  for (;;) {
    std::deque<std::function<void()>> commands;
    {
      std::unique_lock lock(mutex_);
      const bool busy =
          solve_ && solve_->solver && (state_ == WorkerState::Running || steps_left_ > 0);
      if (!busy && commands_.empty() && !quit_) {
        wake_.wait_for(lock, std::chrono::milliseconds(200));
      }
      if (quit_) break;
      std::swap(commands, commands_);
    }
    for (auto& command : commands) {
      try {
        command();
      } catch (const std::exception& error) {
        message_ = error.what();
      }
    }
    const bool busy =
        solve_ && solve_->solver && (state_ == WorkerState::Running || steps_left_ > 0);
    if (busy) {
      try {
        // A few dozen milliseconds of shots, then a snapshot: the picture moves smoothly and
        // commands are answered quickly.
        shoot_for(0.04);
      } catch (const std::exception& error) {
        message_ = error.what();
        state_ = WorkerState::Failed;
      }
    }
    if (busy || !commands.empty()) publish();
  }
  const auto lock = DriverLock::hold();
  solve_.reset();  // its GL objects go while the worker's context is current
  context_->release_current();
}

}  // namespace rad::app
