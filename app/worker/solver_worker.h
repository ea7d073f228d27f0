#pragma once
// The viewer's threading model, all of it:
// - The worker thread (this class) owns the scene, the element mesh, the GPU hemicube and the
//   progressive solver. Its GL context is its own (EGL surfaceless, else a hidden GLFW window)
//   and shares no objects with the window's: what the window needs travels as data.
// - It publishes immutable snapshots (colours per vertex, statistics) by swapping a shared_ptr
//   under a mutex; the UI thread takes the newest each frame and uploads it to its own buffers.
// - Commands go the other way through a small queue, carried out in order between batches of
//   shots. The UI never waits for a shot.
// - On software rasterisers the two threads' GL work is serialised by the DriverLock
//   (driver_lock.h): the window holds it for each frame, the worker for each batch of hemicubes
//   and each other piece of GL work. Nothing else is shared.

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
#include <vector>

#include <glm/glm.hpp>

#include "app/cli/cli_parsing.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/gl/gl_context.h"

namespace rad::app {

enum class WorkerState { Loading, Running, Paused, Converged, Failed };
const char* to_string(WorkerState state);

// Everything the UI shows, as of one moment of the solve. Never changed once published.
struct SolverSnapshot {
  std::uint64_t generation = 0;
  std::shared_ptr<const Scene> scene;       // changes when a scene is opened
  std::shared_ptr<const ElementMesh> mesh;  // changes when the scene is re-meshed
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
};

class SolverWorker {
 public:
  // `context` must be current on no thread; the worker makes it current on its own.
  SolverWorker(std::unique_ptr<gl::Context> context, SolverSettings settings);
  ~SolverWorker();
  SolverWorker(const SolverWorker&) = delete;
  SolverWorker& operator=(const SolverWorker&) = delete;

  // Commands: queued, carried out by the worker in order.
  void open(std::filesystem::path scene, LoadOptions options = {});
  void run();
  void pause();
  void step(std::uint64_t shots);
  void reset();
  void apply(const SolverSettings& settings);  // re-meshes if the element size changed
  void set_material(std::uint32_t material, glm::dvec3 reflectance, glm::dvec3 emission);
  // A uniform sky of this radiosity around the scene, or none; re-solves from cached rows.
  void set_sky(std::optional<glm::dvec3> sky);

  // The newest snapshot (never null after construction). Cheap: a pointer copy under a lock.
  std::shared_ptr<const SolverSnapshot> latest() const;

 private:
  void post(std::function<void()> action);
  void loop();
  void load(const std::filesystem::path& path, const LoadOptions& options);
  void rebuild(bool remesh);
  void publish();
  void shoot_for(double seconds);
  void restart();  // the solver back to its emission, the history cleared
  // A new solver for the lights and the sky as they are now (the lights' part is kept).
  void relight();

  std::unique_ptr<gl::Context> context_;
  // Worker-thread state: touched only by loop() and the commands it runs.
  struct Solve;
  std::unique_ptr<Solve> solve_;
  SolverSettings settings_;
  std::optional<glm::dvec3> sky_;
  WorkerState state_ = WorkerState::Loading;
  std::uint64_t steps_left_ = 0;
  std::string message_;
  std::vector<std::pair<std::uint64_t, double>> history_;
  std::vector<double> history_seconds_;
  std::uint64_t generation_ = 0;
  std::uint64_t hemicubes_at_reset_ = 0;  // hemicubes rendered before this solve started

  mutable std::mutex mutex_;  // guards commands_, quit_ and snapshot_
  std::condition_variable wake_;
  std::deque<std::function<void()>> commands_;
  bool quit_ = false;
  std::shared_ptr<const SolverSnapshot> snapshot_;
  std::thread thread_;
};

}  // namespace rad::app
