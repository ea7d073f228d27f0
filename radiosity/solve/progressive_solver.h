#pragma once
// Progressive refinement radiosity (Cohen, Chen, Wallace & Greenberg 1988), in RGB.
//
// Every element side keeps its accumulated radiosity B and its unshot radiosity dB: an element
// has one side, its front, or two where its material is double-sided (element_mesh.h numbers the
// sides, and the shooters: a patch's front, and its back where it has one). Patches shoot and
// elements receive (a single-level mesh has one element per patch). Each shot
// takes the patch i with the most unshot power (the sum of dB x area over its elements), asks
// the form-factor source for its row F(i -> j) to the elements j, and hands every receiver
//     dB_j += rho_j * S_i * F_ij * A_i / A_j,   B_j += the same,
// where S_i is the radiosity shot: the patch's mean dB, plus with overshooting an estimate of the
// unshot radiosity still to arrive at i (Feda & Purgathofer 1992), rho_i * sum_j F_ij dB_j, read
// off the same row, in the channels where dB is positive. Each of the patch's elements shoots
// its own dB plus the overshoot, and is left owing the overshoot (below zero), so later shots
// correct it; at convergence B solves B = E + rho F B either way. Far receivers cannot tell
// which element shot what, and get the mean; a receiver beside the patch can, and where the row
// splits its factor among the elements (form_factors.h: the near field does for patches of a
// few elements) it gets each element's own light, the far ones then what the elements' rows
// leave them.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/solve/shooter_queue.h"

namespace rad {

struct SolverOptions {
  double stop_unshot = 1e-3;        // stop when unshot power <= this fraction of the emitted power
  std::uint64_t max_shots = 0;      // 0: no limit
  double time_limit_seconds = 0.0;  // 0: no limit
  bool overshoot = true;
};

enum class StopReason { Running, Converged, MaxShots, TimeLimit, NothingToShoot };
const char* to_string(StopReason reason);

// Power bookkeeping in double, per channel (power = radiosity x area). Invariants, up to
// rounding: shot = received - transmitted + escaped, and emitted + reflected = shot + unshot.
struct EnergyLedger {
  glm::dvec3 emitted{0.0};  // emission, plus the first bounce of the lights and the sky
  glm::dvec3 shot{0.0};
  glm::dvec3 received{0.0};   // reaching receivers, before their reflectance
  glm::dvec3 escaped{0.0};    // leaving the scene (hemicube pixels that see nothing)
  glm::dvec3 reflected{0.0};  // received x reflectance: what was added to B and dB
  // Received by surfaces that let light through (glass), x their transmittance: what went on
  // through them to be received again behind, or to escape.
  glm::dvec3 transmitted{0.0};
};

class ProgressiveSolver {
 public:
  // `direct_irradiance` (empty, or one per side) is the light each side receives from
  // outside the mesh, lights and sky (radiosity/solve/lights.h): its first bounce rho H starts out
  // as radiosity and unshot radiosity next to the emission, and counts as emitted power. Throws
  // InputError when nothing emits and nothing is lit. The mesh (with its patches) and the source
  // must outlive it; the source's rows are per patch.
  ProgressiveSolver(const ElementMesh& mesh, FormFactorSource& form_factors, bool overshoot,
                    std::vector<glm::dvec3> direct_irradiance = {});

  // Shoots from the patches with the most unshot power: as many as the form-factor source
  // renders at once (its preferred batch), at most `limit`, in order of power. Returns how many
  // shot; 0 when no element has unshot power left. Each shot is applied as if alone, so a batch
  // changes only which elements are chosen, never the energy balance. The source is told each
  // shooter's importance (form_factors.h): its unshot power over the power emitted.
  std::size_t shoot(std::size_t limit = SIZE_MAX);

  // Shoots until a stop rule holds. `progress` (may be empty) is called after every shot. Throws
  // std::runtime_error if the unshot power stops being finite (a row held a NaN), rather than
  // stop as converged on a picture that is wrong.
  StopReason run(const SolverOptions& options,
                 const std::function<void(const ProgressiveSolver&)>& progress = {});

  // Back to the start: B = dB = E + rho H, with the mesh's reflectance as it is now.
  void reset();

  // More light from outside the mesh (one per element; negative where an estimate of it was too
  // high): H grows by `change`, and B and dB by its first bounce rho x change, counted as
  // emitted. The equations being linear, the shots made so far stay valid, and the solution
  // converges to the one with the new H, as if that had been there from the start.
  void add_direct_irradiance(std::span<const glm::dvec3> change);

