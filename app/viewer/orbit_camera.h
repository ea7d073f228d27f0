#pragma once
// The viewer's camera: orbit about a target, pan, zoom, fly with WASD, frame the scene, or take
// a glTF camera's place.

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"

namespace rad::app {

class OrbitCamera {
 public:
  void frame(const Bounds& bounds);  // look at the whole scene from where we look now
  // Take a given view, perspective or orthographic (the viewer stays in that projection: an
  // orthographic camera orbits and pans alike, and zooming changes its height).
  void place(const View& view, const Bounds& bounds);
  void orbit(double dx, double dy);  // in pixels of mouse motion
  void pan(double dx, double dy, double viewport_height);
  void zoom(double steps);  // mouse wheel steps, positive towards the target
  void fly(glm::dvec3 local_motion, double seconds);  // x right, y up, z forward, in scene sizes/s

  View view() const;

 private:
  glm::dvec3 forward() const;

  glm::dvec3 target_{0.0};
  double distance_ = 1.0;
  double yaw_ = 0.0;    // about +y, 0 looks along -z
  double pitch_ = 0.0;  // up is positive
  double yfov_ = 0.8;
  bool orthographic_ = false;
  double ymag_ = 1.0;  // orthographic: half the view's height
  double scene_size_ = 1.0;
};

}  // namespace rad::app
