#pragma once
// Where the eye is and what it sees. Positions on the GPU are stored relative to an origin near
// the scene (the bounding-box centre) so that scenes far from the world origin keep float
// precision.

#include <cstddef>
#include <optional>

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"

namespace rad {

struct View {
  glm::dvec3 position{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double yfov = 0.8;  // perspective
  // Orthographic: the view is 2 ymag high (and 2 ymag x the image's aspect wide) instead.
  bool orthographic = false;
  double ymag = 1.0;
  double znear = 0.01;
  double zfar = 100.0;
  bool operator==(const View&) const = default;
};

// The view through `camera`. Near and far come from the camera where given, else from the
// scene's size.
View camera_view(const Scene& scene, const Camera& camera);
// The view a scene opens with: through scene.cameras[camera]; when it has no cameras, from inside
// if a point near its centre is enclosed (a room: interior_camera), else a framing of its bounds
// from outside.
View initial_view(const Scene& scene, double aspect, std::size_t camera = 0);

// The fraction of rays from `point`, in directions spread evenly over the sphere, whose first hit
// is a wall seen from inside: the front of a surface, or either side of a double-sided one. Near
// 1 inside a closed room; low outside, in an open scene, or inside a solid object (whose
// one-sided faces turn their backs to the point).
double enclosure(const Scene& scene, glm::dvec3 point);
// What counts as enclosed: a room may have a doorway or a window, not a missing wall.
inline constexpr double kEnclosedFraction = 0.9;

// The first enclosed one of a few points: the bounds' centre, then a quarter of the way from it
// towards either end of the longest horizontal extent (for a room whose centre lies inside a
// pillar or a piece of furniture). None in a scene that is not a room.
std::optional<glm::dvec3> enclosed_point(const Scene& scene);

// A camera in the room around `inside`: level, looking along the longest horizontal extent
// (glTF's up is +Y), from three quarters of the way back towards what is behind `inside` (the
// wall, or the bounds), so that the far wall and the walls beside it fill the picture.
Camera interior_camera(const Scene& scene, glm::dvec3 inside);

// World-to-clip for positions relative to `origin`, with the image's aspect ratio.
glm::mat4 view_projection(const View& view, double aspect, glm::dvec3 origin);

}  // namespace rad
