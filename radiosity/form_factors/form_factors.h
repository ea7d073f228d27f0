#pragma once
// The solver's one question about geometry: what fraction of the energy leaving a shooter lands
// on each element? Implementations: the GPU hemicube (renderer/hemicube/hemicube.h) and the exact
// CPU reference (reference_form_factors.h); decorators: the exact near field (near_field.h), the
// factors taken at the receivers (receiver_side.h), the rows pooled per element group
// (grouped_rows.h) and the row cache (form_factor_cache.h). The solver sees only this interface.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace rad {

// A sparse row of form factors F(shooter -> receiver): only receivers that see the shooter. On a
// mesh with element groups (element_mesh.h), which receive as one element, a receiver stands for
// its whole group: a row may name a group's sides one by one or once, on its first side, with the
// group's factor (grouped_rows.h).
struct FormFactorRow {
  std::vector<std::uint32_t> receivers;
  std::vector<double> factors;  // same length as receivers; each in (0, 1], the sum <= 1
  // The part of the shooter's hemisphere hidden behind the backs of surfaces, which take light
  // without passing it on; the rest, 1 - sum() - blocked, sees nothing (the open sky). Sources
  // that cannot tell leave it 0.
  double blocked = 0.0;
  // Light that goes on through surfaces that let it pass (ElementMesh::transmittance): empty
  // where the source saw none on the way, so that a scene without them keeps its rows, and their
  // cost, as they were. Else one per receiver, the colour of its factor: receiver k gets
  // factors[k] x tint[k] of each channel (1 where it was seen directly, the product of the
  // panes' transmittances where through them), and `open` is what of each channel reaches the
  // open sky, directly or through panes.
  std::vector<glm::dvec3> tint;
  glm::dvec3 open{0.0};
  // A patch of several elements lights the receivers beside it unevenly: a wall patch's lowest
  // element gives the floor next to it more than its highest one. For such receivers the row may
  // say how each one's factor splits among the shooter's elements (its sides, in the patch's
  // order): receiver `split_positions[k]` (positions in `receivers`, ascending) gets
  // split_weights[k * split_width + e] of its factor from element e, A_e F(e -> j) over
  // A_P F(P -> j), the weights of one receiver summing to 1. Empty for the others, and where the
  // source cannot tell: those take the patch's mean unshot radiosity (progressive_solver.h).
  std::uint32_t split_width = 0;
  std::vector<std::uint32_t> split_positions;
  std::vector<double> split_weights;

  void clear() {
    receivers.clear();
    factors.clear();
    blocked = 0.0;
    tint.clear();
    open = glm::dvec3(0.0);
    clear_split();
  }
  void clear_split() {
    split_width = 0;
    split_positions.clear();
    split_weights.clear();
  }
  double sum() const {
    double total = 0.0;
    for (double f : factors) total += f;
    return total;
  }
  // Receiver k's factor in each channel.
  glm::dvec3 factor(std::size_t k) const {
    return tint.empty() ? glm::dvec3(factors[k]) : factors[k] * tint[k];
  }
  // What of each channel sees the open sky: neither a surface nor a surface's back. A row may
  // sum a hair above 1 from round-off in a closed scene: no sky there.
  glm::dvec3 open_sky() const {
    return tint.empty() ? glm::dvec3(std::max(0.0, 1.0 - sum() - blocked)) : open;
  }
};

// How exactly a source computes the row of a shooter of a given importance (its unshot power as
// a share of the power emitted in the scene), as a number that grows with exactness (a
// hemicube's resolution). A kept row of at least the precision a shot needs may serve it.
struct RowPrecision {
  // levels[0] by default; levels[k + 1] where the importance is below `below[k]` (the last such
  // k counts). Sources that ignore importance leave it all 0.
  std::array<int, 3> levels{0, 0, 0};
  std::array<double, 2> below{0.0, 0.0};

  // Which of `levels` a shot of this importance gets.
  std::size_t level(double importance) const {
    std::size_t level = 0;
    for (std::size_t k = 0; k < below.size(); ++k) {
      if (importance < below[k]) level = k + 1;
    }
    return level;
  }
  int at(double importance) const { return levels[level(importance)]; }
  bool operator==(const RowPrecision&) const = default;
};

// What a source is, as plain data, fixed for its lifetime: a decorator passes its inner source's
// on unchanged.
struct FormFactorTraits {
  std::string_view name;  // for reports: "hemicube", "reference"
  // How many rows compute_rows() should be given at once to run at full speed.
  std::size_t preferred_batch = 1;
  // The form factor of the finest detail the source resolves (a hemicube's: one pixel at the
  // centre of its top face); 0 for an exact source.
  double pixel_factor = 0.0;
  RowPrecision precision;

  bool operator==(const FormFactorTraits&) const = default;
};

// The interface is rows in, traits out; what a source has done (rows computed, rows reused) is
// counted by the concrete classes, outside it, so decorators have nothing to forward by hand.
class FormFactorSource {
 public:
  virtual ~FormFactorSource() = default;

  // Fills rows[k] with F(shooters[k] -> j) for every element side j that the shooter sees
  // (rows.size() == shooters.size(), best at most traits().preferred_batch). A shooter is a
  // patch's front or a two-sided patch's back, a side an element's front or a two-sided
  // element's back (element_mesh.h numbers both). A GPU source
  // overlaps the rendering of one with the set-up of the next; the answer is the same.
  // `importance` is empty (all 1) or one per shooter: a source may compute the rows of shooters
  // that carry little light less exactly (traits().precision says how exactly).
  void compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                    std::span<const double> importance = {}) {
    do_compute_rows(shooters, rows, importance);
  }
  void compute_row(std::uint32_t shooter, FormFactorRow& row) {
    do_compute_rows(std::span(&shooter, 1), std::span(&row, 1), {});
  }
  virtual FormFactorTraits traits() const = 0;

 private:
  virtual void do_compute_rows(std::span<const std::uint32_t> shooters,
                               std::span<FormFactorRow> rows,
                               std::span<const double> importance) = 0;
};

}  // namespace rad
