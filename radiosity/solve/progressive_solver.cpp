#include "radiosity/solve/progressive_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "radiosity/common/errors.h"

namespace rad {
namespace {

double channel_sum(glm::dvec3 v) {
  return v.x + v.y + v.z;
}
double abs_channel_sum(glm::dvec3 v) {
  return std::abs(v.x) + std::abs(v.y) + std::abs(v.z);
}

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::Running:
      return "running";
    case StopReason::Converged:
      return "converged";
    case StopReason::MaxShots:
      return "shot limit reached";
    case StopReason::TimeLimit:
      return "time limit reached";
    case StopReason::NothingToShoot:
      return "no unshot energy left";
  }
  return "?";
}

ProgressiveSolver::ProgressiveSolver(const ElementMesh& mesh, FormFactorSource& form_factors,
                                     bool overshoot, std::vector<glm::dvec3> direct_irradiance)
    : mesh_(mesh),
      form_factors_(form_factors),
      overshoot_(overshoot),
      direct_irradiance_(std::move(direct_irradiance)) {
  if (mesh.element_patch.size() != mesh.element_count() ||
      mesh.patch_first_element.size() != mesh.patch_count() + 1) {
    throw std::invalid_argument(
        "ProgressiveSolver: the mesh has no patches (mesh_scene makes them; a mesh built by "
        "hand needs use_elements_as_patches)");
  }
  if (!direct_irradiance_.empty() && direct_irradiance_.size() != mesh.side_count()) {
    throw std::invalid_argument("ProgressiveSolver: one direct irradiance per side expected");
  }
  if (mesh.grouped()) {
    group_area_.assign(mesh.group_count(), 0.0);
    for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
      for (std::uint32_t e = mesh.group_first_element[g]; e < mesh.group_first_element[g + 1];
           ++e) {
        group_area_[g] += mesh.area[e];
      }
    }
    const std::size_t slots = mesh.group_slot_count();
    group_arriving_.assign(slots, glm::dvec3(0.0));
    group_touched_.assign(slots, 0);
    group_unshot_power_.assign(slots, glm::dvec3(0.0));
  }
  glm::dvec3 weighted_reflectance{0.0};
  for (std::size_t s = 0; s < mesh.side_count(); ++s) {
    const std::uint32_t e = mesh.side_element(s);
    total_area_ += mesh.area[e];
    weighted_reflectance += mesh.area[e] * mesh.reflectance[e];
  }
  mean_reflectance_ = total_area_ > 0.0 ? weighted_reflectance / total_area_ : glm::dvec3(0.0);
  reset();
  if (!(emitted_power_ > 0.0)) {
    throw InputError(
        "nothing emits light: every element's emission is zero and no light or sky reaches "
        "any surface, so there is nothing to solve; give a material an emissiveFactor, add a "
        "KHR_lights_punctual light or a sky");
  }
}

void ProgressiveSolver::reset() {
  const std::size_t count = mesh_.side_count();
  // The back of a two-sided element emits as its front does (glTF shows the emissive colour on
  // both sides of a double-sided material).
  radiosity_ = mesh_.emission;
  for (std::size_t s = mesh_.element_count(); s < count; ++s) {
    radiosity_.push_back(mesh_.emission[mesh_.side_element(s)]);
  }
  if (!direct_irradiance_.empty()) {
    // The lights' and the sky's first bounce: to the solver, light these sides emit.
    for (std::size_t s = 0; s < count; ++s) {
      radiosity_[s] += mesh_.reflectance[mesh_.side_element(s)] * direct_irradiance_[s];
    }
  }
  unshot_ = radiosity_;
  ledger_ = EnergyLedger{};
  for (std::size_t s = 0; s < count; ++s) {
    ledger_.emitted += mesh_.area[mesh_.side_element(s)] * radiosity_[s];
  }
  const std::size_t shooters = mesh_.shooter_count();
  queue_ = ShooterQueue(shooters);
  patch_touched_.assign(shooters, 0);
  patch_unshot_power_.resize(shooters);
  patch_reflectance_.resize(shooters);
  for (std::uint32_t p = 0; p < shooters; ++p) {
    patch_unshot_power_[p] = patch_unshot_sum(p);
    queue_.set(p, unshot_power(p));
    const std::uint32_t patch = mesh_.shooter_patch(p);
    glm::dvec3 reflected_area{0.0};
    for (std::uint32_t e = mesh_.patch_first_element[patch];
         e < mesh_.patch_first_element[patch + 1]; ++e) {
      reflected_area += mesh_.area[e] * mesh_.reflectance[e];
    }
    patch_reflectance_[p] = reflected_area / mesh_.patch_area[patch];
  }
  emitted_power_ = channel_sum(ledger_.emitted);
  sum_group_unshot(0, static_cast<std::uint32_t>(count));
  shots_ = 0;
  elapsed_seconds_ = 0.0;
  last_shooter_.reset();
}

