#pragma once
// The solver's one question about geometry: what fraction of the energy leaving a shooter lands
// on each element? Implementations: the GPU hemicube (renderer/hemicube.h) and the exact CPU
// reference (radiosity/reference_form_factors.h). The solver sees only this interface.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace rad {

// A sparse row of form factors F(shooter -> receiver): only receivers that see the shooter.
struct FormFactorRow {
  std::vector<std::uint32_t> receivers;
  std::vector<double> factors;  // same length as receivers; each in (0, 1], the sum <= 1
  // The part of the shooter's hemisphere hidden behind the backs of surfaces, which take light
  // without passing it on; the rest, 1 - sum() - blocked, sees nothing (the open sky). Sources
  // that cannot tell leave it 0.
  double blocked = 0.0;

  void clear() {
    receivers.clear();
    factors.clear();
    blocked = 0.0;
  }
  double sum() const {
    double total = 0.0;
    for (double f : factors) total += f;
    return total;
  }
};

class FormFactorSource {
 public:
  virtual ~FormFactorSource() = default;
  // Fills `row` with F(shooter -> j) for every element j that the shooter sees.
  virtual void compute_row(std::uint32_t shooter, FormFactorRow& row) = 0;
  // Several rows at once (rows.size() == shooters.size() <= preferred_batch()). A GPU source
  // overlaps the rendering of one with the set-up of the next; the answer is the same.
  // `importance` is empty (all 1) or one per shooter: its unshot power as a share of the power
  // emitted in the scene. A source may compute the rows of shooters that carry little light less
  // exactly (a coarser hemicube), and says how exactly through row_precision().
  virtual void compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                            std::span<const double> importance) {
    (void)importance;
    for (std::size_t k = 0; k < shooters.size(); ++k) compute_row(shooters[k], rows[k]);
  }
  void compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows) {
    compute_rows(shooters, rows, {});
  }
  // How exactly a row is computed for a shooter of this importance, as a number that grows
  // with exactness (the hemicube's resolution); a kept row of at least the precision a shot
  // needs may serve it. Sources that ignore importance answer 0 for all.
  virtual int row_precision(double importance) const {
    (void)importance;
    return 0;
  }
  // How many rows compute_rows() should be given at once to run at full speed.
  virtual std::size_t preferred_batch() const { return 1; }
  // The form factor of the finest detail the source resolves (a hemicube's: one pixel at the
  // centre of its top face); 0 for an exact source.
  virtual double pixel_factor() const { return 0.0; }
  // How many hemicubes (or reference rows) have been computed so far.
  virtual std::uint64_t rows_computed() const = 0;
  virtual std::string_view name() const = 0;
};

}  // namespace rad
