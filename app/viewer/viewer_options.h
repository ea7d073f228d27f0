#pragma once
// The radiosity-viewer command line.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "app/cli/cli_parsing.h"
#include "app/worker/solver_worker.h"

namespace rad::app {

enum class DisplayMode { RadiosityAmbient, Radiosity, Unshot, Surface };
// Parses "ambient", "radiosity", "unshot" or "surface"; throws UsageError otherwise.
DisplayMode parse_display_mode(std::string_view name);

struct ViewerOptions {
  std::filesystem::path scene;  // empty: the bundled Cornell box
  SceneSelection selection;     // --scene, --camera
  SolverSettings solver;
  int width = 1280;
  int height = 800;
  // Scripted runs: save the window (interface included) once the solver reaches its stop rule,
  // or after `frames` frames if given, then exit.
  std::filesystem::path screenshot;
  std::uint64_t frames = 0;
  DisplayMode view = DisplayMode::RadiosityAmbient;  // to start in
  bool wireframe = false;
  bool frame_stats = false;  // print the UI's frame times, solving and idle, on exit
  bool help = false;
};

ViewerOptions parse_viewer_options(int argc, const char* const* argv);
std::string viewer_usage();

}  // namespace rad::app
