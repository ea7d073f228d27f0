#pragma once
// The viewer's UI thread: takes the worker's newest snapshot each frame, uploads its colours
// with one buffer update, draws the scene and the Dear ImGui panels, and turns input into
// camera moves and worker commands.

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/viewer/fly_camera.h"
#include "app/viewer/orbit_camera.h"
#include "app/viewer/redraw_parts.h"
#include "app/viewer/viewer_options.h"
#include "app/worker/solver_worker.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "renderer/display/display_pass.h"
#include "renderer/display/gpu_mesh.h"
#include "renderer/gl/framebuffer.h"

struct GLFWwindow;

namespace rad::app {

class Viewer {
 public:
  Viewer(GLFWwindow* window, SolverWorker& worker, SolverSettings settings, DisplayMode mode,
         bool wireframe);

  // One frame: input, snapshot, scene, panels (between ImGui::NewFrame and ImGui::Render).
  void frame(int framebuffer_width, int framebuffer_height, double seconds);
  // What the last frame's work took, its buffer swap included.
  void frame_finished(double seconds);
  // Also from drag and drop (with the file's default scene and first camera).
  void open(const std::filesystem::path& scene, const LoadOptions& options = {},
            std::string camera = {});
  // A key pressed (from GLFW's key callback, so presses shorter than a frame count too).
  void key(int key);
  // Draws off screen what frames will draw, before the first (DisplayPass::warm_up()).
  void warm_up() const { display_.warm_up(); }

  // The snapshot on screen now (never null).
  const SolverSnapshot& shown() const { return *snapshot_; }
  // Whether the window's picture shows shown() whole, not an older one while a redraw goes on
  // in parts.
  bool picture_current() const {
    return !part_redraw_ && picture_mesh_ == mesh_serial_ &&
           shown_key_.generation == snapshot_->generation;
  }
  // Scene pictures drawn so far: at once, and spread over frames (a part a frame), with the
  // fewest and the most parts one of those took.
  struct RedrawCounts {
    std::uint64_t whole = 0, in_parts = 0, fewest_parts = 0, most_parts = 0;
  };
  const RedrawCounts& redraw_counts() const { return redraw_counts_; }
  bool screenshot_requested() { return std::exchange(screenshot_requested_, false); }
  const std::string& screenshot_path() const { return screenshot_path_; }
  void report(std::string message) { notice_ = std::move(message); }

 private:
  void take_snapshot();
  void upload_colors();
  void handle_input(double seconds, int framebuffer_height);
  void draw_scene(int width, int height);
  void draw_panels();
  void draw_solver_panel();
  void draw_display_panel();
  void draw_scene_panel();
  void draw_lighting_panel();
  void draw_stats_panel();
  void draw_help_panel();
  void draw_camera_panel();
  // The camera in use (orbit or fly), and a view for both to take.
  View current_view() const { return flying_ ? fly_camera_.view() : camera_.view(); }
  void place_camera(const View& view);
  void set_flying(bool flying);
  void frame_scene();  // the whole scene, from the direction the camera in use looks in
  // Sets display_settings_.exposure: automatic (recomputed when the picture's content or view
  // changes) times 2^exposure_stops_, or 2^exposure_stops_ alone when automatic is off.
  void update_exposure(const View& view, int width, int height);

  // What the last scene render showed: while it stays the same, the frame reuses the picture.
  struct SceneKey {
    std::uint64_t generation = 0;
    DisplayMode mode = DisplayMode::RadiosityAmbient;
    bool wireframe = false;
    bool highlight = false;
    View view;  // all of it: an orthographic zoom (ymag) or a roll (up) shows something else
    float exposure = 0.0f, gamma = 0.0f;
    gl::ToneMap tone_map = gl::ToneMap::Clamp;
    int width = 0, height = 0;
    bool operator==(const SceneKey&) const = default;
  };
  // Draws the scene for `key` into scene_picture_ at once.
  void render_scene(const SceneKey& key);
  // The next part of a redraw spread over frames (draw_scene()): about kFrameBudget of elements
  // into pending_picture_, which becomes scene_picture_ once all are drawn.
  void draw_part(const SceneKey& key, bool new_mesh);
  // A picture of the background alone, shown until a scene's is drawn.
  void show_empty_picture(int width, int height);
  // The bound framebuffer's colour cleared to the background.
  void clear_to_background() const;
  // The wireframe and the shooter's highlight, over a picture drawn for `view`.
  void draw_overlays(const View& view, double aspect);
  // display_settings_ as the display mode draws them.
  gl::DisplaySettings settings_for_mode() const;

