#include "app/viewer/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "radiosity/common/errors.h"
#include "radiosity/output/exposure.h"
#include "renderer/gl/gl.h"

namespace rad::app {

Viewer::Viewer(GLFWwindow* window, SolverWorker& worker, SolverSettings settings, DisplayMode mode,
               bool wireframe)
    : window_(window),
      worker_(worker),
      settings_(settings),
      mode_(mode),
      wireframe_(wireframe),
      snapshot_(worker.latest()) {
  display_settings_.background = glm::vec3(0.08f, 0.08f, 0.09f);
}

void Viewer::open(const std::filesystem::path& scene, const LoadOptions& options,
                  std::string camera) {
  worker_.open(scene, options);
  camera_selector_ = std::move(camera);
  recent_.erase(std::remove(recent_.begin(), recent_.end(), scene.string()), recent_.end());
  recent_.insert(recent_.begin(), scene.string());
  if (recent_.size() > 8) recent_.pop_back();
}

void Viewer::take_snapshot() {
  std::shared_ptr<const SolverSnapshot> latest = worker_.latest();
  if (latest->generation == snapshot_->generation) return;
  snapshot_ = std::move(latest);
  if (snapshot_->mesh != mesh_on_gpu_) {
    gpu_mesh_.reset();
    if (snapshot_->mesh) {
      const Bounds bounds = snapshot_->scene->bounds();
      gpu_mesh_ = std::make_unique<gl::GpuMesh>(*snapshot_->mesh, bounds.center(),
                                                snapshot_->scene->materials);
    }
    mesh_on_gpu_ = snapshot_->mesh;
    ++mesh_serial_;
    uploaded_generation_ = 0;
  }
  if (snapshot_->scene != scene_shown_ && snapshot_->scene) {
    // A new scene: look through its camera, as the bake does.
    int width = 1, height = 1;
    glfwGetFramebufferSize(window_, &width, &height);
    const double aspect = static_cast<double>(width) / std::max(height, 1);
    std::size_t camera = 0;
    if (!camera_selector_.empty()) {
      try {
        camera = find_camera(*snapshot_->scene, camera_selector_);
      } catch (const InputError& error) {
        notice_ = error.what();
        std::fprintf(stderr, "radiosity-viewer: %s; showing the first camera\n", error.what());
      }
      camera_selector_.clear();
    }
    scene_shown_ = snapshot_->scene;
    place_camera(initial_view(*snapshot_->scene, aspect, camera));
    sky_on_ = snapshot_->sky.has_value();
    sky_radiosity_ = glm::vec3(snapshot_->sky.value_or(glm::dvec3(1.0)));
    material_edits_.clear();
    for (const Material& material : scene_shown_->materials) {
      material_edits_.emplace_back(glm::vec3(material.base_color), glm::vec3(material.emission));
    }
  }
}

void Viewer::upload_colors() {
  if (!gpu_mesh_) return;
  if (uploaded_generation_ == snapshot_->generation && uploaded_mode_ == mode_) return;
  const std::vector<glm::vec3>* colors = &snapshot_->radiosity_with_ambient;
  std::vector<glm::vec3> scaled;
  switch (mode_) {
    case DisplayMode::RadiosityAmbient:
      break;
    case DisplayMode::Radiosity:
      colors = &snapshot_->radiosity;
      break;
    case DisplayMode::Surface:
      colors = &snapshot_->surface;
      break;
    case DisplayMode::Unshot:
      // The residual on its own scale: the largest unshot value shows white.
      scaled.reserve(snapshot_->unshot.size());
      for (const glm::vec3& u : snapshot_->unshot) {
        scaled.push_back(glm::abs(u) / snapshot_->unshot_scale);
      }
      colors = &scaled;
      break;
  }
  if (colors->size() == gpu_mesh_->vertex_count() ||
      colors->size() == 2 * gpu_mesh_->vertex_count()) {
    gpu_mesh_->set_colors(*colors);
  }
  uploaded_generation_ = snapshot_->generation;
  uploaded_mode_ = mode_;
}

void Viewer::handle_input(double seconds, int framebuffer_height) {
  const ImGuiIO& io = ImGui::GetIO();
  const glm::dvec2 drag(io.MouseDelta.x, io.MouseDelta.y);
  if (!io.WantCaptureMouse && flying_) {
    if (io.MouseDown[0] || io.MouseDown[1]) fly_camera_.look(drag.x, drag.y);
    if (io.MouseWheel != 0.0f) fly_camera_.change_speed(io.MouseWheel);
  } else if (!io.WantCaptureMouse) {
    // Both conventions people know: the glTF sample viewer's (left orbits, right pans, the wheel
    // zooms) and Blender's (middle orbits, Shift+middle pans, Ctrl+middle zooms).
    const bool middle = io.MouseDown[2];
    if (io.MouseDown[0] || (middle && !io.KeyShift && !io.KeyCtrl)) camera_.orbit(drag.x, drag.y);
    if (io.MouseDown[1] || (middle && io.KeyShift)) {
      camera_.pan(drag.x, drag.y, std::max(framebuffer_height, 1));
    }
    if (middle && io.KeyCtrl) camera_.zoom(-0.05 * drag.y);  // dragging up moves in
    if (io.MouseWheel != 0.0f) camera_.zoom(io.MouseWheel);
  }
  if (io.WantCaptureKeyboard) return;
  auto down = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS ? 1.0 : 0.0; };
  const glm::dvec3 motion(down(GLFW_KEY_D) - down(GLFW_KEY_A), down(GLFW_KEY_E) - down(GLFW_KEY_Q),
                          down(GLFW_KEY_W) - down(GLFW_KEY_S));
  if (motion == glm::dvec3(0.0)) return;
  if (flying_) {
    fly_camera_.move(motion, seconds, io.KeyShift);
  } else {
    camera_.fly(motion, seconds);
  }
}