void ProgressiveSolver::add_direct_irradiance(std::span<const glm::dvec3> change) {
  const std::size_t count = mesh_.side_count();
  if (change.size() != count) {
    throw std::invalid_argument("add_direct_irradiance: one change per element side");
  }
  if (direct_irradiance_.empty()) direct_irradiance_.assign(count, glm::dvec3(0.0));
  for (std::size_t s = 0; s < count; ++s) {
    const std::uint32_t element = mesh_.side_element(s);
    direct_irradiance_[s] += change[s];
    const glm::dvec3 bounce = mesh_.reflectance[element] * change[s];
    radiosity_[s] += bounce;
    unshot_[s] += bounce;
    ledger_.emitted += mesh_.area[element] * bounce;
  }
  for (std::uint32_t shooter = 0; shooter < mesh_.shooter_count(); ++shooter) {
    patch_unshot_power_[shooter] = patch_unshot_sum(shooter);
    queue_.set(shooter, unshot_power(shooter));
  }
  emitted_power_ = channel_sum(ledger_.emitted);
  sum_group_unshot(0, static_cast<std::uint32_t>(count));
}

void ProgressiveSolver::sum_group_unshot(std::uint32_t first, std::uint32_t last) {
  if (!mesh_.grouped()) return;
  std::uint32_t summed = kNoSlot;
  for (std::uint32_t s = first; s < last; ++s) {
    const std::uint32_t slot = mesh_.group_slot(s);
    if (slot == summed) continue;  // a group's sides are one run
    summed = slot;
    const std::uint32_t group = mesh_.element_group[mesh_.side_element(s)];
    glm::dvec3 power{0.0};
    for (std::uint32_t e = mesh_.group_first_element[group];
         e < mesh_.group_first_element[group + 1]; ++e) {
      power += unshot_[mesh_.side_of(e, mesh_.is_back(s))] * mesh_.area[e];
    }
    group_unshot_power_[slot] = power;
  }
}

glm::dvec3 ProgressiveSolver::receiver_unshot(std::uint32_t side) const {
  if (!mesh_.grouped()) return unshot_[side];
  const std::uint32_t group = mesh_.element_group[mesh_.side_element(side)];
  if (mesh_.group_size(group) == 1) return unshot_[side];
  return group_unshot_power_[mesh_.group_slot(side)] / group_area_[group];
}

double ProgressiveSolver::unshot_power(std::size_t shooter) const {
  return abs_channel_sum(patch_unshot_power_[shooter]);
}

glm::dvec3 ProgressiveSolver::patch_unshot_sum(std::uint32_t shooter) const {
  glm::dvec3 sum{0.0};
  const auto [first, last] = mesh_.shooter_sides(shooter);
  for (std::uint32_t s = first; s < last; ++s)
    sum += unshot_[s] * mesh_.area[mesh_.side_element(s)];
  return sum;
}

double ProgressiveSolver::unshot_fraction() const {
  return emitted_power_ > 0.0 ? queue_.total() / emitted_power_ : 0.0;
}

std::size_t ProgressiveSolver::shoot(std::size_t limit) {
  // Take the strongest patches off the queue one by one, then put them back as they were.
  const std::size_t batch =
      std::min(limit, std::max<std::size_t>(1, form_factors_.traits().preferred_batch));
  batch_shooters_.clear();
  while (batch_shooters_.size() < batch && queue_.top_power() > 0.0) {
    const auto shooter = static_cast<std::uint32_t>(queue_.top());
    batch_shooters_.push_back(shooter);
    queue_.set(shooter, 0.0);
  }
  for (std::uint32_t shooter : batch_shooters_) queue_.set(shooter, unshot_power(shooter));
  if (batch_shooters_.empty()) return 0;

  // How much each shot matters to the answer, so that the source may compute weak shots' rows
  // less exactly: the light it carries against all the light there is to spread.
  batch_importance_.clear();
  for (std::uint32_t shooter : batch_shooters_) {
    batch_importance_.push_back(unshot_power(shooter) / emitted_power_);
  }
  batch_rows_.resize(std::max(batch_rows_.size(), batch_shooters_.size()));
  form_factors_.compute_rows(batch_shooters_, std::span(batch_rows_.data(), batch_shooters_.size()),
                             batch_importance_);
  for (std::size_t k = 0; k < batch_shooters_.size(); ++k) {
    apply(batch_shooters_[k], batch_rows_[k]);
  }
  return batch_shooters_.size();
}

