#include "app/cli/bake_options.h"

#include <filesystem>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace rad::app {
namespace {

// "R,G,B": three finite numbers of at least 0.
glm::dvec3 parse_color(std::string_view flag, std::string_view text) {
  glm::dvec3 color(0.0);
  std::string_view rest = text;
  for (int c = 0; c < 3; ++c) {
    const std::size_t comma = rest.find(',');
    if ((c < 2) == (comma == std::string_view::npos)) {
      throw UsageError(std::string(flag) + " expects R,G,B (three numbers), got '" +
                       std::string(text) + "'");
    }
    color[c] = parse_double(flag, rest.substr(0, comma));
    if (color[c] < 0.0) {
      throw UsageError(std::string(flag) + " expects values of at least 0, got '" +
                       std::string(text) + "'");
    }
    if (comma != std::string_view::npos) rest.remove_prefix(comma + 1);
  }
  return color;
}

// At least one output, and at most one of them on standard output.
void check_outputs(const BakeOptions& options) {
  const std::pair<const char*, const std::filesystem::path*> outputs[] = {
      {"--out-png", &options.out_png},
      {"--out-gltf", &options.out_gltf},
      {"--out-elements", &options.out_elements},
      {"--log", &options.log}};
  int given = 0;
  int on_stdout = 0;
  for (const auto& [flag, output] : outputs) {
    given += !output->empty();
    on_stdout += *output == "-";
  }
  if (given == 0) {
    throw UsageError("nothing to write: give --out-png, --out-gltf, --out-elements or --log");
  }
  if (on_stdout > 1) throw UsageError("only one output can go to standard output (-)");
  // Two outputs into one file would leave only the last one written (links and `..` included).
  for (std::size_t i = 0; i < std::size(outputs); ++i) {
    for (std::size_t j = i + 1; j < std::size(outputs); ++j) {
      const std::filesystem::path& a = *outputs[i].second;
      const std::filesystem::path& b = *outputs[j].second;
      if (a.empty() || b.empty() || a == "-" || b == "-") continue;
      std::error_code error_a, error_b;
      if (std::filesystem::weakly_canonical(a, error_a) ==
              std::filesystem::weakly_canonical(b, error_b) &&
          !error_a && !error_b) {
        throw UsageError(std::string(outputs[i].first) + " and " + outputs[j].first +
                         " name the same file, " + a.string() + "; give each its own");
      }
    }
  }
}

}  // namespace

