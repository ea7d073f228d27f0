#include "app/viewer/viewer_options.h"

#include <string_view>

namespace rad::app {

DisplayMode parse_display_mode(std::string_view name) {
  if (name == "ambient") return DisplayMode::RadiosityAmbient;
  if (name == "radiosity") return DisplayMode::Radiosity;
  if (name == "unshot") return DisplayMode::Unshot;
  if (name == "surface") return DisplayMode::Surface;
  throw UsageError("--view expects ambient, radiosity, unshot or surface, got '" +
                   std::string(name) + "'");
}

std::string viewer_usage() {
  return R"(Usage: radiosity-viewer [SCENE] [options]

Opens a glTF 2.0 scene (default: the bundled Cornell box) and solves its radiosity on a worker
thread while you watch it converge. Without a display, use radiosity-bake.

Solver (also in the window):
  --scene INDEX       the glTF scene to load (default: the file's `scene`, else 0)
  --camera NAME|INDEX the glTF camera to start from, perspective or orthographic (default: the
                      first camera)
  --allow-outside-files  read buffers and images that the file's URIs place outside its folder
                      (default: refused)
  --max-json-depth N  refuse JSON nested deeper than N levels, 1..4096 (default 128)
  --max-image-pixels N  refuse an image of more than N pixels, read from its header before
                      decoding, 1..2^48 (default 67108864: 8192 x 8192)
  --max-accessor-bytes N  refuse a scene whose accessors would expand to more than N bytes as
                      they are read, each use of a shared one counted (default 4294967296:
                      4 GiB)
  --max-edge L        longest element edge in scene units (default 1/16 of the scene's size)
  --patch-max-edge L  longest patch edge: patches shoot, elements receive (default: twice the
                      max edge; 0: every element is its own patch, an element group
                      included)
  --gather-patches on|off  small neighbouring scene triangles shoot together as one patch
                      (default on)
  --group-elements on|off  and those smaller than an element receive as one element
                      (default on)
  --hemicube N        hemicube resolution, 16..1024 (default 128)
  --rotate-hemicube on|off  a random turn of the hemicube each shot (default on)
  --receiver-side direct|all  form factors at the receivers for the direct light, or every
                      shot (default direct)
  --adaptive-resolution on|off  shots that carry little light on a coarser hemicube (N/2,
                      N/4, not below 32) (default on; off with --receiver-side all)
  --overshoot on|off  overshooting (default on)
  --stop-unshot F     stop when the unshot power is at most F of the emitted (default 0.001)
  --max-shots K       stop after K shots (default 0: no limit)

Window:
  --width W --height H   window size in screen coordinates (default 1280 x 800)
  --view MODE         start showing ambient (radiosity with the ambient term, the default),
                      radiosity, unshot (the residual on its own scale) or surface (emission
                      and reflectance)
  --wireframe         start with the element wireframe on

Scripted runs:
  --screenshot FILE   save the window, interface included, as PNG once the solver stops
                      (or after --frames N frames), then exit
  --frames N          with --screenshot: save after N frames instead (default 0: once the
                      solver stops)
  --frame-stats       on exit, print the time the UI spent on a frame while the solver ran
                      and while it loaded (median, 90th percentile, worst, how many over
                      50 ms), and while it was idle (median), how many scene pictures
                      were drawn at once and how many over several frames, in how many parts,
                      and where the slowest frame's time went

  --help              show this help

Exit status: 0 on success, 1 when no window can be opened or the scene is unusable in a
scripted run, 2 on bad usage.
)";
}

ViewerOptions parse_viewer_options(int argc, const char* const* argv) {
  ViewerOptions options;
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
    } else if (arg == "--width") {
      options.width = parse_int_in(arg, value(), 200, 16384);
    } else if (arg == "--height") {
      options.height = parse_int_in(arg, value(), 150, 16384);
    } else if (arg == "--screenshot") {
      options.screenshot = value();
    } else if (arg == "--frames") {
      options.frames = parse_count(arg, value());
    } else if (arg == "--view") {
      options.view = parse_display_mode(value());
    } else if (arg == "--wireframe") {
      options.wireframe = true;
    } else if (arg == "--frame-stats") {
      options.frame_stats = true;
    } else if (arg.starts_with("-")) {
      throw UsageError("unknown option '" + std::string(arg) + "'");
    } else if (have_scene) {
      throw UsageError("more than one scene given");
    } else {
      options.scene = arg;
      have_scene = true;
    }
  }
  if (options.frames > 0 && options.screenshot.empty()) {
    throw UsageError("--frames goes with --screenshot FILE");
  }
  return options;
}

}  // namespace rad::app