  const ElementMesh& mesh() const { return mesh_; }
  std::uint64_t shots() const { return shots_; }
  // The shooter (a patch's front or back, element_mesh.h) that shot last.
  std::optional<std::uint32_t> last_shooter() const { return last_shooter_; }
  double unshot_fraction() const;
  double elapsed_seconds() const { return elapsed_seconds_; }
  // Per side: the elements' fronts, then the backs of the two-sided ones.
  const std::vector<glm::dvec3>& radiosity() const { return radiosity_; }
  const std::vector<glm::dvec3>& unshot() const { return unshot_; }
  const std::vector<glm::dvec3>& direct_irradiance() const { return direct_irradiance_; }
  const EnergyLedger& ledger() const { return ledger_; }
  const FormFactorSource& form_factors() const { return form_factors_; }

  // Cohen et al.'s ambient term: the unshot power spread evenly, reflected by the average
  // reflectance 1 / (1 - rho_avg) times. Displayed as B + rho * ambient; never negative.
  glm::dvec3 ambient() const;
  std::vector<glm::dvec3> radiosity_with_ambient() const;

 private:
  double unshot_power(std::size_t shooter) const;
  void apply(std::uint32_t shooter, const FormFactorRow& row);
  glm::dvec3 patch_unshot_sum(std::uint32_t shooter) const;
  // Sums group_unshot_power_ afresh for the groups of the sides [first, last), each whole.
  void sum_group_unshot(std::uint32_t first, std::uint32_t last);
  static constexpr std::uint32_t kNoSlot = 0xffffffffu;
  // The unshot radiosity a receiver stands for: its own, or its element group's mean.
  glm::dvec3 receiver_unshot(std::uint32_t side) const;
  // Hands the receivers of a row that splits its near receivers' factors among the shooter's
  // sides [first, last) their light, each side shooting its own dB plus `overshot`; returns all
  // that arrived.
  template <typename Receive>
  glm::dvec3 apply_split(std::uint32_t first, std::uint32_t last, glm::dvec3 overshot,
                         double shooter_area, const FormFactorRow& row, Receive&& receive);

  const ElementMesh& mesh_;
  FormFactorSource& form_factors_;
  bool overshoot_;
  std::vector<glm::dvec3> direct_irradiance_;  // empty: none
  std::vector<glm::dvec3> radiosity_;
  std::vector<glm::dvec3> unshot_;
  std::vector<glm::dvec3> patch_unshot_power_;  // per shooter: sum of dB x area of its sides
  // Scratch of apply(): the patches a row reached, each once (patch_touched_ is 1 for those).
  std::vector<std::uint32_t> touched_patches_;
  std::vector<std::uint8_t> patch_touched_;
  // Element groups' areas, and scratch of apply(): per group slot (ElementMesh::group_slot), what
  // the row brought it, and the slots it brought any (group_touched_ is 1 for those). Empty when
  // the mesh has no groups.
  std::vector<double> group_area_;
  std::vector<glm::dvec3> group_arriving_;
  std::vector<std::uint32_t> touched_groups_;
  std::vector<std::uint8_t> group_touched_;
  // Per group slot, its sides' unshot power (dB x area summed), for the overshoot's estimate.
  std::vector<glm::dvec3> group_unshot_power_;
  // Per patch, the area-weighted mean of its elements' reflectance, as reset() found it (a
  // material edit changes the mesh's reflectance and then resets).
  std::vector<glm::dvec3> patch_reflectance_;
  ShooterQueue queue_;  // of shooters
  EnergyLedger ledger_;
  double emitted_power_ = 0.0;  // all channels together, for the unshot fraction
  glm::dvec3 mean_reflectance_{0.0};
  double total_area_ = 0.0;
  std::uint64_t shots_ = 0;
  double elapsed_seconds_ = 0.0;
  std::optional<std::uint32_t> last_shooter_;
  std::vector<std::uint32_t> batch_shooters_;
  std::vector<double> batch_importance_;  // per batch shooter: its unshot power / emitted
  std::vector<FormFactorRow> batch_rows_;
  // Scratch of apply_split(): per side of the shooter, what it shoots and its near factors' sum.
  std::vector<glm::dvec3> element_shots_;
  std::vector<double> element_near_;
};

// Reflectance of 1 or more can never converge in a closed scene (energy would grow without
// bound), and glTF's default white is exactly 1. Such channels are clamped to `limit`; the
// returned warnings name each material that was changed.
std::vector<std::string> clamp_reflectance(ElementMesh& mesh,
                                           const std::vector<Material>& materials,
                                           double limit = 0.99);

}  // namespace rad
