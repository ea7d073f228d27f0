// The hemicube's delta form factor table (no GL): each pixel's exact solid-angle integral, which
// sums to 1, and near the centre of each face the pixel-centre formulas of Cohen & Greenberg.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "radiosity/form_factors/hemicube_layout.h"

namespace {

TEST(HemicubeLayout, DeltaFormFactorsSumToOne) {
  for (int n : {16, 17, 31, 64, 128, 255, 256, 1024}) {
    const rad::HemicubeLayout layout(n);
    double sum = 0.0;
    for (double delta : layout.delta_form_factors()) sum += delta;
    EXPECT_NEAR(sum, 1.0, 1e-9) << "N = " << n;
    EXPECT_EQ(layout.height(), n + 4 * ((n + 1) / 2));
  }
}

TEST(HemicubeLayout, PixelValuesFollowCohenAndGreenberg) {
  // Far from the edges a pixel's exact value approaches the pixel-centre formula
  // dA / (pi (x^2 + y^2 + 1)^2) on the top face and z dA / (pi (y^2 + z^2 + 1)^2) on a side.
  const int n = 256;
  const rad::HemicubeLayout layout(n);
  const double pixel = 2.0 / n;
  const double centre = -1.0 + (n / 2 + 0.5) * pixel;
  const double top_expected =
      pixel * pixel / (std::numbers::pi * std::pow(2.0 * centre * centre + 1.0, 2));
  EXPECT_NEAR(layout.delta_form_factors()[(n / 2) * n + n / 2] / top_expected, 1.0, 1e-4);
  const rad::HemicubeFace& side = layout.faces()[1];
  const int row = side.rows / 2;
  const double z = side.lowest_y + (row + 0.5) * pixel;
  const double side_expected =
      z * pixel * pixel / (std::numbers::pi * std::pow(centre * centre + z * z + 1.0, 2));
  EXPECT_NEAR(layout.delta_form_factors()[(side.first_row + row) * n + n / 2] / side_expected, 1.0,
              1e-4);
}

}  // namespace
