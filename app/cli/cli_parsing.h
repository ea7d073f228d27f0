#pragma once
// Parsing of command-line values shared by the executables: every malformed value becomes a
// UsageError (exit code 2) naming the flag.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"

namespace rad::app {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Walks a command line one argument at a time; a flag's value is the argument after it.
class ArgumentReader {
 public:
  ArgumentReader(int argc, const char* const* argv) : argc_(argc), argv_(argv) {}
  // Moves to the next argument; false when there is none.
  bool next() { return ++index_ < argc_; }
  std::string_view current() const { return argv_[index_]; }
  // Takes the argument after the current flag as its value.
  std::string_view value() {
    if (index_ + 1 >= argc_) throw UsageError(std::string(current()) + " needs a value");
    return argv_[++index_];
  }

 private:
  int argc_;
  const char* const* argv_;
  int index_ = 0;
};

// The solver settings both executables take on their command lines.
struct SolverSettings {
  double max_edge = 0.0;  // 0: the scene's default
  // Patches shoot, elements receive. < 0: twice max_edge (chosen from the discretisation study
  // in BENCHMARKS.md); 0: every element is its own patch.
  double patch_max_edge = -1.0;
  // Gather scene triangles smaller than a patch into patches (radiosity/mesh/patch_gathering.h).
  bool gather_patches = true;
  // And those smaller than an element into element groups (ElementMesh::group_first_element).
  bool group_elements = true;
  int hemicube = 128;
  // Turn each hemicube by a random angle about the normal, so that its aliasing does not line
  // up from shot to shot (on by default from the accuracy bench in BENCHMARKS.md).
  bool rotate_hemicube = true;
  // Every shot's form factors taken at the receivers (radiosity/form_factors/receiver_side.h's
  // weak rows), not only the direct light's: a closed furnace right on every element at any
  // density and N, for several times the solve.
  bool receivers_every_shot = false;
  // Shots that carry little light rendered with a coarser hemicube (N/2, N/4, not below 32:
  // HemicubeOptions::adaptive_resolution), except with receivers_every_shot, whose rows are
  // taken at the receivers and kept, so that a coarser hemicube would only miss receivers.
  bool adaptive_resolution = true;
  bool overshoot = true;
  double stop_unshot = 1e-3;
  std::uint64_t max_shots = 0;  // 0: no limit
};

// If `flag` is one of --max-edge, --patch-max-edge, --gather-patches, --group-elements, --hemicube,
// --rotate-hemicube, --receiver-side, --adaptive-resolution, --overshoot, --stop-unshot or
// --max-shots, reads its value into `settings` and returns true.
bool parse_solver_flag(std::string_view flag, ArgumentReader& arguments, SolverSettings& settings);

// The form factors' row cache for `mesh` under `settings`: larger where every row holds every
// receiver (FormFactorCache::dense_rows_budget).
std::size_t row_cache_budget(const SolverSettings& settings, const ElementMesh& mesh);

// Whether the hemicube renders weak shots coarser under `settings` (adaptive_resolution above).
inline bool coarser_weak_shots(const SolverSettings& settings) {
  return settings.adaptive_resolution && !settings.receivers_every_shot;
}

// Which glTF scene and camera to use, as both executables take them.
struct SceneSelection {
  int scene_index = -1;         // --scene INDEX; -1: the file's default
  std::string camera;           // --camera NAME|INDEX; empty: the first camera
  bool files_anywhere = false;  // --allow-outside-files
  std::size_t max_json_depth = kDefaultMaxJsonDepth;            // --max-json-depth
  std::uint64_t max_image_pixels = kDefaultMaxImagePixels;      // --max-image-pixels
  std::uint64_t max_accessor_bytes = kDefaultMaxAccessorBytes;  // --max-accessor-bytes
};

// If `flag` is --scene, --camera, --allow-outside-files, --max-json-depth, --max-image-pixels or
// --max-accessor-bytes, reads it into `selection` and returns true.
bool parse_scene_flag(std::string_view flag, ArgumentReader& arguments, SceneSelection& selection);

// How the selection asks for the file to be loaded.
LoadOptions loading_options(const SceneSelection& selection);

// The meshing the settings ask for.
MeshingOptions meshing_options(const SolverSettings& settings);

// Each throws UsageError naming the flag, with the range when the value is out of it.
double parse_double(std::string_view flag, std::string_view text);  // finite
double parse_positive(std::string_view flag, std::string_view text);
double parse_double_in(std::string_view flag, std::string_view text, double low, double high);
// A float within low..high: checked before the narrowing, so that 1e39 is refused, not inf.
float parse_float_in(std::string_view flag, std::string_view text, float low, float high);
int parse_int_in(std::string_view flag, std::string_view text, int low, int high);
std::uint64_t parse_count(std::string_view flag, std::string_view text);
std::uint64_t parse_count_in(std::string_view flag, std::string_view text, std::uint64_t low,
                             std::uint64_t high);
bool parse_switch(std::string_view flag, std::string_view text);  // on | off

}  // namespace rad::app
