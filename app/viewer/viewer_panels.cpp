// The viewer's panels: statistics and the convergence plot, the solver's, display, camera,
// lighting and scene settings, and the help. Each edit goes to the worker as a command.
#include <algorithm>
#include <cmath>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "app/viewer/viewer.h"
#include "radiosity/common/errors.h"
#include "radiosity/output/gltf_export.h"

namespace rad::app {
namespace {

const char* const kModeNames[] = {"Radiosity + ambient", "Radiosity", "Unshot (residual)",
                                  "Emission + reflectance"};
const char* const kToneMapNames[] = {"None (clamp)", "Reinhard", "ACES"};

// Resamples (x, y) pairs to `count` evenly spaced x for ImGui's plot, which has no x axis.
std::vector<float> resample(const std::vector<double>& x, const std::vector<double>& y, int count) {
  std::vector<float> values;
  if (x.size() < 2) return values;
  values.reserve(count);
  std::size_t k = 0;
  for (int i = 0; i < count; ++i) {
    const double at = x.front() + (x.back() - x.front()) * i / (count - 1);
    while (k + 2 < x.size() && x[k + 1] < at) ++k;
    const double span = x[k + 1] - x[k];
    const double t = span > 0 ? std::clamp((at - x[k]) / span, 0.0, 1.0) : 0.0;
    values.push_back(static_cast<float>(y[k] + t * (y[k + 1] - y[k])));
  }
  return values;
}

}  // namespace

void Viewer::draw_panels() {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::Begin("Radiosity", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushItemWidth(200.0f * ImGui::GetIO().FontGlobalScale);
  draw_stats_panel();
  if (ImGui::CollapsingHeader("Solver", ImGuiTreeNodeFlags_DefaultOpen)) draw_solver_panel();
  if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) draw_display_panel();
  if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) draw_camera_panel();
  if (ImGui::CollapsingHeader("Lighting", ImGuiTreeNodeFlags_DefaultOpen)) draw_lighting_panel();
  if (ImGui::CollapsingHeader("Scene")) draw_scene_panel();
  if (ImGui::Button("Help (F1)")) show_help_ = !show_help_;
  ImGui::PopItemWidth();
  ImGui::End();
  if (show_help_) draw_help_panel();
}

void Viewer::draw_stats_panel() {
  const SolverSnapshot& s = *snapshot_;
  ImGui::Text("%s", to_string(s.state));
  if (!s.phase.empty()) {
    // A load or rebuild under way: which piece of it, and how far the whole has got.
    ImGui::SameLine();
    ImGui::ProgressBar(static_cast<float>(s.phase_fraction), ImVec2(-1.0f, 0.0f), s.phase.c_str());
  } else if (s.mesh) {
    ImGui::SameLine();
    ImGui::Text("  %zu elements in %zu patches, %zu vertices", s.mesh->element_count(),
                s.mesh->patch_count(), s.mesh->vertex_count());
    if (s.mesh->grouped()) ImGui::Text("%zu element groups", s.mesh->group_count());
  }
  ImGui::Text("shots %llu   new hemicubes %llu (%.0f/s), %llu in all",
              static_cast<unsigned long long>(s.shots),
              static_cast<unsigned long long>(s.new_hemicubes), s.hemicubes_per_second,
              static_cast<unsigned long long>(s.hemicubes));
  if (s.sky_passes_total > 0) {
    // The first picture came from a coarser sky; the rest of its passes run between shots.
    const std::string label = "sky " + std::to_string(s.sky_passes_done) + " of " +
                              std::to_string(s.sky_passes_total) + " directions";
    ImGui::ProgressBar(static_cast<float>(s.sky_passes_done) / s.sky_passes_total,
                       ImVec2(-1.0f, 0.0f), label.c_str());
  }
  ImGui::Text("unshot fraction %.3e   elapsed %.2f s", s.unshot_fraction, s.seconds);
  ImGui::Text("emitted power %.4g (RGB summed)",
              s.emitted_power.x + s.emitted_power.y + s.emitted_power.z);
  std::vector<double> x, y;
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    x.push_back(plot_against_seconds_ ? s.history_seconds[k] : double(s.history[k].first));
    y.push_back(std::log10(std::max(s.history[k].second, 1e-12)));
  }
  const std::vector<float> curve = resample(x, y, 200);
  if (!curve.empty()) {
    const float low =
        std::min(*std::min_element(curve.begin(), curve.end()),
                 static_cast<float>(std::log10(std::max(settings_.stop_unshot, 1e-12))));
    ImGui::PlotLines("##unshot", curve.data(), static_cast<int>(curve.size()), 0,
                     "log10 unshot fraction", low, 0.0f, ImVec2(0, 80));
    ImGui::Checkbox("against seconds (else shots)", &plot_against_seconds_);
  }
  // The line is always there, so the panel does not jump when a message comes or goes; a long
  // message wraps at the panel's usual width instead of stretching it across the window.
  const std::string& message = notice_.empty() ? s.message : notice_;
  ImGui::PushTextWrapPos(0.0f);  // the edge of the panel, as wide as its widgets
  ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.3f, 1.0f), "%s", message.empty() ? " " : message.c_str());
  ImGui::PopTextWrapPos();
}

