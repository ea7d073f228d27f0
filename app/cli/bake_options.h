#pragma once
// The radiosity-bake command line. Other tools script this interface: keep it stable.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>

#include "app/cli/cli_parsing.h"
#include "radiosity/mesh/adaptive_refinement.h"
#include "renderer/display/display_pass.h"
#include "renderer/gl/gl_context.h"

namespace rad::app {

enum class FormFactorMethod { Hemicube, Reference };

struct BakeOptions {
  std::filesystem::path scene;
  SceneSelection selection;  // --scene, --camera
  // Outputs; at least one is required.
  std::filesystem::path out_png;
  std::filesystem::path out_gltf;
  std::filesystem::path out_elements;
  std::filesystem::path log;
  // Meshing, form factors and solver.
  SolverSettings solver;
  bool single_draw = false;  // --single-draw: one draw per hemicube (for GPUs)
  FormFactorMethod form_factors = FormFactorMethod::Hemicube;
  double time_limit = 0.0;  // seconds; 0: no limit
  bool ambient = true;
  // Adaptive subdivision: solve, split the elements where neighbours differ, solve again.
  bool adaptive = false;
  AdaptiveOptions refinement;
  // Lighting besides the scene's own: a uniform sky of this radiosity (RGB), if given.
  std::optional<glm::dvec3> sky;
  // Picture.
  int width = 512;
  std::optional<int> height;  // default: from the camera's aspect ratio, else square
  // Absolute exposure (a multiplier on radiosity); unset: automatic (radiosity/output/exposure.h),
  // times 2^exposure_compensation.
  std::optional<float> exposure;
  float exposure_compensation = 0.0f;  // stops
  gl::ToneMap tone_map = gl::ToneMap::Clamp;
  gl::HeadlessBackend gl = gl::HeadlessBackend::OSMesa;
  bool quiet = false;
  bool help = false;
};

// Throws UsageError. With --help, returns options with help set and nothing else checked.
BakeOptions parse_bake_options(int argc, const char* const* argv);
std::string bake_usage();

}  // namespace rad::app
