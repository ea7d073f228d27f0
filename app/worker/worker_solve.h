#pragma once
// One solve of the viewer's worker: a scene, the geometry of its element mesh, the GPU form
// factors over it, the light arriving from outside the mesh, and a progressive solver. A Solve
// is built whole or not at all (build() throws and leaves nothing behind), so the worker holds
// either a complete solve or none, and a failed rebuild leaves the previous one as it was.
//
// Geometry and surface values are kept apart: the geometry is published to the window as a
// shared_ptr<const ElementMesh> that nobody writes once built; the reflectance and emission the
// solver reads live in a private copy (made at the first material edit) with the user's edits
// on it. Edits are per material and are applied to every mesh the worker builds, so they
// survive a re-mesh.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "app/cli/cli_parsing.h"
#include "app/worker/driver_lock.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/progressive_solver.h"

namespace rad {
class VertexColors;
}  // namespace rad

namespace rad::gl {
class HemicubeFormFactors;
class SkyPasses;
struct SkyOptions;
}  // namespace rad::gl

namespace rad::app {

// A material's surface values as set in the panel: they replace the file's.
struct SurfaceEdit {
  glm::dvec3 reflectance{0.0};
  glm::dvec3 emission{0.0};
};
using SurfaceEdits = std::vector<std::optional<SurfaceEdit>>;  // per material; empty: none

// Sets every element of an edited material to its edit, reflectance clamped to [0, 0.99] (as
// clamp_reflectance does to the file's, so that a closed scene converges), emission to >= 0.
void apply_surface_edits(ElementMesh& mesh, const SurfaceEdits& edits);

// Thrown out of a build that a newer command made pointless: another file opened, or the worker
// closing. Not a std::exception, so that no error handler mistakes it for a failure to report.
struct BuildCancelled {};

// How a build tells where it is, and learns whether to go on. Each phase of a build is one
// piece of work that cannot be interrupted: cancellation is checked between them.
struct BuildProgress {
  std::function<void(const char* phase, double fraction)> report;  // fraction of the build
  std::function<bool()> cancelled;
  // Throws BuildCancelled if asked to stop, else reports the phase about to start.
  void begin(const char* phase, double fraction) const;
};

// Whether going from `built` to `wanted` needs a new mesh, or new form factors on the same one.
bool needs_new_mesh(const SolverSettings& built, const SolverSettings& wanted);
bool needs_new_form_factors(const SolverSettings& built, const SolverSettings& wanted);

class Solve {
 public:
  // Meshes `scene` (or reuses `geometry`, from a solve of the same scene and mesh settings),
  // renders the lights' and the sky's first bounce and makes a solver. Throws InputError where
  // nothing lights the scene or the GL work fails, BuildCancelled when progress says so.
  static std::unique_ptr<Solve> build(std::shared_ptr<const Scene> scene,
                                      std::shared_ptr<const ElementMesh> geometry,
                                      const SolverSettings& settings, const SurfaceEdits& edits,
                                      std::optional<glm::dvec3> sky, const BuildProgress& progress);
  ~Solve();  // its GL objects go under the driver lock
  Solve(const Solve&) = delete;
  Solve& operator=(const Solve&) = delete;

  // A new solver for this sky, the lights' part kept. Throws InputError where nothing would
  // light the scene: the solver (and the picture) stay as they were.
  void relight(std::optional<glm::dvec3> sky, const BuildProgress& progress);
  // New surface values, then a new solver from the cached rows. Throws InputError where
  // nothing would emit: the values are in, the last solution stays shown.
  void resurface(const SurfaceEdits& edits);
  // The solver back to its emission, the history cleared.
  void restart();
  // A sky by parallel passes starts from a coarser sky of kCoarseSkyDirections (about 1/8 of
  // the time) so that the first picture does not wait for the whole one; each call renders one
  // more pass of the full sky (its GL under the driver lock, its sampling outside it), and the last
  // gives the solver the difference in light (ProgressiveSolver::add_direct_irradiance). Returns
  // whether the solver got new light.
  bool refine_sky();
  // (passes done, passes in all) of the full sky while it is being rendered; (0, 0) otherwise.
  std::pair<int, int> sky_passes() const;
  // A spherical Fibonacci set of 32: +4.7% on the open box's floor where the full sky's 256
  // give -0.89% (BENCHMARKS.md, "The sky by parallel passes").
  static constexpr int kCoarseSkyDirections = 32;

  const std::shared_ptr<const Scene>& scene() const { return scene_; }
  const std::shared_ptr<const ElementMesh>& geometry() const { return geometry_; }
  // The mesh the solver reads: the geometry with the edited surface values.
  const ElementMesh& surfaced() const { return surfaced_ ? *surfaced_ : *geometry_; }
  // Element values to vertex colours on this geometry, its groups' slopes found once; and the
  // surface's colours (emission plus reflectance), found again only after an edit.
  const VertexColors& vertex_colors();
  const std::vector<glm::vec3>& surface_colors();
  const SolverSettings& settings() const { return settings_; }  // what it was built with
  ProgressiveSolver& solver() { return *solver_; }
  const ProgressiveSolver& solver() const { return *solver_; }
  std::uint64_t hemicubes() const;
  std::uint64_t hemicubes_at_restart() const { return hemicubes_at_restart_; }
  // (shots, unshot fraction) and the seconds at each, since the solver started.
  std::vector<std::pair<std::uint64_t, double>> history;
  std::vector<double> history_seconds;
  std::string notice;  // what the build changed in the file's materials, if anything

 private:
  Solve() = default;
  // A solver lit by `irradiance`; throws InputError where nothing emits and nothing is lit.
  void make_solver(std::vector<glm::dvec3> irradiance);
  std::vector<glm::dvec3> irradiance_under(std::optional<glm::dvec3> sky,
                                           const BuildProgress& progress);
  // gl::sky_fractions with these options, one pass at a time: each one drawn under the driver
  // lock and sampled outside it, reporting and cancellable between them.
  std::vector<glm::dvec3> sky_fractions_in_stages(const gl::SkyOptions& options,
                                                  const BuildProgress& progress);

  std::shared_ptr<const Scene> scene_;
  std::shared_ptr<const ElementMesh> geometry_;  // published: never written once built
  std::unique_ptr<ElementMesh> surfaced_;        // null until the first edit after the build
  std::unique_ptr<VertexColors> vertex_colors_;  // of geometry_, made at the first picture
  std::vector<glm::vec3> surface_colors_;        // empty: not yet, or edited since
  SolverSettings settings_;
  std::unique_ptr<gl::HemicubeFormFactors> form_factors_;
  std::unique_ptr<HookedRows> rows_;          // what the solver and the sky ask for rows
  std::vector<glm::dvec3> light_irradiance_;  // from the punctual lights, per element
  // The part of each side's hemisphere that sees the sky, per channel (gl::sky_fractions: tinted
  // through glass), on a mesh of many patches: found once per solve at the first sky (then
  // refined), so a sky edit renders none.
  std::vector<glm::dvec3> sky_fractions_;
  std::unique_ptr<gl::SkyPasses> sky_passes_;  // the full sky, while it is being rendered
  std::vector<glm::dvec3> irradiance_;         // lights and sky together: the solver's
  std::optional<glm::dvec3> sky_;
  std::unique_ptr<ProgressiveSolver> solver_;  // never null once built
  std::uint64_t hemicubes_at_restart_ = 0;
};

}  // namespace rad::app
