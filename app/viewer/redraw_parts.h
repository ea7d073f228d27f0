#pragma once
// Where a redraw spread over frames (Viewer::draw_part) cuts its parts. On a software rasteriser
// elements differ a lot in what they cost to draw: a triangle of the floor under the eye covers
// thousands of pixels, one in the distance a few, and the file keeps neighbours together. With one
// mean cost per element, a part of near, large triangles took two to three times its budget. So
// the cost of each range of elements is what the frame that drew it took, the last time the same
// picture (view and size) was drawn in parts, and the parts of the next redraw of that picture
// are cut where those costs add up to the budget.

#include <cstddef>
#include <vector>

namespace rad::app {

class RedrawParts {
 public:
  // A redraw of `elements` elements starts. With `same_picture`, the one before drew the same
  // view at the same size, and its costs are kept; otherwise they are forgotten.
  // `seconds_per_element` is what an element costs where nothing was measured; 0 where that is
  // not known either (a new mesh), and then until a part is measured parts are the smallest.
  void start(std::size_t elements, bool same_picture, double seconds_per_element);
  // How many elements from `first` fit in `budget` seconds by the costs measured: at least
  // `smallest`, at most those left.
  std::size_t next_count(std::size_t first, double budget, std::size_t smallest) const;
  // The frame that drew [first, first + count) took `seconds`. Parts are reported in order from
  // element 0; the one that ends at the last element completes the redraw, whose costs then
  // apply to the next. A part out of that order starts the record afresh.
  void drawn(std::size_t first, std::size_t count, double seconds);

 private:
  struct Range {
    std::size_t first = 0, count = 0;
    double seconds = 0.0;
  };

  std::size_t elements_ = 0;
  std::vector<Range> measured_;       // the last finished redraw's parts: [0, elements_) in order
  std::vector<Range> drawing_;        // the parts of the one under way, from 0, so far
  double seconds_per_element_ = 0.0;  // the last part measured's, or the caller's guess
};

}  // namespace rad::app
