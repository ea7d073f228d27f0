// radiosity-viewer: watch progressive refinement radiosity converge. The solver runs on a worker
// thread with its own GL context; this thread draws the newest snapshot every frame.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "app/cli/bundled_assets.h"
#include "app/viewer/viewer.h"
#include "app/viewer/viewer_options.h"
#include "app/worker/driver_lock.h"
#include "app/worker/solver_worker.h"
#include "radiosity/common/atomic_file.h"
#include "radiosity/common/errors.h"
#include "radiosity/output/png_io.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "renderer/gl/gl.h"
#include "renderer/gl/gl_context.h"

namespace {

constexpr int kExitBadInput = 1;
constexpr int kExitBadUsage = 2;

rad::Image read_window(int width, int height) {
  rad::Image image{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  std::vector<std::uint8_t> bottom_up(image.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height; ++y) {
    std::memcpy(&image.rgba[y * row], &bottom_up[(height - 1 - y) * row], row);
  }
  return image;
}

// How many of `seconds` are over `limit`.
std::size_t count_over(const std::vector<double>& seconds, double limit) {
  return static_cast<std::size_t>(
      std::count_if(seconds.begin(), seconds.end(), [&](double s) { return s > limit; }));
}

// The p-quantile (0..1) of `seconds`, the nearest rank's, in milliseconds; 0 for none.
double quantile_ms(std::vector<double> seconds, double p) {
  if (seconds.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(p * static_cast<double>(seconds.size() - 1) + 0.5);
  std::nth_element(seconds.begin(), seconds.begin() + rank, seconds.end());
  return 1e3 * seconds[rank];
}

// The UI's time per frame, for --frame-stats: while the worker loads or rebuilds a scene, while
// it solves, and while it is idle. Only then does each frame end in glFinish, so that the time
// counts the frame's rendering and not only its submission: otherwise the driver is left to
// overlap it with the next frame.
class FrameStats {
 public:
  enum class Worker { Building, Solving, Idle };
  // Where a frame's time went, in seconds: waiting for the driver lock (the worker's GL work
  // between two of its draws), the frame's own drawing, and the buffer swap and the wait for
  // the rasteriser after it (the picture's copy to the window, the window system's part).
  struct Parts {
    double waiting = 0.0;
    double drawing = 0.0;
    double presenting = 0.0;
    double total() const { return waiting + drawing + presenting; }
  };
  static constexpr double kSlowFrame = 0.05;  // seconds: slower frames are counted
  explicit FrameStats(bool enabled) : enabled_(enabled) {}
  bool enabled() const { return enabled_; }
  void add(Worker worker, const Parts& parts) {
    if (!enabled_) return;
    auto& frames = frames_[static_cast<int>(worker)];
    frames.seconds.push_back(parts.total());
    if (frames.slowest.total() < parts.total()) frames.slowest = parts;
  }
  void print(const rad::app::SolverSnapshot& shown,
             const rad::app::Viewer::RedrawCounts& redraws) const {
    if (!enabled_) return;
    const auto& building = frames_[static_cast<int>(Worker::Building)].seconds;
    const auto& solving = frames_[static_cast<int>(Worker::Solving)].seconds;
    const auto& idle = frames_[static_cast<int>(Worker::Idle)].seconds;
    std::fprintf(stderr,
                 "radiosity-viewer: UI time per frame: median %.2f ms while solving (90th "
                 "percentile %.2f ms, worst %.2f ms, %zu over 50 ms; %zu frames), %.2f ms while "
                 "loading (90th percentile %.2f ms, worst %.2f ms, %zu over 50 ms; %zu frames), "
                 "%.2f ms idle (%zu frames); solver: %s after %.2f s; scene pictures: %llu drawn "
                 "at once, %llu over %llu to %llu frames each\n",
                 quantile_ms(solving, 0.5), quantile_ms(solving, 0.9), quantile_ms(solving, 1.0),
                 count_over(solving, kSlowFrame), solving.size(), quantile_ms(building, 0.5),
                 quantile_ms(building, 0.9), quantile_ms(building, 1.0),
                 count_over(building, kSlowFrame), building.size(), quantile_ms(idle, 0.5),
                 idle.size(), rad::app::to_string(shown.state), shown.seconds,
                 static_cast<unsigned long long>(redraws.whole),
                 static_cast<unsigned long long>(redraws.in_parts),
                 static_cast<unsigned long long>(redraws.fewest_parts),
                 static_cast<unsigned long long>(redraws.most_parts));
    const Parts& solving_worst = frames_[static_cast<int>(Worker::Solving)].slowest;
    const Parts& building_worst = frames_[static_cast<int>(Worker::Building)].slowest;
    std::fprintf(stderr,
                 "radiosity-viewer: the slowest frame while solving: %.2f ms waiting for the "
                 "worker's GL work, %.2f ms drawing, %.2f ms presenting; while loading: %.2f, "
                 "%.2f, %.2f ms\n",
                 1e3 * solving_worst.waiting, 1e3 * solving_worst.drawing,
                 1e3 * solving_worst.presenting, 1e3 * building_worst.waiting,
                 1e3 * building_worst.drawing, 1e3 * building_worst.presenting);
  }

 private:
  struct Frames {
    std::vector<double> seconds;  // of UI work per frame
    Parts slowest;
  };
  bool enabled_;
  std::array<Frames, 3> frames_;  // by Worker
};

void on_key(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
  auto* viewer = static_cast<rad::app::Viewer*>(glfwGetWindowUserPointer(window));
  if (viewer && action == GLFW_PRESS) viewer->key(key);
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* viewer = static_cast<rad::app::Viewer*>(glfwGetWindowUserPointer(window));
  if (viewer && count > 0) viewer->open(paths[0]);
}

// Set-up and teardown as guards, each undoing one step of the set-up, so that however
// run_viewer leaves (an exception from inside the frame loop included) they run in the reverse
// order: the viewer's callbacks unhooked, the worker joined, ImGui's OpenGL backend, its GLFW
// backend, its context, the window, GLFW.

class GlfwLibrary {
 public:
  GlfwLibrary() {
    glfwSetErrorCallback([](int, const char*) {});
    if (!glfwInit()) {
      const char* reason = nullptr;
      glfwGetError(&reason);
      throw rad::InputError(std::string("no display to open a window on (") +
                            (reason ? reason : "GLFW could not start") +
                            "); without a display, use radiosity-bake to render to a PNG");
    }
  }
  ~GlfwLibrary() { glfwTerminate(); }
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;
};

class ImGuiSession {
 public:
  explicit ImGuiSession(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    float scale = 1.0f;
    glfwGetWindowContentScale(window, &scale, nullptr);
    ImGui::GetStyle().ScaleAllSizes(scale);
    ImGui::GetIO().FontGlobalScale = scale;
  }
  ~ImGuiSession() { ImGui::DestroyContext(); }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

class ImGuiGlfwBackend {
 public:
  explicit ImGuiGlfwBackend(GLFWwindow* window) {
    // Installed before ImGui's, which calls it after its own.
    glfwSetKeyCallback(window, on_key);
    if (!ImGui_ImplGlfw_InitForOpenGL(window, true)) {
      throw rad::gl::GlError("ImGui could not start on the GLFW window");
    }
  }
  ~ImGuiGlfwBackend() { ImGui_ImplGlfw_Shutdown(); }
  ImGuiGlfwBackend(const ImGuiGlfwBackend&) = delete;
  ImGuiGlfwBackend& operator=(const ImGuiGlfwBackend&) = delete;
};

class ImGuiOpenGlBackend {
 public:
  ImGuiOpenGlBackend() {
    if (!ImGui_ImplOpenGL3_Init("#version 450")) {
      throw rad::gl::GlError("ImGui could not start on OpenGL 4.5");
    }
  }
  ~ImGuiOpenGlBackend() { ImGui_ImplOpenGL3_Shutdown(); }
  ImGuiOpenGlBackend(const ImGuiOpenGlBackend&) = delete;
  ImGuiOpenGlBackend& operator=(const ImGuiOpenGlBackend&) = delete;
};

// The window's callbacks reach the viewer through the user pointer for as long as this lives.
class ViewerCallbacks {
 public:
  ViewerCallbacks(GLFWwindow* window, rad::app::Viewer& viewer) : window_(window) {
    glfwSetWindowUserPointer(window_, &viewer);
    glfwSetDropCallback(window_, on_drop);
  }
  ~ViewerCallbacks() {
    glfwSetDropCallback(window_, nullptr);
    glfwSetWindowUserPointer(window_, nullptr);
  }
  ViewerCallbacks(const ViewerCallbacks&) = delete;
  ViewerCallbacks& operator=(const ViewerCallbacks&) = delete;

 private:
  GLFWwindow* window_;
};

// The worker, with a context of its own. EGL without a surface keeps the worker away from the
// X connection the window uses (two threads on one Xlib display crash llvmpipe's GLX); with
// glvnd both hand out the same dispatching entry points, so one glad table serves both. It is
// made on the worker's thread (SolverWorker's factory). Where EGL is missing, a hidden GLFW
// window does the job, made here since GLFW makes windows on the main thread alone; `window` is
// current again on return.
std::unique_ptr<rad::app::SolverWorker> start_worker(rad::gl::GlfwContext& window,
                                                     const rad::app::SolverSettings& settings) {
  try {
    return std::make_unique<rad::app::SolverWorker>(
        [] {
          auto context = rad::gl::create_egl_context();
          context->release_current();
          return context;
        },
        settings);
  } catch (const rad::gl::GlError&) {
    auto context =
        std::make_unique<rad::gl::GlfwContext>("radiosity worker", 16, 16, /*visible=*/false);
    context->release_current();
    window.make_current();
    return std::make_unique<rad::app::SolverWorker>(std::move(context), settings);
  }
}

// One frame's GL work, all of it under the driver lock (a no-op on GPU drivers), up to but not
// including the swap.
void draw_frame(rad::app::Viewer& viewer, int width, int height, double seconds) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  viewer.frame(width, height, seconds);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

// Scripted runs (--screenshot) end once the solver has stopped, or after the frames asked for;
// F12 and the panel's button save the window at any time. Returns true when the run is over.
bool save_pictures(const rad::app::ViewerOptions& options, rad::app::Viewer& viewer,
                   std::uint64_t frames, int width, int height) {
  const rad::app::SolverSnapshot& shown = viewer.shown();
  // Stopped, and its last colours drawn whole (a large scene's are drawn over a few frames).
  const bool stopped = shown.state == rad::app::WorkerState::Converged && viewer.picture_current();
  const bool failed = shown.state == rad::app::WorkerState::Failed;
  if (!options.screenshot.empty() &&
      (options.frames > 0 ? frames >= options.frames : stopped || failed)) {
    if (failed) throw rad::InputError(shown.message);
    rad::write_png(options.screenshot, read_window(width, height));
    return true;
  }
  if (viewer.screenshot_requested()) {
    try {
      rad::write_png(viewer.screenshot_path(), read_window(width, height));
      viewer.report("saved " + viewer.screenshot_path());
    } catch (const rad::InputError& error) {
      viewer.report(error.what());
    }
  }
  return false;
}

void frame_loop(const rad::app::ViewerOptions& options, GLFWwindow* window,
                rad::app::Viewer& viewer) {
  {
    // Everything frames draw is drawn once before the window shows: a driver that compiles its
    // shaders at their first draw (llvmpipe: the picture's copy to the window, ImGui's and the
    // scene's, 0.1 s together) does so out of sight, not in the first frames a user watches.
    const auto driver = rad::app::DriverLock::hold();
    viewer.warm_up();
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    draw_frame(viewer, width, height, 0.0);
    glFinish();
  }
  glfwShowWindow(window);
  FrameStats stats(options.frame_stats);
  std::uint64_t frames = 0;
  double last = glfwGetTime();
  while (!glfwWindowShouldClose(window)) {
    // At most about 60 frames a second even where vsync does nothing (Xvfb, llvmpipe), 30
    // while the worker solves or builds: every frame the UI draws is CPU the worker does not
    // get (and on llvmpipe the worker lets a waiting frame draw between its draws), and the
    // picture changes only 25 times a second then anyway.
    const rad::app::SolverSnapshot& shown = viewer.shown();
    const bool building = shown.state == rad::app::WorkerState::Loading || !shown.phase.empty();
    const bool worker_busy = building || shown.state == rad::app::WorkerState::Running;
    const double period = worker_busy ? 1.0 / 30.0 : 1.0 / 60.0;
    glfwWaitEventsTimeout(std::max(1e-3, period - (glfwGetTime() - last)));
    const double now = glfwGetTime();
    const auto worker = building ? FrameStats::Worker::Building
                        : shown.state == rad::app::WorkerState::Running
                            ? FrameStats::Worker::Solving
                            : FrameStats::Worker::Idle;
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    bool last_frame = false;
    double held = now;  // when the frame's own work began, after any wait for the lock
    double drawn = now, end = now;
    {
      const auto driver = rad::app::DriverLock::hold();
      held = glfwGetTime();
      draw_frame(viewer, width, height, now - last);
      last = now;
      ++frames;
      last_frame = save_pictures(options, viewer, frames, width, height);
      if (last_frame) glfwSetWindowShouldClose(window, GLFW_TRUE);
      drawn = glfwGetTime();
      glfwSwapBuffers(window);
      if (stats.enabled()) glFinish();
      end = glfwGetTime();
    }
    viewer.frame_finished(end - held);
    // The scripted run's last frame reads the window back and writes the PNG: not a frame a
    // user waits for, so not one the statistics count.
    if (!last_frame) stats.add(worker, {held - now, drawn - held, end - drawn});
  }
  stats.print(viewer.shown(), viewer.redraw_counts());
}

int run_viewer(const rad::app::ViewerOptions& options) {
  if (!options.screenshot.empty()) rad::check_writable(options.screenshot);
  const GlfwLibrary glfw;
  // Shown once the first frame is drawn (frame_loop).
  rad::gl::GlfwContext window("radiosity", options.width, options.height, /*visible=*/false);
  glfwSwapInterval(1);
  rad::app::DriverLock::configure_for(rad::gl::Context::describe_current());
  const ImGuiSession imgui(window.window());
  const ImGuiGlfwBackend imgui_glfw(window.window());
  const ImGuiOpenGlBackend imgui_opengl;

  const auto worker = start_worker(window, options.solver);
  rad::app::Viewer viewer(window.window(), *worker, options.solver, options.view,
                          options.wireframe);
  const ViewerCallbacks callbacks(window.window(), viewer);
  const std::filesystem::path scene =
      options.scene.empty() ? rad::app::bundled_asset("cornell_box.gltf") : options.scene;
  viewer.open(scene, rad::app::loading_options(options.selection), options.selection.camera);
  frame_loop(options, window.window(), viewer);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  rad::app::ViewerOptions options;
  try {
    options = rad::app::parse_viewer_options(argc, argv);
  } catch (const rad::app::UsageError& error) {
    std::fprintf(stderr, "radiosity-viewer: error: %s (see radiosity-viewer --help)\n",
                 error.what());
    return kExitBadUsage;
  }
  if (options.help) {
    std::fputs(rad::app::viewer_usage().c_str(), stdout);
    return 0;
  }
  try {
    return run_viewer(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "radiosity-viewer: error: %s\n", error.what());
  }
  return kExitBadInput;
}
