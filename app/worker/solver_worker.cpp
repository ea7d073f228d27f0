#include "app/worker/solver_worker.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <exception>
#include <future>
#include <tuple>
#include <type_traits>

#include <sys/resource.h>
#include <unistd.h>

#include "app/worker/driver_lock.h"
#include "radiosity/common/errors.h"
#include "radiosity/output/vertex_colors.h"

namespace rad::app {
namespace {

// Lowers the calling thread's priority by kWorkerNiceness below the thread that started it (as
// far as the lowest, 19). Linux applies nice values per thread, and a thread inherits its
// creator's.
void lower_this_threads_priority() {
  const auto self = static_cast<id_t>(::gettid());
  errno = 0;
  const int inherited = getpriority(PRIO_PROCESS, self);
  if (errno != 0) return;
  setpriority(PRIO_PROCESS, self, std::min(inherited + SolverWorker::kWorkerNiceness, 19));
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
    case WorkerState::Unlit:
      return "unlit";
    case WorkerState::Failed:
      return "failed";
  }
  return "?";
}

SolverWorker::SolverWorker(ContextFactory make_context, SolverSettings settings)
    : state_(NoScene{false}), settings_(settings) {
  snapshot_ = std::make_shared<const SolverSnapshot>();
  std::promise<void> started;
  std::future<void> has_context = started.get_future();
  thread_ = std::thread([this, &make_context, &started] {
    // Below the UI thread: on a machine with few cores the window stays responsive, and the
    // solver still gets every cycle the UI leaves.
    lower_this_threads_priority();
    try {
      const auto lock = DriverLock::hold();
      context_ = make_context();
      context_->make_current();
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    started.set_value();  // the constructor's locals are not touched after this
    loop();
  });
  try {
    has_context.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

SolverWorker::SolverWorker(std::unique_ptr<gl::Context> context, SolverSettings settings)
    : SolverWorker(
          [&context]() -> std::unique_ptr<gl::Context> {
            // The context was made on the calling thread: its driver threads keep that one's
            // priority.
            return std::move(context);
          },
          settings) {}

SolverWorker::~SolverWorker() {
  quitting_ = true;  // a build under way stops at its next phase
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
  const std::uint64_t ticket = ++opens_posted_;  // cancels any build before it
  post([this, scene = std::move(scene), options, ticket] { load(scene, options, ticket); });
}

void SolverWorker::run() {
  post([this] {
    if (auto* lit = std::get_if<Lit>(&state_)) {
      if (lit->motion == Motion::Paused) lit->motion = Motion::Running;
    } else if (std::holds_alternative<Unlit>(state_)) {
      refuse("nothing lights the scene: turn on the sky or give a material an emission");
    } else {
      refuse("no scene to solve: open a .gltf or .glb");
    }
  });
}

void SolverWorker::pause() {
  post([this] {
    if (auto* lit = std::get_if<Lit>(&state_)) {
      if (lit->motion == Motion::Running) lit->motion = Motion::Paused;
      lit->steps_left = 0;
    }
  });
}

void SolverWorker::step(std::uint64_t shots) {
  post([this, shots] {
    auto* lit = std::get_if<Lit>(&state_);
    if (!lit) return refuse("nothing to step: no lit scene");
    if (lit->motion == Motion::Running) lit->motion = Motion::Paused;
    if (lit->motion == Motion::Paused) lit->steps_left += shots;
  });
}

void SolverWorker::reset() {
  post([this] {
    auto* lit = std::get_if<Lit>(&state_);
    if (!lit) return refuse("nothing to reset: no lit scene");
    lit->solve->restart();
    lit->motion = Motion::Running;
    lit->steps_left = 0;
  });
}

void SolverWorker::apply(const SolverSettings& settings) {
  const std::uint64_t ticket = ++settings_posted_;  // cancels any rebuild before it
  post([this, settings, ticket] { change_settings(settings, ticket); });
}

void SolverWorker::set_material(std::uint32_t material, glm::dvec3 reflectance,
                                glm::dvec3 emission) {
  post([this, material, reflectance, emission] {
    edit_material(material, SurfaceEdit{reflectance, emission});
  });
}

void SolverWorker::set_sky(std::optional<glm::dvec3> sky) {
  post([this, sky] { change_sky(sky); });
}

void SolverWorker::flush() {
  std::promise<void> done;
  std::future<void> carried_out = done.get_future();
  post([this, &done] {
    publish();
    done.set_value();
  });
  carried_out.wait();
}

std::shared_ptr<const SolverSnapshot> SolverWorker::latest() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

Solve* SolverWorker::solve() {
  if (auto* lit = std::get_if<Lit>(&state_)) return lit->solve.get();
  if (auto* unlit = std::get_if<Unlit>(&state_)) return unlit->solve.get();
  return nullptr;
}

bool SolverWorker::busy() const {
  const auto* lit = std::get_if<Lit>(&state_);
  return lit && (lit->motion == Motion::Running || lit->steps_left > 0);
}

bool SolverWorker::refining_sky() const {
  const auto* lit = std::get_if<Lit>(&state_);
  return lit && lit->motion != Motion::Paused && lit->solve->sky_passes().second > 0;
}

void SolverWorker::hold(std::unique_ptr<Solve> solve) {
  if (!solve->notice.empty()) message_ = solve->notice;
  state_ = Lit{std::move(solve)};  // the one it replaces goes, GL objects under the driver lock
}

void SolverWorker::light_up() {
  if (auto* unlit = std::get_if<Unlit>(&state_)) {
    state_ = Lit{std::move(unlit->solve)};
  } else if (auto* lit = std::get_if<Lit>(&state_)) {
    lit->motion = Motion::Running;  // a new solver starts from its emission
    lit->steps_left = 0;
  }
}

void SolverWorker::go_dark() {
  if (auto* lit = std::get_if<Lit>(&state_)) state_ = Unlit{std::move(lit->solve)};
}

BuildProgress SolverWorker::progress(std::uint64_t open_ticket,
                                     std::optional<std::uint64_t> settings_ticket) {
  BuildProgress progress;
  progress.report = [this](const char* phase, double fraction) {
    // A snapshot at each new phase, and within one at most 20 a second.
    const auto now = std::chrono::steady_clock::now();
    const bool new_phase = phase_ != phase;
    phase_ = phase;
    phase_fraction_ = fraction;
    if (new_phase || now - last_progress_ > std::chrono::milliseconds(50)) {
      last_progress_ = now;
      publish();
    }
  };
  progress.cancelled = [this, open_ticket, settings_ticket] {
    return quitting_ || opens_posted_ != open_ticket ||
           (settings_ticket && settings_posted_ != *settings_ticket);
  };
  return progress;
}

void SolverWorker::load(const std::filesystem::path& path, const LoadOptions& options,
                        std::uint64_t ticket) {
  const BuildProgress progress = this->progress(ticket, std::nullopt);
  try {
    progress.begin("reading", 0.0);
    auto scene = std::make_shared<const Scene>(load_gltf(path, options));
    // A scene brings its own lights; one with none is shown under a white sky, which the
    // Lighting panel can change.
    const bool unlit = !scene->has_emission() && scene->lights.empty();
    const std::optional<glm::dvec3> sky = unlit ? std::optional(glm::dvec3(1.0)) : std::nullopt;
    auto solve = Solve::build(std::move(scene), nullptr, settings_, {}, sky, progress);
    // Only now, with the new solve complete, does the old one go.
    sky_ = sky;
    edits_.clear();
    message_ =
        unlit ? "no light in this scene: lit by a uniform sky of radiosity 1 (see Lighting)" : "";
    hold(std::move(solve));
  } catch (const BuildCancelled&) {
    // A newer open, or the worker closing: nothing to report, the current solve stays.
  } catch (const std::exception& error) {
    message_ = error.what();
    if (auto* none = std::get_if<NoScene>(&state_)) none->failed = true;
  }
  phase_.clear();
}

void SolverWorker::rebuild(std::uint64_t settings_ticket) {
  Solve& current = *solve();
  const bool new_mesh = needs_new_mesh(current.settings(), settings_);
  try {
    auto solve = Solve::build(current.scene(), new_mesh ? nullptr : current.geometry(), settings_,
                              edits_, sky_, progress(opens_posted_, settings_ticket));
    message_.clear();  // whatever a failed attempt before said
    hold(std::move(solve));
  } catch (const BuildCancelled&) {
  } catch (const std::exception& error) {
    message_ = std::string("kept the solve as it was: ") + error.what();
  }
  phase_.clear();
}

void SolverWorker::change_settings(const SolverSettings& settings, std::uint64_t ticket) {
  const bool new_stop =
      settings.stop_unshot != settings_.stop_unshot || settings.max_shots != settings_.max_shots;
  settings_ = settings;
  Solve* current = solve();
  if (!current) return;  // the next file opened is solved with them
  if (needs_new_mesh(current->settings(), settings_) ||
      needs_new_form_factors(current->settings(), settings_)) {
    rebuild(ticket);
  } else if (auto* lit = std::get_if<Lit>(&state_); lit && new_stop) {
    if (lit->motion == Motion::Converged) lit->motion = Motion::Running;  // carry on from here
  }
}

void SolverWorker::edit_material(std::uint32_t material, SurfaceEdit edit) {
  Solve* current = solve();
  if (!current) return refuse("no scene open: no material to edit");
  const std::size_t materials = current->scene()->materials.size();
  if (material >= materials) {
    return refuse("no material " + std::to_string(material) + " in this scene (it has " +
                  std::to_string(materials) + ")");
  }
  if (edits_.size() < materials) edits_.resize(materials);
  edits_[material] = edit;
  try {
    current->resurface(edits_);
    light_up();
    message_.clear();
  } catch (const InputError& error) {
    message_ = error.what();
    go_dark();
  }
}

void SolverWorker::change_sky(std::optional<glm::dvec3> sky) {
  sky_ = sky ? std::optional(glm::max(*sky, glm::dvec3(0.0))) : std::nullopt;
  Solve* current = solve();
  if (!current) return;  // each file opened chooses its own sky
  if (needs_new_mesh(current->settings(), settings_) ||
      needs_new_form_factors(current->settings(), settings_)) {
    // A rebuild asked for earlier failed (nothing lit the scene then): now it may not.
    return rebuild(settings_posted_);
  }
  try {
    current->relight(sky_, progress(opens_posted_, std::nullopt));
    light_up();
    message_.clear();
  } catch (const BuildCancelled&) {
  } catch (const InputError& error) {
    message_ = error.what();
    go_dark();
  }
  phase_.clear();
}

void SolverWorker::shoot_for(double seconds) {
  Lit& lit = std::get<Lit>(state_);
  ProgressiveSolver& solver = lit.solve->solver();
  SolverOptions options;
  options.stop_unshot = settings_.stop_unshot;
  options.max_shots = settings_.max_shots;
  if (lit.steps_left > 0) {
    const std::uint64_t target = solver.shots() + lit.steps_left;
    options.max_shots = options.max_shots ? std::min(options.max_shots, target) : target;
  }
  options.time_limit_seconds = solver.elapsed_seconds() + seconds;
  const std::uint64_t before = solver.shots();
  const StopReason reason = solver.run(options);
  const std::uint64_t made = solver.shots() - before;
  lit.steps_left -= std::min(lit.steps_left, made);
  const bool settings_limit = settings_.max_shots > 0 && solver.shots() >= settings_.max_shots;
  if (reason == StopReason::Converged || reason == StopReason::NothingToShoot || settings_limit) {
    lit.motion = Motion::Converged;
    lit.steps_left = 0;
  }
}

void SolverWorker::publish() {
  const auto start = std::chrono::steady_clock::now();
  auto snapshot = std::make_shared<SolverSnapshot>();
  snapshot->generation = ++generation_;
  snapshot->settings = settings_;
  snapshot->message = message_;
  snapshot->phase = phase_;
  snapshot->phase_fraction = phase_fraction_;
  snapshot->sky = sky_;
  snapshot->state = std::visit(
      [](const auto& state) {
        using S = std::decay_t<decltype(state)>;
        if constexpr (std::is_same_v<S, NoScene>) {
          return state.failed ? WorkerState::Failed : WorkerState::Loading;
        } else if constexpr (std::is_same_v<S, Unlit>) {
          return WorkerState::Unlit;
        } else {
          switch (state.motion) {
            case Motion::Running:
              return WorkerState::Running;
            case Motion::Paused:
              return state.steps_left > 0 ? WorkerState::Running : WorkerState::Paused;
            case Motion::Converged:
              return WorkerState::Converged;
          }
          return WorkerState::Paused;
        }
      },
      state_);
  if (!phase_.empty()) snapshot->state = WorkerState::Loading;
  if (Solve* solve = this->solve()) {
    const ProgressiveSolver& solver = solve->solver();
    snapshot->scene = solve->scene();
    snapshot->mesh = solve->geometry();
    const VertexColors& to_vertices = solve->vertex_colors();
    snapshot->radiosity_with_ambient = to_vertices(solver.radiosity_with_ambient());
    snapshot->radiosity = to_vertices(solver.radiosity());
    snapshot->unshot = to_vertices(solver.unshot());
    snapshot->surface = solve->surface_colors();
    float largest = 0.0f;
    for (const glm::vec3& u : snapshot->unshot) {
      largest = std::max({largest, std::abs(u.x), std::abs(u.y), std::abs(u.z)});
    }
    snapshot->unshot_scale = largest > 0.0f ? largest : 1.0f;
    snapshot->shots = solver.shots();
    snapshot->hemicubes = solve->hemicubes();
    snapshot->unshot_fraction = solver.unshot_fraction();
    snapshot->seconds = solver.elapsed_seconds();
    snapshot->new_hemicubes = snapshot->hemicubes - solve->hemicubes_at_restart();
    snapshot->hemicubes_per_second =
        snapshot->seconds > 0 ? snapshot->new_hemicubes / snapshot->seconds : 0.0;
    snapshot->emitted_power = solver.ledger().emitted;
    snapshot->last_shooter = solver.last_shooter() ? std::int64_t(*solver.last_shooter()) : -1;
    if (solve->history.empty() || solve->history.back().first != solver.shots()) {
      solve->history.emplace_back(solver.shots(), solver.unshot_fraction());
      solve->history_seconds.push_back(solver.elapsed_seconds());
    }
    std::tie(snapshot->sky_passes_done, snapshot->sky_passes_total) = solve->sky_passes();
    snapshot->history = solve->history;
    snapshot->history_seconds = solve->history_seconds;
  }
  publish_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::lock_guard lock(mutex_);
  snapshot_ = std::move(snapshot);
}

void SolverWorker::loop() {
  for (;;) {
    std::deque<std::function<void()>> commands;
    {
      std::unique_lock lock(mutex_);
      if (!busy() && !refining_sky() && commands_.empty() && !quit_) {
        wake_.wait_for(lock, std::chrono::milliseconds(200));
      }
      if (quit_) break;
      std::swap(commands, commands_);
    }
    for (auto& command : commands) {
      try {
        command();
      } catch (const std::exception& error) {
        message_ = error.what();  // a command failed: the state it left is a valid one
      }
    }
    const bool shooting = busy();
    if (shooting) {
      try {
        // A few dozen milliseconds of shots, then a snapshot: the picture moves smoothly and
        // commands are answered quickly. A snapshot of a large mesh takes long itself (its
        // colours per vertex, four times: 0.1 s for 260,000 triangles here): the shots then go
        // on for four times that, so that snapshots never take more than a fifth of the time.
        shoot_for(std::clamp(4.0 * publish_seconds_, 0.04, 0.5));
      } catch (const std::exception& error) {
        message_ = error.what();
        auto& lit = std::get<Lit>(state_);
        lit.motion = Motion::Paused;
        lit.steps_left = 0;
      }
    }
    const bool refining = refining_sky();
    if (refining) {
      try {
        // The sky first: about 0.1 s of its passes for each 0.04 s of shots, since shots made
        // under the coarse sky are partly undone by the corrections that follow. New light in
        // a converged solve: it shoots again.
        auto& lit = std::get<Lit>(state_);
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
        bool relit = false;
        do {
          relit = lit.solve->refine_sky() || relit;
        } while (refining_sky() && std::chrono::steady_clock::now() < until);
        if (relit && lit.motion == Motion::Converged) lit.motion = Motion::Running;
      } catch (const std::exception& error) {
        message_ = error.what();  // the coarser sky stays
      }
    }
    if (shooting || refining || !commands.empty()) publish();
  }
  // The solve's GL objects go while the worker's context is current (~Solve takes the driver
  // lock itself: it must not be held here).
  state_ = NoScene{false};
  const auto lock = DriverLock::hold();
  context_->release_current();
}

}  // namespace rad::app
