#include "app/viewer/redraw_parts.h"

#include <algorithm>
#include <cmath>

namespace rad::app {

void RedrawParts::start(std::size_t elements, bool same_picture, double seconds_per_element) {
  if (!same_picture || elements != elements_) measured_.clear();
  elements_ = elements;
  drawing_.clear();
  if (seconds_per_element > 0.0) {
    seconds_per_element_ = seconds_per_element;
  } else if (!same_picture) {
    seconds_per_element_ = 0.0;  // another picture, whose costs nothing tells
  }
}

std::size_t RedrawParts::next_count(std::size_t first, double budget, std::size_t smallest) const {
  if (first >= elements_) return 0;
  const std::size_t left = elements_ - first;
  std::size_t fit = 0;
  if (measured_.empty()) {
    if (!(seconds_per_element_ > 0.0)) return std::min(left, smallest);  // to measure it
    fit = static_cast<std::size_t>(std::min(budget / seconds_per_element_, double(left)));
  } else {
    // The measured parts tile [0, elements_): walk them from the one holding `first`, each at
    // its own cost per element, until the budget is spent.
    auto range = std::upper_bound(measured_.begin(), measured_.end(), first,
                                  [](std::size_t e, const Range& r) { return e < r.first; }) -
                 1;
    std::size_t end = first;
    double remaining = budget;
    for (; range != measured_.end() && end < elements_; ++range) {
      const double cost = range->seconds / static_cast<double>(range->count);
      const std::size_t range_end = range->first + range->count;
      const double fits = std::floor(remaining / cost);
      if (fits < static_cast<double>(range_end - end)) {
        end += static_cast<std::size_t>(fits);
        break;
      }
      remaining -= static_cast<double>(range_end - end) * cost;
      end = range_end;
    }
    fit = end - first;
  }
  return std::min(left, std::max(smallest, fit));
}

void RedrawParts::drawn(std::size_t first, std::size_t count, double seconds) {
  if (count == 0 || seconds <= 0.0) return;
  const std::size_t expected = drawing_.empty() ? 0 : drawing_.back().first + drawing_.back().count;
  if (first != expected) drawing_.clear();  // not the next part: what came before is moot
  if (first != 0 && drawing_.empty()) return;
  drawing_.push_back({first, count, seconds});
  seconds_per_element_ = seconds / static_cast<double>(count);
  if (first + count >= elements_) {
    measured_ = std::move(drawing_);
    drawing_.clear();
  }
}

}  // namespace rad::app