std::string bake_usage() {
  return R"(Usage: radiosity-bake SCENE [options]

Solves diffuse global illumination in a glTF 2.0 scene (.gltf or .glb) by progressive
refinement radiosity with GPU hemicube form factors, headless, and writes the results.

Scene:
  --scene INDEX           the glTF scene to load (default: the file's `scene`, else 0)
  --camera NAME|INDEX     the glTF camera for --out-png, perspective or orthographic
                          (default: the first camera)
  --allow-outside-files   read buffers and images that the file's URIs place outside its
                          folder (default: refused)
  --max-json-depth N      refuse JSON nested deeper than N levels, 1..4096 (default 128)
  --max-image-pixels N    refuse an image of more than N pixels, read from its header before
                          decoding, 1..2^48 (default 67108864: 8192 x 8192)
  --max-accessor-bytes N  refuse a scene whose accessors would expand to more than N bytes
                          as they are read, each use of a shared one counted (default
                          4294967296: 4 GiB)

Output (at least one; FILE - is standard output, for one of them; the files are written
atomically and together: all are replaced at the end or, if one fails, none; a symbolic link
is written through, a device or a FIFO in place):
  --out-png FILE          the solved scene seen from the camera as PNG (without cameras:
                          from inside when the scene's centre is enclosed, a room, else a
                          framing of the scene from outside)
  --out-gltf FILE         the meshed scene with baked per-vertex radiosity, unlit materials:
                          COLOR_0 is radiosity x exposure clamped to 0..1 (linear float RGB),
                          _RADIOSITY the unclamped radiosity (.glb for the binary container)
  --out-elements FILE     one CSV row per element side (the fronts, then doubleSided backs):
                          id,cx,cy,cz,nx,ny,nz,area,rho_r,rho_g,rho_b,emit_r,emit_g,emit_b,
                          b_r,b_g,b_b,unshot_r,unshot_g,unshot_b
  --log FILE              convergence CSV: shot,seconds,shooter,unshot_fraction,hemicubes

Meshing and form factors:
  --max-edge L            longest element edge in scene units (default 1/16 of the scene's
                          bounding-box diagonal)
  --patch-max-edge L      longest patch edge: patches (pieces of the scene's triangles this
                          large) shoot, their finer elements receive, so the hemicubes follow
                          the patches and the picture the elements (default: twice the max
                          edge; 0: every element is its own patch, an element group
                          included)
  --gather-patches on|off neighbouring scene triangles smaller than a patch (dense meshes)
                          shoot together as one patch, within one material and 25 degrees of
                          normal (default on)
  --group-elements on|off  and those smaller than an element into element groups, each of
                          which receives as one element (default on; needs --gather-patches;
                          off with --form-factors reference)
  --hemicube N            hemicube resolution, 16..1024 (default 128)
  --rotate-hemicube on|off  turn the hemicube by a random angle each shot (default on: the
                          aliasing then averages out, 2.5x less error at N = 128)
  --receiver-side direct|all
                          the shots whose form factors each receiver takes from its own view
                          of the shooter, in place of the hemicube's pixels: the direct
                          light's (an emitter's first shots; default) or all of them (a closed
                          furnace within 0.5% on every element at any density; slower)
  --adaptive-resolution on|off
                          render shots that carry little light with a coarser hemicube
                          (N/2, N/4, not below 32) (default on; off with --receiver-side
                          all)
  --single-draw on|off    render each hemicube in one draw through a viewport array instead of
                          one per face (same result; for GPUs, slower on llvmpipe; default off)
  --form-factors hemicube|reference
                          GPU hemicube (default) or exact CPU form factors (slow)

Adaptive subdivision (the elements refine where the light changes; the patches stay):
  --adaptive on|off       solve, split the elements whose radiosity differs from a neighbour's
                          by more than the threshold (and whatever else keeps the mesh free of
                          T-vertices), solve again from the start (default off)
  --adaptive-threshold T  the relative difference that splits, of the brighter element or of
                          the scene's mean reflected radiosity if more (default 0.25)
  --adaptive-passes K     refinement rounds after the first solve, 1..16 (default 2)
  --element-budget N      never more elements than this (default 0: 4 x the first mesh)
  --min-edge L            never split an element whose longest edge is under 2 L, so no
                          element is smaller than L (default max edge / 8)

Lighting (besides emissive materials and the file's KHR_lights_punctual lights):
  --sky R,G,B             a uniform sky of radiosity R,G,B around the scene (e.g. 1,1,1): each
                          element receives it through the part of its hemisphere that sees no
                          surface (default: no sky)

Solver:
  --stop-unshot F         stop when the unshot power is at most F of the emitted power, 0..1
                          (default 0.001; 0 needs --max-shots or --time-limit)
  --max-shots K           stop after K shots (default 0: no limit)
  --time-limit S          stop after S seconds of solving (default 0: no limit)
  --overshoot on|off      overshooting (default on)
  --ambient on|off        add the ambient term to the PNG and the baked colours (default on)

Picture:
  --width W               image width in pixels, 1..16384 (default 512)
  --height H              image height, 1..16384 (default: width / the camera's aspect ratio,
                          else square)
  --exposure auto|X       auto (default): choose the exposure from what the camera sees, so
                          that 90% of the visible lit surface (by solid angle, emitters left
                          out) shows below 0.6 of white (linear); X: multiply radiosity by X
                          before tone mapping instead (1 shows radiosity 1 as white)
  --exposure-compensation S
                          brighten (S > 0) or darken the automatic exposure by S stops, -20..20
                          (default 0)
  --tone-map clamp|reinhard|aces  (default clamp)
  --gl osmesa|egl         headless OpenGL backend (default osmesa; egl uses a GPU when present)

Other:
  --quiet                 print errors only (no progress bar, no summary)
  --help                  show this help

Exit status: 0 on success, 1 on bad input (an unreadable or unsolvable scene, an unwritable
file), 2 on bad usage.
)";
}

