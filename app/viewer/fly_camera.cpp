#include "app/viewer/fly_camera.h"

#include <algorithm>
#include <cmath>

namespace rad::app {
namespace {
constexpr double kRadiansPerPixel = 0.003;  // finer than orbiting: the eye turns, not the scene
constexpr double kMaxPitch = 1.55;          // just short of straight up or down
const glm::dvec3 kUp(0.0, 1.0, 0.0);        // glTF's
}  // namespace

glm::dvec3 FlyCamera::forward() const {
  return {-std::sin(yaw_) * std::cos(pitch_), std::sin(pitch_), -std::cos(yaw_) * std::cos(pitch_)};
}

void FlyCamera::place(const View& view, const Bounds& bounds) {
  scene_size_ = std::max(bounds.diagonal(), 1e-12);
  speed_ = kSceneSizesPerSecond * scene_size_;
  position_ = view.position;
  if (!view.orthographic) yfov_ = view.yfov;
  const glm::dvec3 f = glm::normalize(view.forward);
  pitch_ = std::clamp(std::asin(std::clamp(f.y, -1.0, 1.0)), -kMaxPitch, kMaxPitch);
  yaw_ = std::atan2(-f.x, -f.z);
}

void FlyCamera::look(double dx, double dy) {
  yaw_ -= dx * kRadiansPerPixel;
  pitch_ = std::clamp(pitch_ - dy * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
}

void FlyCamera::move(glm::dvec3 local_motion, double seconds, bool fast) {
  const glm::dvec3 f = forward();
  const glm::dvec3 right = glm::normalize(glm::cross(f, kUp));
  const double distance = speed_ * (fast ? kFastFactor : 1.0) * seconds;
  position_ += distance * (local_motion.x * right + local_motion.y * kUp + local_motion.z * f);
}

void FlyCamera::change_speed(double steps) {
  // From a thousandth of the scene per second (inching along a wall) to ten scenes per second.
  speed_ = std::clamp(speed_ * std::pow(kSpeedStep, steps), 1e-3 * scene_size_, 10.0 * scene_size_);
}

View FlyCamera::view() const {
  View view;
  view.position = position_;
  view.forward = forward();
  const glm::dvec3 right = glm::normalize(glm::cross(view.forward, kUp));
  view.up = glm::cross(right, view.forward);
  view.yfov = yfov_;
  // Inside a room the walls come close: a near plane at a ten-thousandth of the scene, and a far
  // plane that holds the whole scene from anywhere within a few scene sizes of it.
  view.znear = 1e-4 * scene_size_;
  view.zfar = 4.0 * scene_size_;
  return view;
}

}  // namespace rad::app