void Viewer::draw_solver_panel() {
  const WorkerState state = snapshot_->state;
  if (state == WorkerState::Running) {
    if (ImGui::Button("Pause")) worker_.pause();
  } else if (ImGui::Button("Run")) {
    worker_.run();
  }
  ImGui::SameLine();
  if (ImGui::Button("Step")) worker_.step(1);
  ImGui::SameLine();
  if (ImGui::Button("Step 100")) worker_.step(100);
  ImGui::SameLine();
  if (ImGui::Button("Reset")) worker_.reset();

  bool changed = false;
  float max_edge = static_cast<float>(settings_.max_edge);
  if (ImGui::InputFloat("max edge (0: default)", &max_edge, 0.0f, 0.0f, "%.4g",
                        ImGuiInputTextFlags_EnterReturnsTrue)) {
    settings_.max_edge = std::max(0.0f, max_edge);  // 0: the scene's default
    changed = true;
  }
  float patch_edge = static_cast<float>(settings_.patch_max_edge);
  if (ImGui::InputFloat("patch edge (-1: 2x max edge, 0: none)", &patch_edge, 0.0f, 0.0f, "%.4g",
                        ImGuiInputTextFlags_EnterReturnsTrue)) {
    settings_.patch_max_edge = patch_edge < 0.0f ? -1.0 : patch_edge;
    changed = true;
  }
  changed |= ImGui::Checkbox("gather small triangles into patches", &settings_.gather_patches);
  changed |= ImGui::Checkbox("and into elements", &settings_.group_elements);
  int exponent = static_cast<int>(std::lround(std::log2(settings_.hemicube)));
  if (ImGui::SliderInt("hemicube", &exponent, 4, 10, "")) {
    settings_.hemicube = 1 << exponent;
    changed = true;
  }
  ImGui::SameLine();
  ImGui::Text("N = %d", settings_.hemicube);
  changed |= ImGui::Checkbox("overshooting", &settings_.overshoot);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("rotate hemicube", &settings_.rotate_hemicube);
  changed |= ImGui::Checkbox("every shot at the receivers", &settings_.receivers_every_shot);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("coarser weak shots", &settings_.adaptive_resolution);
  float stop = static_cast<float>(std::log10(std::max(settings_.stop_unshot, 1e-9)));
  if (ImGui::SliderFloat("stop at unshot", &stop, -6.0f, -1.0f, "1e%.1f")) {
    settings_.stop_unshot = std::pow(10.0, stop);
    changed = true;
  }
  if (changed) worker_.apply(settings_);
}

void Viewer::draw_display_panel() {
  int mode = static_cast<int>(mode_);
  if (ImGui::Combo("view", &mode, kModeNames, IM_ARRAYSIZE(kModeNames))) {
    mode_ = static_cast<DisplayMode>(mode);
  }
  ImGui::Checkbox("element wireframe (G)", &wireframe_);
  ImGui::SameLine();
  ImGui::Checkbox("shooter", &highlight_shooter_);
  if (ImGui::Checkbox("auto exposure", &auto_exposure_)) {
    // Switching keeps the picture as it is: the fixed exposure starts at the automatic one.
    exposure_stops_ = auto_exposure_ ? 0.0f : std::log2(display_settings_.exposure);
  }
  ImGui::SameLine();
  ImGui::Text("x %.4g", display_settings_.exposure);
  ImGui::SliderFloat(auto_exposure_ ? "compensation (stops)" : "exposure (stops)", &exposure_stops_,
                     auto_exposure_ ? -8.0f : -30.0f, auto_exposure_ ? 8.0f : 30.0f, "%.1f");
  int tone_map = static_cast<int>(display_settings_.tone_map);
  if (ImGui::Combo("tone map", &tone_map, kToneMapNames, IM_ARRAYSIZE(kToneMapNames))) {
    display_settings_.tone_map = static_cast<gl::ToneMap>(tone_map);
  }
  bool srgb = display_settings_.gamma == 0.0f;
  if (ImGui::Checkbox("sRGB", &srgb)) display_settings_.gamma = srgb ? 0.0f : 2.2f;
  if (!srgb) {
    ImGui::SameLine();
    ImGui::SliderFloat("gamma", &display_settings_.gamma, 1.0f, 3.0f, "%.2f");
  }
}

