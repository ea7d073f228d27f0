#pragma once
// The viewer's threading model, all of it:
// - The worker thread (this class) owns the scene, the element mesh, the GPU hemicube and the
//   progressive solver, together one Solve (worker_solve.h), built whole or not at all. Its GL
//   context is its own (EGL surfaceless, made on the worker's thread at its lower priority, else
//   a hidden GLFW window) and shares no objects with the window's: what the window needs
//   travels as data. The mesh geometry it shares is never written once published; the surface
//   values the solver reads are the worker's own.
// - It is in one of three states (NoScene, Unlit, Lit below), and every command is either
//   valid in the state it finds or refused with a message.
// - It publishes immutable snapshots (colours per vertex, statistics) by swapping a shared_ptr
//   under a mutex; the UI thread takes the newest each frame and uploads it to its own buffers.
// - Commands go the other way through a small queue, carried out in order between batches of
//   shots. The UI never waits for a shot.
// - On software rasterisers the two threads' GL work is serialised by the DriverLock
//   (driver_lock.h): the window holds it for each frame, the worker for each batch of hemicubes'
//   draws and read-back and each other piece of GL work. Nothing else is shared.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

#include "app/cli/cli_parsing.h"
#include "app/worker/worker_solve.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "renderer/gl/gl_context.h"

namespace rad::app {

// Loading: a file is being read, meshed and lit (the solve before it, if any, still shown).
// Unlit: nothing lights the scene now; its last solution is shown and nothing shoots.
// Failed: no scene, since the only file opened could not be loaded.
enum class WorkerState { Loading, Running, Paused, Converged, Unlit, Failed };
const char* to_string(WorkerState state);

// Everything the UI shows, as of one moment of the solve. Never changed once published.
struct SolverSnapshot {
  std::uint64_t generation = 0;
  std::shared_ptr<const Scene> scene;  // changes when a scene is opened
  // The mesh's geometry: changes when the scene is re-meshed, never written once published. Its
  // reflectance and emission are the file's as of the build; `surface` has the solve's.
  std::shared_ptr<const ElementMesh> mesh;
  // Per welded vertex, linear radiosity units.
  std::vector<glm::vec3> radiosity_with_ambient;
  std::vector<glm::vec3> radiosity;
  std::vector<glm::vec3> unshot;
  std::vector<glm::vec3> surface;  // emission + reflectance
  float unshot_scale = 1.0f;       // the largest unshot value, for the residual view
  WorkerState state = WorkerState::Loading;
  SolverSettings settings;
  std::uint64_t shots = 0;
  std::uint64_t hemicubes = 0;      // rendered since the mesh was built (cached rows reused)
  std::uint64_t new_hemicubes = 0;  // rendered for the solve shown
  double unshot_fraction = 1.0;
  double seconds = 0.0;
  double hemicubes_per_second = 0.0;
  glm::dvec3 emitted_power{0.0};
  std::optional<glm::dvec3> sky;  // the uniform sky's radiosity, when one lights the scene
  std::int64_t last_shooter = -1;
  std::vector<std::pair<std::uint64_t, double>> history;  // (shots, unshot fraction)
  std::vector<double> history_seconds;
  std::string message;  // the last error or notice, for the UI
  // While loading or rebuilding: the piece of work under way ("reading", "meshing", "form
  // factors", "lights", "sky", "solving") and the fraction of the whole build done before it.
  std::string phase;
  double phase_fraction = 0.0;
  // After the first picture of a scene under a sky by parallel passes: the passes done and in
  // all while the rest are rendered between shots (Solve::refine_sky); 0 and 0 otherwise.
  int sky_passes_done = 0;
  int sky_passes_total = 0;
};

class SolverWorker {
 public:
  // Makes the worker's context on the worker's own thread, after that thread has lowered its
  // priority, and waits for it: a software driver's threads for the context (llvmpipe's
  // rasterisers) then share the worker's priority, so its rasterising does not slow the
  // window's frames. Rethrows what `make_context` throws.
  using ContextFactory = std::function<std::unique_ptr<gl::Context>()>;
  // How far below the constructing thread's priority the worker's runs, in nice steps. At 10,
  // Linux gives a busy window nine tenths of a shared core; at 5, which let the worker's
  // rasterising slow the window's frames past 50 ms on the atrium, three quarters.
  static constexpr int kWorkerNiceness = 10;
  SolverWorker(ContextFactory make_context, SolverSettings settings);
  // `context` must be current on no thread; the worker makes it current on its own.
  SolverWorker(std::unique_ptr<gl::Context> context, SolverSettings settings);
  ~SolverWorker();
  SolverWorker(const SolverWorker&) = delete;
  SolverWorker& operator=(const SolverWorker&) = delete;

