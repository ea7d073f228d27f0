// Where a redraw spread over frames cuts its parts (app/viewer/redraw_parts.h): by the costs the
// same picture's last redraw measured, range by range.
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "app/viewer/redraw_parts.h"

namespace {

// A picture whose elements [near_first, near_last) cost `near` seconds each, the rest `far`: the
// seconds a frame takes to draw [first, first + count).
struct Picture {
  std::size_t elements = 100'000;
  std::size_t near_first = 40'000, near_last = 50'000;
  double far = 1e-7, near = 4e-6;
  double seconds(std::size_t first, std::size_t count) const {
    double total = 0.0;
    for (std::size_t e = first; e < first + count; ++e) {
      total += (e >= near_first && e < near_last) ? near : far;
    }
    return total;
  }
};

// Draws the picture once in parts of `budget`, reporting each part's time; the parts' times.
std::vector<double> redraw(rad::app::RedrawParts& parts, const Picture& picture, double budget,
                           bool same_picture) {
  parts.start(picture.elements, same_picture, 2e-7);
  std::vector<double> times;
  for (std::size_t first = 0; first < picture.elements;) {
    const std::size_t count = parts.next_count(first, budget, 16);
    EXPECT_GT(count, 0u);
    const double seconds = picture.seconds(first, count);
    parts.drawn(first, count, seconds);
    times.push_back(seconds);
    first += count;
  }
  return times;
}

double worst(const std::vector<double>& times) {
  double most = 0.0;
  for (const double t : times) most = std::max(most, t);
  return most;
}

TEST(RedrawParts, RedrawsOfOnePictureComeWithinTheBudget) {
  const Picture picture;
  const double budget = 0.005;
  rad::app::RedrawParts parts;
  // The first redraw knows only a mean cost per element: the part that reaches the near
  // elements takes many budgets (the parts before it measured the far elements' cost).
  const double first = worst(redraw(parts, picture, budget, false));
  EXPECT_GT(first, 5.0 * budget);
  // Each redraw after it is cut by the costs the one before measured, finer where they were
  // high: the worst part halves at once, and within a few redraws every part keeps to its
  // budget, in not many more parts than the picture's time needs.
  EXPECT_LT(worst(redraw(parts, picture, budget, true)), 0.5 * first);
  redraw(parts, picture, budget, true);
  EXPECT_LE(worst(redraw(parts, picture, budget, true)), 1.25 * budget);
  const auto settled = redraw(parts, picture, budget, true);
  EXPECT_LE(worst(settled), 1.25 * budget);
  const double total = picture.seconds(0, picture.elements);
  EXPECT_LE(settled.size(), static_cast<std::size_t>(total / budget) + 4);
}

TEST(RedrawParts, AnotherPictureForgetsTheCostsMeasured) {
  Picture picture;
  const double budget = 0.005;
  rad::app::RedrawParts parts;
  for (int k = 0; k < 4; ++k) redraw(parts, picture, budget, true);
  // The view moved: the near elements are others now. The old costs would cut small parts
  // where the near elements were; forgotten, the parts start again from the mean cost.
  picture.near_first = 70'000;
  picture.near_last = 80'000;
  parts.start(picture.elements, false, 2e-7);
  std::size_t cut_in_old_near = 0;
  for (std::size_t first = 0; first < picture.elements;) {
    const std::size_t count = parts.next_count(first, budget, 16);
    if (first >= 40'000 && first < 50'000) ++cut_in_old_near;
    parts.drawn(first, count, picture.seconds(first, count));
    first += count;
  }
  EXPECT_LE(cut_in_old_near, 1u) << "no small parts where the old near elements were";
}

TEST(RedrawParts, PartsStayBetweenTheSmallestAndWhatIsLeft) {
  rad::app::RedrawParts parts;
  parts.start(1000, false, 0.0);
  EXPECT_EQ(parts.next_count(0, 0.01, 16), 16u) << "nothing known: the smallest, measured";
  parts.drawn(0, 100, 1.0);  // a very slow part
  EXPECT_EQ(parts.next_count(100, 0.01, 16), 16u) << "never fewer than the smallest";
  parts.drawn(100, 900, 0.001);
  EXPECT_EQ(parts.next_count(990, 0.01, 16), 10u) << "never more than are left";
  EXPECT_EQ(parts.next_count(1000, 0.01, 16), 0u);
  // The redraw measured: its first range's cost holds there next time.
  parts.start(1000, true, 0.0);
  EXPECT_EQ(parts.next_count(0, 0.5, 16), 50u);
  // A part reported out of order is not taken for a measured redraw.
  parts.start(1000, true, 0.0);
  parts.drawn(500, 500, 1.0);
  parts.start(1000, true, 0.0);
  EXPECT_EQ(parts.next_count(0, 0.5, 16), 50u) << "the last whole redraw's costs still hold";
}

}  // namespace
