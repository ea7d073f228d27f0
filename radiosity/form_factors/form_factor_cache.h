#pragma once
// Form factors depend only on geometry, and a progressive solve shoots most elements more than
// once: FormFactorCache keeps the rows it has been given, least recently used first out when
// they pass a memory budget, and answers repeated shooters without asking the source again
// (no hemicube is rendered). Rows are sparse: only the receivers the shooter sees. Each row is
// kept with its precision (the source's traits().precision), and a shot that needs a more exact
// row than the one kept gets a new one: a row computed coarsely for a weak shot never serves a
// later, stronger shot of the same shooter.

#include <cstddef>
#include <cstdint>
#include <list>
#include <vector>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"  // physical_memory_bytes

namespace rad {

class FormFactorCache final : public FormFactorSource {
 public:
  // The source must outlive the cache. `budget_bytes` bounds the rows kept.
  FormFactorCache(FormFactorSource& source, std::size_t shooter_count,
                  std::size_t budget_bytes = kDefaultBudget);

  // Enough for every row of a few thousand elements; small enough that a 100,000-element
  // scene stays well under 300 MB in all.
  static constexpr std::size_t kDefaultBudget = std::size_t(96) << 20;
  // For rows that hold every receiver facing the shooter (the receivers' own factors for every
  // shot, receiver_side.h's weak rows): every patch's row over every element, 12 bytes a
  // receiver, between the default and a quarter of `memory_bytes` (this machine's physical
  // memory unless given), but at least 1 GiB. A dense furnace of 12,288 elements in 3,072
  // patches needs 450 MB, in 12,288 patches 1.8 GB; with less its every shot drew its hemicube
  // and cast its rays again.
  static std::size_t dense_rows_budget(std::size_t patches, std::size_t elements,
                                       std::uint64_t memory_bytes = physical_memory_bytes());

  FormFactorTraits traits() const override { return traits_; }

  // Rows answered from the cache, without asking the source.
  std::uint64_t rows_reused() const { return reused_; }
  std::size_t bytes() const { return bytes_; }
  void clear();

 private:
  // Rows not kept (or kept less exactly than now needed) are asked of the source together, as
  // one batch.
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  static std::size_t row_bytes(const FormFactorRow& row);
  bool lookup(std::uint32_t shooter, int precision, FormFactorRow& row);
  void keep(std::uint32_t shooter, int precision, const FormFactorRow& row);
  void forget(std::uint32_t shooter);
  void evict_until_fits(std::size_t incoming);

  struct Entry {
    FormFactorRow row;
    bool present = false;
    int precision = 0;
    std::list<std::uint32_t>::iterator recency;
  };
  FormFactorSource& source_;
  FormFactorTraits traits_;  // the source's
  std::size_t budget_;
  std::vector<Entry> entries_;
  std::list<std::uint32_t> recency_;  // most recently used at the front
  std::size_t bytes_ = 0;
  std::uint64_t reused_ = 0;
  std::vector<std::uint32_t> missing_;  // scratch for compute_rows
  std::vector<double> missing_importance_;
  std::vector<FormFactorRow> missing_rows_;
};

}  // namespace rad