  // Commands: queued, carried out by the worker in order. Each is valid in every state, or is
  // refused with a line in the snapshot's message; none leaves the worker without a solve it
  // had. Opening a file cancels a load or rebuild under way, as does destroying the worker.
  void open(std::filesystem::path scene, LoadOptions options = {});
  void run();
  void pause();
  void step(std::uint64_t shots);
  void reset();
  // Re-meshes if the element or patch sizes changed, new form factors if the hemicube did.
  void apply(const SolverSettings& settings);
  void set_material(std::uint32_t material, glm::dvec3 reflectance, glm::dvec3 emission);
  // A uniform sky of this radiosity around the scene, or none; re-solves from cached rows.
  void set_sky(std::optional<glm::dvec3> sky);

  // Blocks until every command posted before it has been carried out and a snapshot of the
  // result published (for tests and scripted runs; the UI never waits).
  void flush();

  // The newest snapshot (never null after construction). Cheap: a pointer copy under a lock.
  std::shared_ptr<const SolverSnapshot> latest() const;

 private:
  void post(std::function<void()> action);
  void loop();

  // The worker's states. Every solve held is complete (worker_solve.h), so no command has a
  // half-built one to guard against.
  struct NoScene {
    bool failed;  // the only file opened could not be loaded
  };
  struct Unlit {  // nothing lights the scene: its last solution shown, nothing to shoot
    std::unique_ptr<Solve> solve;
  };
  enum class Motion { Running, Paused, Converged };
  struct Lit {
    std::unique_ptr<Solve> solve;
    Motion motion = Motion::Running;
    std::uint64_t steps_left = 0;  // shots asked for while paused
  };
  using State = std::variant<NoScene, Unlit, Lit>;

  // The commands' work, on the worker thread.
  void load(const std::filesystem::path& path, const LoadOptions& options, std::uint64_t ticket);
  void change_settings(const SolverSettings& settings, std::uint64_t ticket);
  void edit_material(std::uint32_t material, SurfaceEdit edit);
  void change_sky(std::optional<glm::dvec3> sky);
  // Builds a solve of the current solve's scene with the settings, edits and sky as they are
  // now; on success it replaces the current one, else that one stays and message_ says why.
  // A later open, or settings posted after `settings_ticket`, cancel it: they rebuild anyway.
  void rebuild(std::uint64_t settings_ticket);
  void hold(std::unique_ptr<Solve> solve);  // the new current solve, lit and running
  void light_up();                          // the current solve has a new solver: running
  void go_dark();                           // nothing lights the current solve
  Solve* solve();                           // the current one, or null
  bool busy() const;                        // lit and running, or steps asked for
  bool refining_sky() const;                // lit, not paused, and sky passes left to render
  void refuse(std::string why) { message_ = std::move(why); }
  // Reports phases (publishing a Loading snapshot each time); cancelled once an open is posted
  // after `open_ticket` (or settings after `settings_ticket`), or the worker is closing.
  BuildProgress progress(std::uint64_t open_ticket, std::optional<std::uint64_t> settings_ticket);

  void publish();
  void shoot_for(double seconds);

  std::unique_ptr<gl::Context> context_;
  // Worker-thread state: touched only by loop() and the commands it runs.
  State state_;
  SolverSettings settings_;        // as last asked for; the solve's own may lag after a failure
  std::optional<glm::dvec3> sky_;  // likewise
  SurfaceEdits edits_;             // per material of the current scene
  std::string message_;
  std::string phase_;  // non-empty while a build is under way
  double phase_fraction_ = 0.0;
  std::chrono::steady_clock::time_point last_progress_;  // the last progress snapshot
  double publish_seconds_ = 0.0;                         // how long the last snapshot took to make
  std::uint64_t generation_ = 0;

  // Read by builds to cancel themselves; written by the UI thread.
  std::atomic<std::uint64_t> opens_posted_{0};
  std::atomic<std::uint64_t> settings_posted_{0};
  std::atomic<bool> quitting_{false};

  mutable std::mutex mutex_;  // guards commands_, quit_ and snapshot_
  std::condition_variable wake_;
  std::deque<std::function<void()>> commands_;
  bool quit_ = false;
  std::shared_ptr<const SolverSnapshot> snapshot_;
  std::thread thread_;
};

}  // namespace rad::app