template <typename Receive>
glm::dvec3 ProgressiveSolver::apply_split(std::uint32_t first, std::uint32_t last,
                                          glm::dvec3 overshot, double shooter_area,
                                          const FormFactorRow& row, Receive&& receive) {
  // Element e shoots S_e = dB_e + the overshoot. A receiver j the row splits gets
  // A_P F_Pj sum_e w_je S_e (w_je = A_e F_ej / (A_P F_Pj)). The rest of element e's hemisphere,
  // 1 - N_e (N_e = sum_j F_ej over those receivers), is the far receivers, the backs and the
  // open sky in the patch's proportions: the far ones get F_Pj times
  // sum_e A_e S_e (1 - N_e) / (1 - N_P) of power. In a closed scene that keeps each element's row
  // at the patch's sum; in an open one, where most of what a patch beside a model sees is near,
  // an element seeing less of it than the patch does gives the difference mostly to the sky, not
  // to the few far receivers (which came out many times too bright).
  const std::uint32_t width = last - first;
  element_shots_.resize(width);
  element_near_.assign(width, 0.0);
  for (std::uint32_t e = 0; e < width; ++e) element_shots_[e] = unshot_[first + e] + overshot;
  double near_sum = 0.0;
  glm::dvec3 landed{0.0};
  for (std::size_t k = 0; k < row.split_positions.size(); ++k) {
    const std::size_t position = row.split_positions[k];
    const double* weights = row.split_weights.data() + k * width;
    glm::dvec3 shot{0.0};
    for (std::uint32_t e = 0; e < width; ++e) {
      shot += weights[e] * element_shots_[e];
      element_near_[e] += weights[e] * row.factors[position];
    }
    const glm::dvec3 arriving = row.factors[position] * shooter_area * shot;
    near_sum += row.factors[position];
    receive(row.receivers[position], arriving);
    landed += arriving;
  }
  glm::dvec3 far_power{0.0};
  const double rest = 1.0 - near_sum;
  for (std::uint32_t e = 0; e < width; ++e) {
    const double area = mesh_.area[mesh_.side_element(first + e)];
    // element_near_ holds A_P F_Pj w_je / A_P summed, so N_e = that x A_P / A_e.
    const double element_near = element_near_[e] * shooter_area / area;
    const double far_share = rest > 0.0 ? std::max(0.0, 1.0 - element_near) / rest : 1.0;
    far_power += area * element_shots_[e] * far_share;
  }
  std::size_t next = 0;  // into split_positions
  for (std::size_t position = 0; position < row.receivers.size(); ++position) {
    if (next < row.split_positions.size() && row.split_positions[next] == position) {
      ++next;
      continue;
    }
    const glm::dvec3 arriving = row.factors[position] * far_power;
    receive(row.receivers[position], arriving);
    landed += arriving;
  }
  return landed;
}