void Viewer::place_camera(const View& view) {
  if (!scene_shown_) return;
  camera_.place(view, scene_shown_->bounds());
  fly_camera_.place(view, scene_shown_->bounds());
}

void Viewer::frame_scene() {
  if (!scene_shown_) return;
  // From the direction the camera in use looks in.
  if (flying_) camera_.place(fly_camera_.view(), scene_shown_->bounds());
  camera_.frame(scene_shown_->bounds());
  if (flying_) fly_camera_.place(camera_.view(), scene_shown_->bounds());
}

void Viewer::set_flying(bool flying) {
  if (flying == flying_ || !scene_shown_) return;
  // Each starts from where the other was looking.
  if (flying) {
    fly_camera_.place(camera_.view(), scene_shown_->bounds());
  } else {
    camera_.place(fly_camera_.view(), scene_shown_->bounds());
  }
  flying_ = flying;
}

void Viewer::key(int key) {
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  switch (key) {
    case GLFW_KEY_F:
      frame_scene();
      break;
    case GLFW_KEY_V:
      set_flying(!flying_);
      break;
    case GLFW_KEY_SPACE:
      snapshot_->state == WorkerState::Running ? worker_.pause() : worker_.run();
      break;
    case GLFW_KEY_N:
      worker_.step(1);
      break;
    case GLFW_KEY_R:
      worker_.reset();
      break;
    case GLFW_KEY_G:
      wireframe_ = !wireframe_;
      break;
    case GLFW_KEY_F1:
      show_help_ = !show_help_;
      break;
    case GLFW_KEY_F12:
      screenshot_requested_ = true;
      break;
    default:
      break;
  }
}

void Viewer::frame(int framebuffer_width, int framebuffer_height, double seconds) {
  frame_started_ = glfwGetTime();
  // A frame that drew the scene again tells what a redraw costs (frame_finished()): with a
  // dense file on a software rasteriser about a hundred milliseconds (a 259k-triangle atrium),
  // while the solver streams a new snapshot for nearly every frame. New colours are then taken
  // at most once every kRedrawSpacing redraws' worth of time, and never while a redraw is spread
  // over frames (draw_scene()), so that most frames only copy the last picture; a change of view
  // or display is still drawn at once.
  if (!part_redraw_ && glfwGetTime() - last_redraw_start_ >= kRedrawSpacing * redraw_seconds_) {
    take_snapshot();
  }
  upload_colors();
  handle_input(seconds, framebuffer_height);
  draw_scene(framebuffer_width, framebuffer_height);
  draw_panels();
}

void Viewer::frame_finished(double seconds) {
  if (rendered_last_frame_) redraw_seconds_ = seconds;
  if (drew_part_) {
    // What the part's elements cost, this frame's other work included (a bound from above).
    redraw_parts_.drawn(part_first_, part_count_, seconds);
    if (part_redraw_) {
      part_redraw_->seconds += seconds;
    } else {
      redraw_seconds_ = part_seconds_done_ + seconds;  // the whole redraw's, for the pacing
    }
  }
}

