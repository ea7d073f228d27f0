#include "app/viewer/orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace rad::app {
namespace {
constexpr double kRadiansPerPixel = 0.005;
constexpr double kMaxPitch = 1.55;  // just short of straight up or down
}  // namespace

glm::dvec3 OrbitCamera::forward() const {
  return {-std::sin(yaw_) * std::cos(pitch_), std::sin(pitch_), -std::cos(yaw_) * std::cos(pitch_)};
}

void OrbitCamera::frame(const Bounds& bounds) {
  scene_size_ = std::max(bounds.diagonal(), 1e-12);
  target_ = bounds.center();
  distance_ = 0.5 * scene_size_ / std::tan(0.5 * yfov_) * 1.1;
  ymag_ = 0.55 * scene_size_;
}

void OrbitCamera::place(const View& view, const Bounds& bounds) {
  scene_size_ = std::max(bounds.diagonal(), 1e-12);
  yfov_ = view.yfov;
  orthographic_ = view.orthographic;
  ymag_ = view.ymag;
  const glm::dvec3 f = glm::normalize(view.forward);
  pitch_ = std::asin(std::clamp(f.y, -1.0, 1.0));
  yaw_ = std::atan2(-f.x, -f.z);
  // Orbit about the point on the view axis nearest the scene's centre.
  distance_ = std::max(glm::dot(bounds.center() - view.position, f), 1e-3 * scene_size_);
  target_ = view.position + f * distance_;
}

void OrbitCamera::orbit(double dx, double dy) {
  yaw_ -= dx * kRadiansPerPixel;
  pitch_ = std::clamp(pitch_ - dy * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(double dx, double dy, double viewport_height) {
  const glm::dvec3 f = forward();
  const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
  const glm::dvec3 up = glm::cross(right, f);
  const double half_height = orthographic_ ? ymag_ : distance_ * std::tan(0.5 * yfov_);
  const double units_per_pixel = 2.0 * half_height / viewport_height;
  target_ += (-dx * right + dy * up) * units_per_pixel;
}

void OrbitCamera::zoom(double steps) {
  if (orthographic_) {
    ymag_ = std::clamp(ymag_ * std::pow(0.85, steps), 1e-4 * scene_size_, 100 * scene_size_);
    return;
  }
  distance_ = std::clamp(distance_ * std::pow(0.85, steps), 1e-4 * scene_size_, 100 * scene_size_);
}

void OrbitCamera::fly(glm::dvec3 local_motion, double seconds) {
  const glm::dvec3 f = forward();
  const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
  const glm::dvec3 up = glm::cross(right, f);
  const double speed = 0.5 * scene_size_ * seconds;
  target_ += speed * (local_motion.x * right + local_motion.y * up + local_motion.z * f);
}

View OrbitCamera::view() const {
  View view;
  view.forward = forward();
  view.position = target_ - view.forward * distance_;
  const glm::dvec3 right = glm::normalize(glm::cross(view.forward, glm::dvec3(0, 1, 0)));
  view.up = glm::cross(right, view.forward);
  view.yfov = yfov_;
  view.orthographic = orthographic_;
  view.ymag = ymag_;
  view.znear = std::max(1e-4 * scene_size_, distance_ * 1e-3);
  view.zfar = distance_ + 4.0 * scene_size_;
  if (orthographic_) {
    // Nothing behind the eye shows in a perspective view, but an orthographic one is often
    // placed inside the scene's bounds: keep the whole scene between the planes.
    view.position = target_ - view.forward * (distance_ + scene_size_);
    view.znear = 1e-4 * scene_size_;
    view.zfar = distance_ + 3.0 * scene_size_;
  }
  return view;
}

}  // namespace rad::app