void ProgressiveSolver::apply(std::uint32_t shooter, const FormFactorRow& row) {
  const auto [first, last] = mesh_.shooter_sides(shooter);
  const double shooter_area = mesh_.patch_area[mesh_.shooter_patch(shooter)];
  // A patch of one element shoots exactly its dB, not dB rounded through its power.
  const glm::dvec3 mean_unshot =
      last - first == 1 ? unshot_[first] : patch_unshot_sum(shooter) / shooter_area;
  glm::dvec3 shot_radiosity = mean_unshot;
  if (overshoot_) {
    // What the others' unshot radiosity would give the shooter if they all shot now. Only a
    // channel with unshot light overshoots: one that overshot before (below zero) shoots its
    // debt back exactly, which clears it. Overshooting there too could cancel the debt against
    // the estimate and shoot nothing, again and again, while the debt stays on the queue.
    // An element group counts as one element: what it has to shoot is its sides' mean, which is
    // also all a row that names the group once (grouped_rows.h) can tell.
    glm::dvec3 incoming{0.0};
    if (row.tint.empty()) {
      for (std::size_t k = 0; k < row.receivers.size(); ++k) {
        incoming += row.factors[k] * receiver_unshot(row.receivers[k]);
      }
    } else {
      // Light comes back through the same panes it went out through.
      for (std::size_t k = 0; k < row.receivers.size(); ++k) {
        incoming += row.factor(k) * receiver_unshot(row.receivers[k]);
      }
    }
    // The overshoot is at most what the channel shoots anyway: a channel left with a rounding
    // residue (a patch whose other channel owes) would otherwise shoot the whole estimate,
    // owe it back at its next shot, and then overshoot again: a two-shot cycle in which the
    // patch's unshot power never falls (seen on a 250k-triangle atrium under a sky).
    const glm::dvec3 estimate = patch_reflectance_[shooter] * incoming;
    for (int c = 0; c < 3; ++c) {
      if (shot_radiosity[c] > 0.0) {
        shot_radiosity[c] += std::clamp(estimate[c], 0.0, shot_radiosity[c]);
      }
    }
  }

  const glm::dvec3 shot_power = shot_radiosity * shooter_area;
  // Each element of the patch shoots its own dB and the overshoot: the mean to the receivers far
  // away, where which element shoots makes no difference, but its own to those the row splits.
  const glm::dvec3 overshot = shot_radiosity - mean_unshot;
  const bool split = row.split_width == last - first && last - first > 1 && row.tint.empty() &&
                     !row.split_positions.empty();
  double row_sum = 0.0;
  auto land = [&](std::uint32_t receiver, const glm::dvec3& arriving_power) {
    const std::uint32_t element = mesh_.side_element(receiver);
    const glm::dvec3 reflected_power = mesh_.reflectance[element] * arriving_power;
    const glm::dvec3 added = reflected_power / mesh_.area[element];
    radiosity_[receiver] += added;
    unshot_[receiver] += added;
    if (mesh_.grouped()) group_unshot_power_[mesh_.group_slot(receiver)] += reflected_power;
    const std::uint32_t patch = mesh_.side_shooter(receiver);
    patch_unshot_power_[patch] += reflected_power;
    if (!patch_touched_[patch]) {
      patch_touched_[patch] = 1;
      touched_patches_.push_back(patch);
    }
    ledger_.received += arriving_power;
    ledger_.reflected += reflected_power;
  };
  // An element group (element_mesh.h) receives as one element: what arrives at any of its
  // sides is pooled, and shared among them by area once the row is through.
  auto receive = [&](std::uint32_t receiver, const glm::dvec3& arriving_power) {
    if (!mesh_.grouped()) return land(receiver, arriving_power);
    const std::uint32_t group = mesh_.element_group[mesh_.side_element(receiver)];
    if (mesh_.group_size(group) == 1) return land(receiver, arriving_power);
    const std::uint32_t slot = mesh_.group_slot(receiver);
    if (!group_touched_[slot]) {
      group_touched_[slot] = 1;
      touched_groups_.push_back(slot);
    }
    group_arriving_[slot] += arriving_power;
  };
  // Light that stops at a surface (not going on through it), for a row through glass.
  glm::dvec3 landed_power{0.0};
  if (split) {
    landed_power = apply_split(first, last, overshot, shooter_area, row, receive);
  } else if (row.tint.empty()) {
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      const double factor = row.factors[k];
      row_sum += factor;
      receive(row.receivers[k], shot_power * factor);
    }
  } else {
    // What a pane passes on, the row has already given to what lies behind it.
    for (std::size_t k = 0; k < row.receivers.size(); ++k) {
      const std::uint32_t receiver = row.receivers[k];
      const glm::dvec3 arriving_power = shot_power * row.factor(k);
      receive(receiver, arriving_power);
      const std::uint32_t element = mesh_.side_element(receiver);
      const glm::dvec3 passed = mesh_.transmissive(element)
                                    ? mesh_.transmittance[element] * arriving_power
                                    : glm::dvec3(0.0);
      ledger_.transmitted += passed;
      landed_power += arriving_power - passed;
    }
  }
  // Each side of a group gets the group's irradiance.
  for (const std::uint32_t slot : touched_groups_) {
    const auto groups = static_cast<std::uint32_t>(mesh_.group_count());
    const bool back = slot >= groups;
    const std::uint32_t group = back ? slot - groups : slot;
    const glm::dvec3 irradiance = group_arriving_[slot] / group_area_[group];
    for (std::uint32_t e = mesh_.group_first_element[group];
         e < mesh_.group_first_element[group + 1]; ++e) {
      land(mesh_.side_of(e, back), mesh_.area[e] * irradiance);
    }
    group_arriving_[slot] = glm::dvec3(0.0);
    group_touched_[slot] = 0;
  }
  touched_groups_.clear();
  // The queue once per patch reached, not once per receiver: a row of a dense scene reaches
  // a hundred thousand elements in a few hundred patches.
  for (std::uint32_t patch : touched_patches_) {
    queue_.set(patch, unshot_power(patch));
    patch_touched_[patch] = 0;
  }
  touched_patches_.clear();
  ledger_.shot += shot_power;
  ledger_.escaped +=
      row.tint.empty() && !split ? shot_power * (1.0 - row_sum) : shot_power - landed_power;

  if (last - first == 1) {
    unshot_[first] -= shot_radiosity;
  } else {
    // Every element shot its own dB: what is left is the overshoot, owed.
    for (std::uint32_t s = first; s < last; ++s) unshot_[s] = -overshot;
  }
  sum_group_unshot(first, last);
  // Summed afresh, so that a patch that shot all it had is exactly zero, not a rounding residue.
  patch_unshot_power_[shooter] = patch_unshot_sum(shooter);
  queue_.set(shooter, unshot_power(shooter));
  ++shots_;
  last_shooter_ = shooter;
}

