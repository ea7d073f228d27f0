#include "radiosity/scene/texture_mean.h"

#include <algorithm>
#include <cmath>

namespace rad {

namespace {

// Stratification per triangle side: the samples are the centroids of the k * k congruent triangles
// of a regular subdivision, so each stands for the same area (a midpoint rule).
int strata_per_side(const Texture& texture, const std::array<glm::dvec2, 3>& uv) {
  const glm::dvec2 texels_per_unit(texture.width, texture.height);
  double longest_in_texels = 0.0;
  for (int k = 0; k < 3; ++k) {
    longest_in_texels =
        std::max(longest_in_texels, glm::length((uv[(k + 1) % 3] - uv[k]) * texels_per_unit));
  }
  // Two samples per texel along the longest side resolve a bilinearly filtered texture well; past
  // 16 per side the element is far larger than anything its single radiosity value can show.
  constexpr int most_per_side = 16;
  const double wanted = std::ceil(2.0 * longest_in_texels);
  if (!(wanted > 1.0)) return 1;  // also catches NaN
  return wanted >= most_per_side ? most_per_side : static_cast<int>(wanted);
}

}  // namespace

glm::dvec3 texture_mean(const Texture& texture, const std::array<glm::dvec2, 3>& uv) {
  const int per_side = strata_per_side(texture, uv);
  const glm::dvec2 along_first = (uv[1] - uv[0]) / static_cast<double>(per_side);
  const glm::dvec2 along_second = (uv[2] - uv[0]) / static_cast<double>(per_side);
  const auto at = [&](double i, double j) { return uv[0] + i * along_first + j * along_second; };

  glm::dvec3 sum(0.0);
  for (int i = 0; i < per_side; ++i) {
    for (int j = 0; i + j < per_side; ++j) {
      sum += texture.sample(at(i + 1.0 / 3.0, j + 1.0 / 3.0));  // the upright stratum
      if (i + j + 1 < per_side) sum += texture.sample(at(i + 2.0 / 3.0, j + 2.0 / 3.0));
    }
  }
  return sum / static_cast<double>(per_side * per_side);
}

}  // namespace rad
