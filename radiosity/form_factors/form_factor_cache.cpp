#include "radiosity/form_factors/form_factor_cache.h"

#include <algorithm>
#include <utility>

namespace rad {

std::size_t FormFactorCache::dense_rows_budget(std::size_t patches, std::size_t elements,
                                               std::uint64_t memory_bytes) {
  const double most = std::max(double(std::uint64_t(1) << 30), double(memory_bytes / 4));
  const double wanted =
      double(patches) * double(elements) * double(sizeof(std::uint32_t) + sizeof(double));
  return std::max(kDefaultBudget, std::size_t(std::min(wanted, most)));
}

FormFactorCache::FormFactorCache(FormFactorSource& source, std::size_t shooter_count,
                                 std::size_t budget_bytes)
    : source_(source), traits_(source.traits()), budget_(budget_bytes), entries_(shooter_count) {}

std::size_t FormFactorCache::row_bytes(const FormFactorRow& row) {
  return row.receivers.capacity() * sizeof(std::uint32_t) +
         row.factors.capacity() * sizeof(double) + row.tint.capacity() * sizeof(glm::dvec3) +
         row.split_positions.capacity() * sizeof(std::uint32_t) +
         row.split_weights.capacity() * sizeof(double) + sizeof(Entry);
}

bool FormFactorCache::lookup(std::uint32_t shooter, int precision, FormFactorRow& row) {
  Entry& entry = entries_[shooter];
  if (!entry.present || entry.precision < precision) return false;
  recency_.splice(recency_.begin(), recency_, entry.recency);
  row.receivers.assign(entry.row.receivers.begin(), entry.row.receivers.end());
  row.factors.assign(entry.row.factors.begin(), entry.row.factors.end());
  row.blocked = entry.row.blocked;
  row.tint.assign(entry.row.tint.begin(), entry.row.tint.end());
  row.open = entry.row.open;
  row.split_width = entry.row.split_width;
  row.split_positions.assign(entry.row.split_positions.begin(), entry.row.split_positions.end());
  row.split_weights.assign(entry.row.split_weights.begin(), entry.row.split_weights.end());
  ++reused_;
  return true;
}

void FormFactorCache::keep(std::uint32_t shooter, int precision, const FormFactorRow& row) {
  forget(shooter);  // a less exact row kept before
  FormFactorRow kept;
  kept.receivers.assign(row.receivers.begin(), row.receivers.end());
  kept.factors.assign(row.factors.begin(), row.factors.end());
  kept.blocked = row.blocked;
  kept.tint.assign(row.tint.begin(), row.tint.end());
  kept.open = row.open;
  kept.split_width = row.split_width;
  kept.split_positions.assign(row.split_positions.begin(), row.split_positions.end());
  kept.split_weights.assign(row.split_weights.begin(), row.split_weights.end());
  const std::size_t size = row_bytes(kept);
  if (size > budget_) return;  // a row larger than the whole budget is not kept
  evict_until_fits(size);
  Entry& entry = entries_[shooter];
  entry.row = std::move(kept);
  entry.present = true;
  entry.precision = precision;
  recency_.push_front(shooter);
  entry.recency = recency_.begin();
  bytes_ += size;
}

void FormFactorCache::do_compute_rows(std::span<const std::uint32_t> shooters,
                                      std::span<FormFactorRow> rows,
                                      std::span<const double> importance) {
  missing_.clear();
  missing_importance_.clear();
  for (std::size_t k = 0; k < shooters.size(); ++k) {
    const double share = importance.empty() ? 1.0 : importance[k];
    if (!lookup(shooters[k], traits_.precision.at(share), rows[k])) {
      missing_.push_back(static_cast<std::uint32_t>(k));
      missing_importance_.push_back(share);
    }
  }
  if (missing_.empty()) return;
  std::vector<std::uint32_t> missing_shooters;
  for (std::uint32_t k : missing_) missing_shooters.push_back(shooters[k]);
  missing_rows_.resize(std::max(missing_rows_.size(), missing_.size()));
  // No importance stays none: a source may tell a shot from a row asked for outside one
  // (receiver_side.h).
  source_.compute_rows(missing_shooters, std::span(missing_rows_.data(), missing_.size()),
                       importance.empty() ? std::span<const double>{}
                                          : std::span<const double>(missing_importance_));
  for (std::size_t m = 0; m < missing_.size(); ++m) {
    std::swap(rows[missing_[m]], missing_rows_[m]);
    keep(missing_shooters[m], traits_.precision.at(missing_importance_[m]), rows[missing_[m]]);
  }
}

void FormFactorCache::forget(std::uint32_t shooter) {
  Entry& entry = entries_[shooter];
  if (!entry.present) return;
  bytes_ -= row_bytes(entry.row);
  recency_.erase(entry.recency);
  entry.row = FormFactorRow{};
  entry.present = false;
}

void FormFactorCache::evict_until_fits(std::size_t incoming) {
  while (!recency_.empty() && bytes_ + incoming > budget_) {
    Entry& oldest = entries_[recency_.back()];
    bytes_ -= row_bytes(oldest.row);
    oldest.row = FormFactorRow{};
    oldest.present = false;
    recency_.pop_back();
  }
}

void FormFactorCache::clear() {
  for (std::uint32_t shooter : recency_) {
    entries_[shooter].row = FormFactorRow{};
    entries_[shooter].present = false;
  }
  recency_.clear();
  bytes_ = 0;
}

}  // namespace rad