StopReason ProgressiveSolver::run(const SolverOptions& options,
                                  const std::function<void(const ProgressiveSolver&)>& progress) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start =
      Clock::now() -
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(elapsed_seconds_));
  for (;;) {
    if (unshot_fraction() <= options.stop_unshot) return StopReason::Converged;
    if (options.max_shots > 0 && shots_ >= options.max_shots) return StopReason::MaxShots;
    if (options.time_limit_seconds > 0.0 && elapsed_seconds_ >= options.time_limit_seconds) {
      return StopReason::TimeLimit;
    }
    const std::size_t limit = options.max_shots > 0 ? options.max_shots - shots_
                                                    : std::numeric_limits<std::size_t>::max();
    const std::size_t shot = shoot(limit);
    elapsed_seconds_ = std::chrono::duration<double>(Clock::now() - start).count();
    // A NaN would stop the solve as if converged (no unshot power above zero) and be shown.
    if (!std::isfinite(queue_.total())) {
      throw std::runtime_error(
          "the solve became NaN or infinite at shot " + std::to_string(shots_) +
          " (a form factor or a radiosity that is not a number): this is a bug, please report "
          "it with the scene");
    }
    if (shot == 0) return StopReason::NothingToShoot;
    if (progress) progress(*this);
  }
}

glm::dvec3 ProgressiveSolver::ambient() const {
  if (!(total_area_ > 0.0)) return glm::dvec3(0.0);
  glm::dvec3 unshot_power{0.0};
  for (std::size_t s = 0; s < mesh_.side_count(); ++s) {
    unshot_power += unshot_[s] * mesh_.area[mesh_.side_element(s)];
  }
  const glm::dvec3 interreflection = 1.0 / (1.0 - glm::min(mean_reflectance_, glm::dvec3(0.999)));
  return glm::max(interreflection * unshot_power / total_area_, glm::dvec3(0.0));
}

std::vector<glm::dvec3> ProgressiveSolver::radiosity_with_ambient() const {
  const glm::dvec3 ambient_radiosity = ambient();
  std::vector<glm::dvec3> values(radiosity_.size());
  for (std::size_t s = 0; s < values.size(); ++s) {
    values[s] = radiosity_[s] + mesh_.reflectance[mesh_.side_element(s)] * ambient_radiosity;
  }
  return values;
}

std::vector<std::string> clamp_reflectance(ElementMesh& mesh,
                                           const std::vector<Material>& materials, double limit) {
  std::set<std::uint32_t> clamped_materials;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    glm::dvec3& rho = mesh.reflectance[e];
    if (rho.x >= 1.0 || rho.y >= 1.0 || rho.z >= 1.0) {
      rho = glm::min(rho, glm::dvec3(limit));
      clamped_materials.insert(mesh.element_material[e]);
    }
  }
  std::vector<std::string> warnings;
  for (std::uint32_t m : clamped_materials) {
    const std::string name = m < materials.size() && !materials[m].name.empty()
                                 ? "'" + materials[m].name + "'"
                                 : "#" + std::to_string(m);
    char limit_text[32];
    std::snprintf(limit_text, sizeof limit_text, "%g", limit);
    warnings.push_back("material " + name +
                       " reflects 100% or more of the light it receives, "
                       "which cannot converge; its reflectance is clamped to " +
                       limit_text +
                       " (lower its baseColorFactor below 1 to choose the value yourself)");
  }
  return warnings;
}

}  // namespace rad