BakeOptions parse_bake_options(int argc, const char* const* argv) {
  BakeOptions options;
  bool have_scene = false;
  ArgumentReader arguments(argc, argv);
  while (arguments.next()) {
    const std::string_view arg = arguments.current();
    auto value = [&] { return arguments.value(); };
    if (arg == "--help" || arg == "-h") {
      options.help = true;
      return options;
    } else if (parse_solver_flag(arg, arguments, options.solver)) {
      continue;
    } else if (parse_scene_flag(arg, arguments, options.selection)) {
      continue;
    } else if (arg == "--out-png") {
      options.out_png = value();
    } else if (arg == "--out-gltf") {
      options.out_gltf = value();
    } else if (arg == "--out-elements") {
      options.out_elements = value();
    } else if (arg == "--log") {
      options.log = value();
    } else if (arg == "--single-draw") {
      options.single_draw = parse_switch(arg, value());
    } else if (arg == "--form-factors") {
      const std::string_view method = value();
      if (method == "hemicube") {
        options.form_factors = FormFactorMethod::Hemicube;
      } else if (method == "reference") {
        options.form_factors = FormFactorMethod::Reference;
      } else {
        throw UsageError("--form-factors expects hemicube or reference, got '" +
                         std::string(method) + "'");
      }
    } else if (arg == "--adaptive") {
      options.adaptive = parse_switch(arg, value());
    } else if (arg == "--adaptive-threshold") {
      options.refinement.threshold = parse_positive(arg, value());
    } else if (arg == "--adaptive-passes") {
      options.refinement.passes = parse_int_in(arg, value(), 1, 16);
    } else if (arg == "--element-budget") {
      options.refinement.element_budget = parse_count(arg, value());
    } else if (arg == "--min-edge") {
      options.refinement.min_edge = parse_positive(arg, value());
    } else if (arg == "--time-limit") {
      options.time_limit = parse_double_in(arg, value(), 0.0, std::numeric_limits<double>::max());
    } else if (arg == "--sky") {
      options.sky = parse_color(arg, value());
    } else if (arg == "--ambient") {
      options.ambient = parse_switch(arg, value());
    } else if (arg == "--width") {
      options.width = parse_int_in(arg, value(), 1, 16384);
    } else if (arg == "--height") {
      options.height = parse_int_in(arg, value(), 1, 16384);
    } else if (arg == "--exposure") {
      const std::string_view exposure = value();
      if (exposure == "auto") {
        options.exposure.reset();
      } else {
        options.exposure = parse_float_in(arg, exposure, std::numeric_limits<float>::min(),
                                          std::numeric_limits<float>::max());
      }
    } else if (arg == "--exposure-compensation") {
      options.exposure_compensation = parse_float_in(arg, value(), -20.0f, 20.0f);
    } else if (arg == "--tone-map") {
      const std::string_view name = value();
      try {
        options.tone_map = gl::parse_tone_map(name);
      } catch (const std::invalid_argument& error) {
        throw UsageError(std::string("--tone-map: ") + error.what());
      }
    } else if (arg == "--gl") {
      const std::string_view name = value();
      try {
        options.gl = gl::parse_headless_backend(name);
      } catch (const std::invalid_argument& error) {
        throw UsageError(std::string("--gl: ") + error.what());
      }
    } else if (arg == "--quiet") {
      options.quiet = true;
    } else if (arg.starts_with("-") && arg != "-") {
      throw UsageError("unknown option '" + std::string(arg) + "'");
    } else if (have_scene) {
      throw UsageError("more than one scene given ('" + options.scene.string() + "' and '" +
                       std::string(arg) + "')");
    } else {
      options.scene = arg;
      have_scene = true;
    }
  }
  if (!have_scene) throw UsageError("no scene given");
  if (options.adaptive && options.form_factors == FormFactorMethod::Reference) {
    // Refined elements stay in their coarse parents' patches, which the reference cannot shoot.
    throw UsageError("--adaptive on needs --form-factors hemicube");
  }
  if (options.solver.receivers_every_shot && options.form_factors == FormFactorMethod::Reference) {
    // The reference's rows are exact already.
    throw UsageError("--receiver-side all needs --form-factors hemicube");
  }
  if (options.form_factors == FormFactorMethod::Reference) {
    // The exact reference shoots from elements: single-level unless patches were asked for.
    if (options.solver.patch_max_edge > 0.0) {
      throw UsageError("--form-factors reference shoots from elements; drop --patch-max-edge");
    }
    options.solver.patch_max_edge = 0.0;
    // And from single triangles: a single-level mesh would gather small ones into patches.
    options.solver.group_elements = false;
  }
  check_outputs(options);
  if (options.exposure && options.exposure_compensation != 0.0f) {
    throw UsageError("--exposure-compensation adjusts --exposure auto; drop one of them");
  }
  if (options.solver.stop_unshot == 0.0 && options.solver.max_shots == 0 &&
      options.time_limit == 0.0) {
    // Unshot power never reaches exactly 0 in a scene that reflects: the bake would not end.
    throw UsageError("--stop-unshot 0 never stops on its own; add --max-shots or --time-limit");
  }
  return options;
}

}  // namespace rad::app
