#include "radiosity/form_factors/grouped_rows.h"

#include <utility>

namespace rad {
namespace {

// `to` becomes a copy of `from` in a buffer of its size (an assignment would keep to's larger one).
template <typename T>
void exact_copy(const std::vector<T>& from, std::vector<T>& to) {
  std::vector<T>(from.begin(), from.end()).swap(to);
}

}  // namespace

GroupedRows::GroupedRows(const ElementMesh& mesh, FormFactorSource& inner)
    : mesh_(mesh), inner_(inner), traits_(inner.traits()) {
  if (mesh.grouped()) {
    position_.assign(mesh.group_slot_count(), kNone);
    one_by_one_.assign(mesh.group_slot_count(), 0);
  }
}

void GroupedRows::do_compute_rows(std::span<const std::uint32_t> shooters,
                                  std::span<FormFactorRow> rows,
                                  std::span<const double> importance) {
  inner_.compute_rows(shooters, rows, importance);
  for (FormFactorRow& row : rows) pool(row);
}

void GroupedRows::pool(FormFactorRow& row) {
  if (!mesh_.grouped() || row.receivers.empty()) return;
  const bool tinted = !row.tint.empty();
  for (const std::uint32_t position : row.split_positions) {
    const std::uint32_t slot = mesh_.group_slot(row.receivers[position]);
    if (!one_by_one_[slot]) touched_.push_back(slot);
    one_by_one_[slot] = 1;
  }
  pooled_.clear();
  pooled_.split_width = row.split_width;
  tinted_.clear();
  merged_.clear();
  // Row entry k as a new entry of the pooled row, naming `receiver`.
  auto add = [&](std::uint32_t receiver, std::size_t k) {
    pooled_.receivers.push_back(receiver);
    pooled_.factors.push_back(row.factors[k]);
    if (!tinted) return;
    pooled_.tint.push_back(row.tint[k]);
    tinted_.push_back(row.factors[k] * row.tint[k]);
    merged_.push_back(0);
  };
  std::size_t next_split = 0;  // into row.split_positions
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    const std::uint32_t side = row.receivers[k];
    const std::uint32_t group = mesh_.element_group[mesh_.side_element(side)];
    const std::uint32_t slot = mesh_.group_slot(side);
    if (mesh_.group_size(group) == 1 || one_by_one_[slot]) {
      if (next_split < row.split_positions.size() && row.split_positions[next_split] == k) {
        pooled_.split_positions.push_back(static_cast<std::uint32_t>(pooled_.receivers.size()));
        const auto weights = row.split_weights.begin() + next_split * row.split_width;
        pooled_.split_weights.insert(pooled_.split_weights.end(), weights,
                                     weights + row.split_width);
        ++next_split;
      }
      add(side, k);
    } else if (position_[slot] == kNone) {
      position_[slot] = static_cast<std::uint32_t>(pooled_.receivers.size());
      touched_.push_back(slot);
      add(mesh_.side_of(mesh_.group_first_element[group], mesh_.is_back(side)), k);
    } else {
      const std::uint32_t at = position_[slot];
      pooled_.factors[at] += row.factors[k];
      if (tinted) {
        tinted_[at] += row.factors[k] * row.tint[k];
        merged_[at] = 1;
      }
    }
  }
  if (tinted) {
    for (std::size_t k = 0; k < pooled_.receivers.size(); ++k) {
      // A group whose factors sum to nothing (rows may hold zeros) keeps its first side's tint.
      if (merged_[k] && pooled_.factors[k] > 0.0) pooled_.tint[k] = tinted_[k] / pooled_.factors[k];
    }
  }
  for (const std::uint32_t slot : touched_) {
    position_[slot] = kNone;
    one_by_one_[slot] = 0;
  }
  touched_.clear();
  entries_pooled_ += row.receivers.size() - pooled_.receivers.size();
  // The row keeps its blocked part and what reaches the open sky; the rest is the pooled one's,
  // in vectors of their own length (the cache counts their capacity).
  exact_copy(pooled_.receivers, row.receivers);
  exact_copy(pooled_.factors, row.factors);
  exact_copy(pooled_.tint, row.tint);
  exact_copy(pooled_.split_positions, row.split_positions);
  exact_copy(pooled_.split_weights, row.split_weights);
}

}  // namespace rad
