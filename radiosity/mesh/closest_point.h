#pragma once
// The point of a triangle nearest a given point: the gathered patches' centres (put on their
// surface) and the exact form factors' distances (element_form_factor.h).

#include <glm/glm.hpp>

namespace rad {

// The point of triangle (a, b, c) nearest `p`, by the regions of its corners, edges and face
// (after Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closest_point_on_triangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

}  // namespace rad
