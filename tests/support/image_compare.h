#pragma once
// Golden-image comparison with an explicit tolerance: rasterisers may differ by a few levels on
// edges, so a picture matches when few pixels differ by more than a threshold.

#include <algorithm>
#include <cstdlib>
#include <string>

#include "radiosity/output/png_io.h"

namespace rad::test {

struct ImageDifference {
  bool same_size = false;
  double mean_abs = 0.0;       // mean absolute channel difference, in 0..255 levels
  double fraction_over = 0.0;  // fraction of pixels with some channel over the threshold
  int max_abs = 0;
};

inline ImageDifference compare_images(const Image& a, const Image& b, int threshold) {
  ImageDifference difference;
  if (a.width != b.width || a.height != b.height) return difference;
  difference.same_size = true;
  const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
  std::size_t over = 0;
  double sum = 0.0;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.rgba[4 * p + c]) - int(b.rgba[4 * p + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    over += worst > threshold;
    difference.max_abs = std::max(difference.max_abs, worst);
  }
  difference.mean_abs = sum / (3.0 * pixels);
  difference.fraction_over = static_cast<double>(over) / pixels;
  return difference;
}

inline double mean_channel(const Image& image, int channel) {
  double sum = 0.0;
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < pixels; ++p) sum += image.rgba[4 * p + channel];
  return sum / pixels;
}

}  // namespace rad::test