void Viewer::draw_scene(int width, int height) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  rendered_last_frame_ = false;
  drew_part_ = false;
  if (width == 0 || height == 0) {
    part_redraw_.reset();
    return;
  }
  if (!gpu_mesh_) {
    part_redraw_.reset();
    if (!scene_picture_) {
      // An empty picture, copied to the window as a scene's will be: a software driver compiles
      // the copy at its first use (about 0.1 s), here rather than in the frame of a first scene.
      show_empty_picture(width, height);
    } else {
      clear_to_background();
    }
    return;
  }
  // The scene is drawn again only when something it shows has changed (a snapshot arrives at
  // most 25 times a second); other frames copy the last picture and redraw only the panels,
  // which leaves the solver more of the machine.
  const View view = current_view();
  update_exposure(view, width, height);
  const SceneKey key{snapshot_->generation,
                     mode_,
                     wireframe_,
                     highlight_shooter_,
                     view,
                     display_settings_.exposure,
                     display_settings_.gamma,
                     display_settings_.tone_map,
                     width,
                     height};
  // New colours alone for the picture on screen (and the automatic exposure that follows
  // them): where one redraw would take more than a frame's budget, it is drawn kFrameBudget at
  // a time into a picture of its own while the window shows the last one. Anything else changed
  // (the view, a setting) is drawn at once.
  SceneKey same_picture = key;
  same_picture.generation = shown_key_.generation;
  if (auto_exposure_) same_picture.exposure = shown_key_.exposure;
  const bool new_mesh = picture_mesh_ != mesh_serial_;
  const bool new_colors =
      scene_picture_ && !new_mesh && !(key == shown_key_) && same_picture == shown_key_;
  // A new mesh (a scene opened, a re-mesh) is drawn in parts too, unless it is smaller than a
  // part: what its elements cost is not known before a part is measured (from one file to the
  // next, a hundredfold: a box's walls fill the window, an atrium's far triangles a few pixels).
  // The last picture stays meanwhile.
  if (part_redraw_ && !(part_redraw_->key == key)) part_redraw_.reset();
  if (part_redraw_ || (new_colors && redraw_seconds_ > kFrameBudget) ||
      (new_mesh && gpu_mesh_->opaque_count() > kSmallestPart)) {
    if (!scene_picture_) show_empty_picture(width, height);
    draw_part(key, new_mesh);
  } else if (!(key == shown_key_)) {
    rendered_last_frame_ = true;
    last_redraw_start_ = glfwGetTime();
    render_scene(key);
  }
  scene_picture_->blit_to_window();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
}

namespace {

void fit(std::unique_ptr<gl::Framebuffer>& picture, int width, int height) {
  if (!picture || picture->width() != width || picture->height() != height) {
    picture = std::make_unique<gl::Framebuffer>(width, height);
  }
}

}  // namespace

gl::DisplaySettings Viewer::settings_for_mode() const {
  gl::DisplaySettings settings = display_settings_;
  if (mode_ == DisplayMode::Surface) settings.headlight = 0.6f;
  if (mode_ == DisplayMode::Unshot) settings.exposure = 1.0f;
  return settings;
}

void Viewer::render_scene(const SceneKey& key) {
  fit(scene_picture_, key.width, key.height);
  scene_picture_->bind();
  const double aspect = static_cast<double>(key.width) / key.height;
  display_.draw(*gpu_mesh_, key.view, aspect, settings_for_mode());
  draw_overlays(key.view, aspect);
  ++redraw_counts_.whole;
  shown_key_ = key;
  picture_mesh_ = mesh_serial_;
}

