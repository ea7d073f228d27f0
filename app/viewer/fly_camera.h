#pragma once
// The viewer's fly camera, for walking through interiors: mouse look about the eye, WASD along
// the view, Q/E down and up; its speed follows the scene's size. GL-free, like OrbitCamera.

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"
#include "radiosity/scene/view.h"

namespace rad::app {

class FlyCamera {
 public:
  // Start where `view` is, looking where it looks (always in perspective: an orthographic view
  // keeps its direction and gets the default field of view); the speed starts at
  // kSceneSizesPerSecond of the bounds' diagonal.
  void place(const View& view, const Bounds& bounds);
  void look(double dx, double dy);  // mouse motion in pixels: right turns right, up looks up
  // local_motion: x right, y up (the world's up, so Q/E never tilt), z along the view; each
  // component -1..1. `fast` (Shift) moves kFastFactor times faster.
  void move(glm::dvec3 local_motion, double seconds, bool fast = false);
  void change_speed(double steps);  // mouse wheel steps: each is a factor kSpeedStep

  View view() const;
  double speed() const { return speed_; }  // scene units per second
  glm::dvec3 position() const { return position_; }
  glm::dvec3 forward() const;

  static constexpr double kSceneSizesPerSecond = 0.25;
  static constexpr double kFastFactor = 4.0;
  static constexpr double kSpeedStep = 1.25;

 private:
  glm::dvec3 position_{0.0};
  double yaw_ = 0.0;    // about +y, 0 looks along -z (as OrbitCamera)
  double pitch_ = 0.0;  // up is positive
  double yfov_ = 0.8;
  double scene_size_ = 1.0;
  double speed_ = kSceneSizesPerSecond;
};

}  // namespace rad::app
