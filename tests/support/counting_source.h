#pragma once
// A FormFactorSource for tests, written one row at a time, that counts the rows it was asked
// for (what a decorator in front of it let through).

#include <cstdint>
#include <span>
#include <string_view>

#include "radiosity/form_factors/form_factors.h"

namespace rad::test {

class CountingSource : public FormFactorSource {
 public:
  explicit CountingSource(std::string_view name) { traits_.name = name; }
  FormFactorTraits traits() const override { return traits_; }
  std::uint64_t rows_computed() const { return rows_; }

 protected:
  // `row` arrives cleared; `importance` is 1 where the caller gave none.
  virtual void fill_row(std::uint32_t shooter, double importance, FormFactorRow& row) = 0;
  FormFactorTraits traits_;

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override {
    for (std::size_t k = 0; k < shooters.size(); ++k) {
      rows[k].clear();
      fill_row(shooters[k], importance.empty() ? 1.0 : importance[k], rows[k]);
      ++rows_;
    }
  }
  std::uint64_t rows_ = 0;
};

}  // namespace rad::test