void Viewer::draw_camera_panel() {
  int flying = flying_ ? 1 : 0;
  bool changed = ImGui::RadioButton("orbit", &flying, 0);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("fly (V)", &flying, 1);
  if (changed) set_flying(flying == 1);
  if (flying_) {
    ImGui::SameLine();
    ImGui::Text("  %.3g units/s (wheel)", fly_camera_.speed());
  }
}

void Viewer::draw_scene_panel() {
  ImGui::InputText("##path", open_path_, sizeof open_path_);
  ImGui::SameLine();
  if (ImGui::Button("Open") && open_path_[0] != '\0') open(open_path_);
  for (const std::string& recent : recent_) {
    if (ImGui::Selectable(recent.c_str())) open(recent);
  }
  ImGui::TextDisabled("or drop a .gltf / .glb on the window");
  const SolverSnapshot& s = *snapshot_;
  if (!s.scene) return;
  if (ImGui::Button("Frame scene (F)")) frame_scene();
  for (std::size_t c = 0; c < s.scene->cameras.size(); ++c) {
    ImGui::SameLine();
    const std::string label =
        s.scene->cameras[c].name.empty() ? "camera " + std::to_string(c) : s.scene->cameras[c].name;
    if (ImGui::Button(label.c_str())) {
      place_camera(camera_view(*s.scene, s.scene->cameras[c]));
    }
  }
  ImGui::InputText("##png", screenshot_input_, sizeof screenshot_input_);
  ImGui::SameLine();
  if (ImGui::Button("Save PNG (F12)")) {
    screenshot_path_ = screenshot_input_;
    screenshot_requested_ = true;
  }
  ImGui::InputText("##gltf", export_input_, sizeof export_input_);
  ImGui::SameLine();
  if (ImGui::Button("Export glTF") && s.mesh) {
    try {
      write_baked_gltf(export_input_, *s.scene, *s.mesh, s.radiosity_with_ambient,
                       display_settings_.exposure);
      notice_ = std::string("wrote ") + export_input_;
    } catch (const InputError& error) {
      notice_ = error.what();
    }
  }
  ImGui::Separator();
  ImGui::Text("Materials (edits re-solve from cached form factors)");
  for (std::size_t m = 0; m < s.scene->materials.size(); ++m) {
    const Material& material = s.scene->materials[m];
    ImGui::PushID(static_cast<int>(m));
    if (ImGui::TreeNode(material.name.empty() ? "(unnamed)" : material.name.c_str())) {
      auto& edits = material_edits_;
      bool edited = ImGui::ColorEdit3("reflectance", &edits[m].first.x);
      edited |= ImGui::InputFloat3("emission", &edits[m].second.x);
      if (edited) {
        worker_.set_material(static_cast<std::uint32_t>(m), glm::dvec3(edits[m].first),
                             glm::dvec3(edits[m].second));
      }
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
}

void Viewer::draw_lighting_panel() {
  const SolverSnapshot& s = *snapshot_;
  if (s.scene) {
    ImGui::Text("%zu KHR_lights_punctual light(s) in the file", s.scene->lights.size());
  }
  // Either edit re-solves (through the worker's queue) from the cached form factors.
  bool changed = ImGui::Checkbox("uniform sky", &sky_on_);
  ImGui::SameLine();
  changed |= ImGui::ColorEdit3("radiosity", &sky_radiosity_.x,
                               ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
  if (changed) {
    sky_radiosity_ = glm::max(sky_radiosity_, glm::vec3(0.0f));
    worker_.set_sky(sky_on_ ? std::optional(glm::dvec3(sky_radiosity_)) : std::nullopt);
  }
}

void Viewer::draw_help_panel() {
  ImGui::SetNextWindowPos(ImVec2(390, 10), ImGuiCond_FirstUseEver);
  ImGui::Begin("Help", &show_help_, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("Orbit camera:");
  ImGui::Text("Left or middle drag      orbit");
  ImGui::Text("Right or Shift+mid drag  pan");
  ImGui::Text("Wheel, Ctrl+mid drag     zoom");
  ImGui::Text("W A S D, Q E             move forward/left/back/right, down/up");
  ImGui::Text("Fly camera:");
  ImGui::Text("Left or right drag       look around");
  ImGui::Text("W A S D, Q E             fly forward/left/back/right, down/up");
  ImGui::Text("Shift                    fly 4x faster");
  ImGui::Text("Wheel                    fly faster or slower");
  ImGui::Text("V                        orbit or fly camera");
  ImGui::Text("F                        frame the scene");
  ImGui::Text("Space                    run / pause");
  ImGui::Text("N                        one shot");
  ImGui::Text("R                        reset the solution");
  ImGui::Text("G                        element wireframe");
  ImGui::Text("F12                      save a PNG screenshot");
  ImGui::Text("F1                       this help");
  ImGui::Text("Drop a .gltf or .glb file on the window to open it.");
  ImGui::End();
}

}  // namespace rad::app