void Viewer::clear_to_background() const {
  glClearColor(display_settings_.background.r, display_settings_.background.g,
               display_settings_.background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void Viewer::show_empty_picture(int width, int height) {
  fit(scene_picture_, width, height);
  scene_picture_->bind();
  clear_to_background();
  scene_picture_->blit_to_window();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  shown_key_ = SceneKey{};
  picture_mesh_ = 0;
}

void Viewer::draw_part(const SceneKey& key, bool new_mesh) {
  // A frame that has spent its budget before its part (on a new mesh's upload) draws none,
  // unless the frame before drew none either: a redraw always moves on. A part's cost is what
  // its whole frame took (frame_finished()), so the parts are cut to the whole budget.
  deferred_part_ = glfwGetTime() - frame_started_ >= kFrameBudget && !deferred_part_;
  if (deferred_part_) return;
  const std::size_t opaque = gpu_mesh_->opaque_count();
  if (!part_redraw_) {
    part_redraw_ = PartRedraw{key};
    last_redraw_start_ = glfwGetTime();
    // The costs measured on the last redraw in parts hold for the same picture in new colours.
    SceneKey picture = key;
    picture.generation = 0;
    picture.exposure = 0.0f;
    // New colours on the mesh take what its last whole redraw cost; a new mesh starts from
    // nothing known, and a part of the smallest size measures it.
    const double per_element =
        new_mesh ? 0.0 : redraw_seconds_ / static_cast<double>(std::max<std::size_t>(1, opaque));
    redraw_parts_.start(opaque, !new_mesh && picture == parts_picture_, per_element);
    parts_picture_ = picture;
  }
  PartRedraw& part = *part_redraw_;
  fit(pending_picture_, key.width, key.height);
  pending_picture_->bind();
  const double aspect = static_cast<double>(key.width) / key.height;
  const gl::DisplaySettings settings = settings_for_mode();
  const std::size_t count = redraw_parts_.next_count(part.next, kFrameBudget, kSmallestPart);
  display_.draw_opaque_part(*gpu_mesh_, key.view, aspect, settings, part.next, count);
  drew_part_ = true;
  ++part.parts;
  part_first_ = part.next;
  part_count_ = count;
  part.next += count;
  if (part.next < opaque) return;
  display_.draw_transmissive_part(*gpu_mesh_, key.view, aspect, settings);
  draw_overlays(key.view, aspect);
  std::swap(pending_picture_, scene_picture_);
  RedrawCounts& counts = redraw_counts_;
  counts.fewest_parts =
      counts.in_parts == 0 ? part.parts : std::min(counts.fewest_parts, part.parts);
  counts.most_parts = std::max(counts.most_parts, part.parts);
  ++counts.in_parts;
  shown_key_ = key;
  picture_mesh_ = mesh_serial_;
  part_seconds_done_ = part.seconds;
  part_redraw_.reset();
}

void Viewer::draw_overlays(const View& view, double aspect) {
  if (wireframe_) display_.draw_wireframe(*gpu_mesh_, view, aspect, {0.0f, 0.0f, 0.0f, 0.35f});
  const std::int64_t shooter = snapshot_->last_shooter;
  if (highlight_shooter_ && shooter >= 0 && snapshot_->state == WorkerState::Running &&
      static_cast<std::size_t>(shooter) < snapshot_->mesh->shooter_count()) {
    // A shooter is a patch's front or back (element_mesh.h): the patch lights up either way.
    const std::uint32_t patch = snapshot_->mesh->shooter_patch(static_cast<std::size_t>(shooter));
    const auto& first_element = snapshot_->mesh->patch_first_element;
    display_.draw_elements(*gpu_mesh_, first_element[patch],
                           first_element[patch + 1] - first_element[patch], view, aspect,
                           {1.0f, 0.1f, 0.9f, 1.0f});
  }
}

void Viewer::update_exposure(const View& view, int width, int height) {
  const bool radiosity = mode_ == DisplayMode::RadiosityAmbient || mode_ == DisplayMode::Radiosity;
  if (!auto_exposure_ || !radiosity || !snapshot_->mesh) {
    display_settings_.exposure = std::exp2(exposure_stops_);
    return;
  }
  // What the automatic value depends on: the colours shown and where they are seen from.
  const SceneKey key{snapshot_->generation, mode_, false, false, view, 0.0f, 0.0f,
                     gl::ToneMap::Clamp,    width, height};
  if (!(key == exposure_key_)) {
    const auto& colors =
        mode_ == DisplayMode::Radiosity ? snapshot_->radiosity : snapshot_->radiosity_with_ambient;
    automatic_exposure_ = auto_exposure(*snapshot_->mesh, colors, view,
                                        static_cast<double>(width) / std::max(height, 1));
    exposure_key_ = key;
  }
  display_settings_.exposure = static_cast<float>(automatic_exposure_ * std::exp2(exposure_stops_));
}

}  // namespace rad::app
