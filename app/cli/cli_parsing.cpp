#include "app/cli/cli_parsing.h"

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "radiosity/form_factors/form_factor_cache.h"

namespace rad::app {
namespace {

// Bounds as a user reads them: 1e+300, not 1000000000000000052504760255204420248704468581...
std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}
std::string short_number(std::integral auto value) {
  return std::to_string(value);
}

template <typename Number>
[[noreturn]] void out_of_range(std::string_view flag, std::string_view text, Number low,
                               Number high) {
  throw UsageError(std::string(flag) + " must be between " + short_number(low) + " and " +
                   short_number(high) + ", got " + std::string(text));
}

// Any value of the type it is stored in; one past its range is refused with the range.
template <typename Number>
Number parse_number(std::string_view flag, std::string_view text) {
  Number value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc::result_out_of_range && end == text.data() + text.size()) {
    out_of_range(flag, text, std::numeric_limits<Number>::lowest(),
                 std::numeric_limits<Number>::max());
  }
  if (error != std::errc() || end != text.data() + text.size()) {
    throw UsageError(std::string(flag) + " expects a number, got '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

double parse_double(std::string_view flag, std::string_view text) {
  const double value = parse_number<double>(flag, text);
  if (!std::isfinite(value)) {
    throw UsageError(std::string(flag) + " expects a finite number, got '" + std::string(text) +
                     "'");
  }
  return value;
}

double parse_positive(std::string_view flag, std::string_view text) {
  const double value = parse_double(flag, text);
  if (!(value > 0.0)) throw UsageError(std::string(flag) + " must be greater than 0");
  return value;
}

double parse_double_in(std::string_view flag, std::string_view text, double low, double high) {
  const double value = parse_double(flag, text);
  if (value < low || value > high) out_of_range(flag, text, low, high);
  return value;
}

float parse_float_in(std::string_view flag, std::string_view text, float low, float high) {
  return static_cast<float>(parse_double_in(flag, text, low, high));
}

int parse_int_in(std::string_view flag, std::string_view text, int low, int high) {
  // Read wider than int, so that a value past int's range is refused with low..high too.
  const long long value = parse_number<long long>(flag, text);
  if (value < low || value > high) out_of_range(flag, text, low, high);
  return static_cast<int>(value);
}

std::uint64_t parse_count(std::string_view flag, std::string_view text) {
  return parse_number<std::uint64_t>(flag, text);
}

std::uint64_t parse_count_in(std::string_view flag, std::string_view text, std::uint64_t low,
                             std::uint64_t high) {
  const std::uint64_t value = parse_count(flag, text);
  if (value < low || value > high) out_of_range(flag, text, low, high);
  return value;
}

bool parse_switch(std::string_view flag, std::string_view text) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw UsageError(std::string(flag) + " expects on or off, got '" + std::string(text) + "'");
}

bool parse_scene_flag(std::string_view flag, ArgumentReader& arguments, SceneSelection& selection) {
  if (flag == "--scene") {
    selection.scene_index = parse_int_in(flag, arguments.value(), 0, 1 << 30);
  } else if (flag == "--camera") {
    selection.camera = arguments.value();
    if (selection.camera.empty()) throw UsageError("--camera expects a camera name or index");
  } else if (flag == "--allow-outside-files") {
    selection.files_anywhere = true;
  } else if (flag == "--max-json-depth") {
    // No more than tinygltf's recursive parser survives on a default stack with room to spare
    // (4,000 levels parse; 20,000 overflow).
    selection.max_json_depth =
        static_cast<std::size_t>(parse_int_in(flag, arguments.value(), 1, 4096));
  } else if (flag == "--max-image-pixels") {
    // stb_image decodes no side longer than 2^24 pixels.
    selection.max_image_pixels = parse_count_in(flag, arguments.value(), 1, std::uint64_t{1} << 48);
  } else if (flag == "--max-accessor-bytes") {
    selection.max_accessor_bytes =
        parse_count_in(flag, arguments.value(), 1, std::numeric_limits<std::uint64_t>::max());
  } else {
    return false;
  }
  return true;
}

LoadOptions loading_options(const SceneSelection& selection) {
  LoadOptions loading;
  loading.scene = selection.scene_index;
  loading.files_anywhere = selection.files_anywhere;
  loading.max_json_depth = selection.max_json_depth;
  loading.max_image_pixels = selection.max_image_pixels;
  loading.max_accessor_bytes = selection.max_accessor_bytes;
  return loading;
}

MeshingOptions meshing_options(const SolverSettings& settings) {
  MeshingOptions meshing;
  meshing.max_edge = settings.max_edge;
  meshing.gather_patches = settings.gather_patches;
  meshing.group_elements = settings.group_elements;
  if (settings.patch_max_edge < 0.0) {
    meshing.patch_edge_ratio = 2.0;
  } else {
    meshing.patch_max_edge = settings.patch_max_edge;
  }
  return meshing;
}

std::size_t row_cache_budget(const SolverSettings& settings, const ElementMesh& mesh) {
  return settings.receivers_every_shot
             ? FormFactorCache::dense_rows_budget(mesh.patch_count(), mesh.element_count())
             : FormFactorCache::kDefaultBudget;
}

bool parse_solver_flag(std::string_view flag, ArgumentReader& arguments, SolverSettings& settings) {
  if (flag == "--max-edge") {
    settings.max_edge = parse_positive(flag, arguments.value());
  } else if (flag == "--patch-max-edge") {
    settings.patch_max_edge = parse_double_in(flag, arguments.value(), 0.0, 1e300);
  } else if (flag == "--gather-patches") {
    settings.gather_patches = parse_switch(flag, arguments.value());
  } else if (flag == "--group-elements") {
    settings.group_elements = parse_switch(flag, arguments.value());
  } else if (flag == "--hemicube") {
    settings.hemicube = parse_int_in(flag, arguments.value(), 16, 1024);
  } else if (flag == "--rotate-hemicube") {
    settings.rotate_hemicube = parse_switch(flag, arguments.value());
  } else if (flag == "--receiver-side") {
    const std::string_view shots = arguments.value();
    if (shots != "direct" && shots != "all") {
      throw UsageError("--receiver-side expects direct or all, got '" + std::string(shots) + "'");
    }
    settings.receivers_every_shot = shots == "all";
  } else if (flag == "--adaptive-resolution") {
    settings.adaptive_resolution = parse_switch(flag, arguments.value());
  } else if (flag == "--overshoot") {
    settings.overshoot = parse_switch(flag, arguments.value());
  } else if (flag == "--stop-unshot") {
    settings.stop_unshot = parse_double_in(flag, arguments.value(), 0.0, 1.0);
  } else if (flag == "--max-shots") {
    settings.max_shots = parse_count(flag, arguments.value());
  } else {
    return false;
  }
  return true;
}

}  // namespace rad::app
