#pragma once
// The geometry of a hemicube of resolution N, with no GL in it: the five faces' orientations in
// the shooter's frame, where each face lies in the item-buffer atlas, and the delta form factor
// of every atlas pixel, integrated exactly over the pixel (so the table sums to 1).
//
// Atlas: N pixels wide. Rows [0, N) hold the top face (the full square, looking along the
// normal); then four side faces of H = ceil(N/2) rows each hold the upper halves of the faces
// looking along +t, -t, +b, -b. Row 0 is the bottom row, as glReadPixels returns it.

#include <array>
#include <vector>

#include <glm/glm.hpp>

namespace rad {

struct HemicubeFace {
  glm::dvec3 forward;  // in the shooter's frame (t, b, n) = (x, y, z)
  glm::dvec3 up;
  glm::dvec3 right;  // forward x up: image x grows along it
  int first_row;     // in the atlas
  int rows;
  double lowest_y;  // NDC y of the face's bottom row edge (-1 for the top face)
};

class HemicubeLayout {
 public:
  explicit HemicubeLayout(int resolution);

  int resolution() const { return resolution_; }
  int width() const { return resolution_; }
  int height() const { return height_; }
  const std::array<HemicubeFace, 5>& faces() const { return faces_; }
  // Delta form factor of atlas pixel (x, row), indexed row * width + x.
  const std::vector<double>& delta_form_factors() const { return delta_; }

  // The viewport that puts a face's whole N x N image where its rows of the atlas show its
  // upper part; the caller scissors to the face's own rows. {x, y, width, height}.
  std::array<int, 4> viewport(int face) const;

 private:
  int resolution_;
  int height_;
  std::array<HemicubeFace, 5> faces_;
  std::vector<double> delta_;
};

}  // namespace rad