  GLFWwindow* window_;
  SolverWorker& worker_;
  SolverSettings settings_;  // as edited in the panel
  gl::DisplayPass display_;
  gl::DisplaySettings display_settings_;
  DisplayMode mode_ = DisplayMode::RadiosityAmbient;
  bool wireframe_ = false;
  bool highlight_shooter_ = true;
  bool plot_against_seconds_ = false;
  bool show_help_ = false;
  OrbitCamera camera_;
  FlyCamera fly_camera_;
  bool flying_ = false;
  bool auto_exposure_ = true;
  float exposure_stops_ = 0.0f;  // compensation when automatic, else the exposure itself
  double automatic_exposure_ = 1.0;
  SceneKey exposure_key_;        // what automatic_exposure_ was computed for (its exposure unused)
  std::string camera_selector_;  // for the next scene to arrive: a camera name or index
  std::shared_ptr<const SolverSnapshot> snapshot_;
  std::shared_ptr<const ElementMesh> mesh_on_gpu_;
  std::shared_ptr<const Scene> scene_shown_;
  std::unique_ptr<gl::GpuMesh> gpu_mesh_;
  std::unique_ptr<gl::Framebuffer> scene_picture_;
  SceneKey shown_key_;
  // Which mesh on the GPU scene_picture_ shows (mesh_serial_ counts them), 0 for none.
  std::uint64_t mesh_serial_ = 0, picture_mesh_ = 0;
  // Redraw pacing (frame()): when the last redraw started, what its frame took, and whether
  // the last frame drew the scene again.
  static constexpr double kRedrawSpacing = 4.0;
  double last_redraw_start_ = -1e9;
  double redraw_seconds_ = 0.0;
  bool rendered_last_frame_ = false;
  // A redraw of new colours spread over frames: for the key it draws, the opaque elements drawn
  // so far and the frames' time so far. The window shows scene_picture_ until it is done.
  struct PartRedraw {
    SceneKey key;
    std::size_t next = 0;
    double seconds = 0.0;
    std::uint64_t parts = 0;
  };
  static constexpr double kFrameBudget = 0.015;       // seconds a frame, its other work included
  double frame_started_ = 0.0;                        // glfwGetTime() as this frame began
  static constexpr std::size_t kSmallestPart = 1024;  // elements, whatever the estimate
  std::optional<PartRedraw> part_redraw_;
  std::unique_ptr<gl::Framebuffer> pending_picture_;
  RedrawParts redraw_parts_;    // where the parts are cut, from the costs measured
  SceneKey parts_picture_;      // the picture (its key less colours) those costs were measured on
  bool drew_part_ = false;      // whether the last frame drew a part: [part_first_, + part_count_)
  bool deferred_part_ = false;  // whether the last frame put its part off (draw_part())
  RedrawCounts redraw_counts_;
  std::size_t part_first_ = 0, part_count_ = 0;
  double part_seconds_done_ = 0.0;  // the last finished part redraw's frames' time
  DisplayMode uploaded_mode_ = DisplayMode::RadiosityAmbient;
  std::uint64_t uploaded_generation_ = 0;
  std::vector<std::pair<glm::vec3, glm::vec3>> material_edits_;  // reflectance, emission
  bool sky_on_ = false;                                          // as edited in the Lighting panel
  glm::vec3 sky_radiosity_{1.0f};
  std::vector<std::string> recent_;
  char open_path_[1024] = "";
  std::string screenshot_path_ = "radiosity.png";
  char screenshot_input_[1024] = "radiosity.png";
  char export_input_[1024] = "radiosity-baked.gltf";
  bool screenshot_requested_ = false;
  std::string notice_;
};

}  // namespace rad::app
