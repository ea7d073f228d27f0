#pragma once
// A scene solved as radiosity-bake solves it (mesh, GPU hemicube with exact near field and row
// cache, progressive solver), for the GL tests. Needs the shared test GL context.

#include <cstdint>
#include <vector>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "tests/support/gl_test_context.h"

namespace rad::test {

struct SolvedScene {
  ElementMesh mesh;
  std::vector<glm::dvec3> radiosity;
  std::vector<glm::dvec3> unshot;
  EnergyLedger ledger;
  StopReason reason = StopReason::Running;
  std::uint64_t shots = 0;
  std::uint64_t hemicubes = 0;
};

inline SolvedScene solve_with_hemicube(const Scene& scene, double max_edge,
                                       const gl::HemicubeOptions& options, double stop_unshot,
                                       bool overshoot = true, std::uint64_t max_shots = 0,
                                       double patch_max_edge = 0.0) {
  shared_gl_context();
  SolvedScene solved;
  MeshingOptions meshing;
  meshing.max_edge = max_edge;
  meshing.patch_max_edge = patch_max_edge;
  solved.mesh = mesh_scene(scene, meshing);
  gl::HemicubeFormFactors form_factors(solved.mesh, options);
  ProgressiveSolver solver(solved.mesh, form_factors, overshoot);
  SolverOptions until;
  until.stop_unshot = stop_unshot;
  until.max_shots = max_shots;
  solved.reason = solver.run(until);
  solved.radiosity = solver.radiosity();
  solved.unshot = solver.unshot();
  solved.ledger = solver.ledger();
  solved.shots = solver.shots();
  solved.hemicubes = form_factors.hemicubes_rendered();
  return solved;
}

inline SolvedScene solve_with_hemicube(const Scene& scene, double max_edge, int resolution,
                                       double stop_unshot, bool overshoot = true,
                                       std::uint64_t max_shots = 0, double patch_max_edge = 0.0) {
  gl::HemicubeOptions options;
  options.resolution = resolution;
  return solve_with_hemicube(scene, max_edge, options, stop_unshot, overshoot, max_shots,
                             patch_max_edge);
}

}  // namespace rad::test
