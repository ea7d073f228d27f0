#include "radiosity/form_factors/hemicube_layout.h"

#include <algorithm>

#include "radiosity/form_factors/polygon_form_factor.h"

namespace rad {

HemicubeLayout::HemicubeLayout(int resolution) : resolution_(resolution) {
  const int side_rows = (resolution + 1) / 2;
  height_ = resolution + 4 * side_rows;
  const glm::dvec3 t(1, 0, 0), b(0, 1, 0), n(0, 0, 1);
  const std::array<std::pair<glm::dvec3, glm::dvec3>, 5> orientations = {
      {{n, b}, {t, n}, {-t, n}, {b, n}, {-b, n}}};
  for (int f = 0; f < 5; ++f) {
    HemicubeFace& face = faces_[f];
    face.forward = orientations[f].first;
    face.up = orientations[f].second;
    face.right = glm::cross(face.forward, face.up);
    face.first_row = f == 0 ? 0 : resolution + (f - 1) * side_rows;
    face.rows = f == 0 ? resolution : side_rows;
    face.lowest_y = 1.0 - 2.0 * face.rows / resolution;
  }

  // Each pixel is a small square on the unit cube's face; its form factor from the shooter's
  // centre is exact by the contour integral. Side-face pixels are cut at the horizon (for odd N
  // one row straddles it).
  delta_.assign(static_cast<std::size_t>(width()) * height_, 0.0);
  const double pixel = 2.0 / resolution;
  for (const HemicubeFace& face : faces_) {
    for (int row = 0; row < face.rows; ++row) {
      const double y0 = std::max(face.lowest_y + row * pixel, face.forward.z == 0 ? 0.0 : -1.0);
      const double y1 = face.lowest_y + (row + 1) * pixel;
      for (int x = 0; x < resolution; ++x) {
        const double x0 = -1.0 + x * pixel;
        const double x1 = x0 + pixel;
        auto corner = [&](double u, double v) {
          return face.forward + u * face.right + v * face.up;
        };
        const glm::dvec3 square[4] = {corner(x0, y0), corner(x1, y0), corner(x1, y1),
                                      corner(x0, y1)};
        delta_[static_cast<std::size_t>(face.first_row + row) * width() + x] =
            point_to_polygon_form_factor(glm::dvec3(0.0), n, square);
      }
    }
  }
}

std::array<int, 4> HemicubeLayout::viewport(int face) const {
  const HemicubeFace& f = faces_[face];
  return {0, f.first_row - (resolution_ - f.rows), resolution_, resolution_};
}

}  // namespace rad
