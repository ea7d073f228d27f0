// The viewer's cameras as plain maths: the fly camera's look, moves and speed, and the hand-over
// between the orbit and the fly camera, which must keep the view where it was.
#include <cmath>

#include <gtest/gtest.h>

#include "app/viewer/fly_camera.h"
#include "app/viewer/orbit_camera.h"

namespace rad::app {
namespace {

const Bounds kBounds{glm::dvec3(-1.0, -1.0, -2.0), glm::dvec3(1.0, 1.0, 2.0)};  // diagonal sqrt 24

View looking(glm::dvec3 position, glm::dvec3 forward) {
  View view;
  view.position = position;
  view.forward = glm::normalize(forward);
  view.yfov = 0.9;
  return view;
}

void expect_near(glm::dvec3 actual, glm::dvec3 expected, double tolerance = 1e-9) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(FlyCamera, StartsFromTheViewItIsGiven) {
  FlyCamera camera;
  const View start = looking({0.3, 0.2, 1.0}, {1.0, -0.5, -1.0});
  camera.place(start, kBounds);
  const View view = camera.view();
  expect_near(view.position, start.position);
  expect_near(view.forward, start.forward);
  EXPECT_EQ(view.yfov, 0.9);
  EXPECT_NEAR(glm::dot(view.up, view.forward), 0.0, 1e-12);
  EXPECT_GT(view.up.y, 0.0);
  EXPECT_DOUBLE_EQ(camera.speed(), FlyCamera::kSceneSizesPerSecond * std::sqrt(24.0));
}

TEST(FlyCamera, MovesAlongTheViewAndTheWorldsUp) {
  FlyCamera camera;
  camera.place(looking({0.0, 0.0, 0.0}, {0.0, 0.0, -1.0}), kBounds);
  const double speed = camera.speed();
  camera.move({0.0, 0.0, 1.0}, 2.0);  // W for two seconds
  expect_near(camera.position(), {0.0, 0.0, -2.0 * speed});
  camera.move({1.0, 0.0, 0.0}, 1.0, /*fast=*/true);  // D with Shift
  expect_near(camera.position(), {FlyCamera::kFastFactor * speed, 0.0, -2.0 * speed});
  // Looking down 45 degrees: W follows the view, E rises straight up.
  camera.place(looking({0.0, 0.0, 0.0}, {0.0, -1.0, -1.0}), kBounds);
  camera.move({0.0, 0.0, 1.0}, 1.0);
  expect_near(camera.position(), speed * glm::dvec3(0.0, -std::sqrt(0.5), -std::sqrt(0.5)));
  camera.place(looking({0.0, 0.0, 0.0}, {0.0, -1.0, -1.0}), kBounds);
  camera.move({0.0, 1.0, 0.0}, 1.0);
  expect_near(camera.position(), {0.0, speed, 0.0});
}

TEST(FlyCamera, LooksAboutTheEye) {
  FlyCamera camera;
  camera.place(looking({1.0, 2.0, 3.0}, {0.0, 0.0, -1.0}), kBounds);
  // Mouse right turns right (towards +x when looking down -z); mouse up (negative dy) looks up.
  camera.look(100.0, 0.0);
  EXPECT_GT(camera.forward().x, 0.0);
  camera.look(0.0, -100.0);
  EXPECT_GT(camera.forward().y, 0.0);
  expect_near(camera.position(), {1.0, 2.0, 3.0});
  // Never over the top: the pitch stops short of straight up.
  camera.look(0.0, -1e6);
  EXPECT_LT(camera.forward().y, 1.0);
  EXPECT_GT(camera.forward().y, 0.99);
  EXPECT_NEAR(glm::length(camera.forward()), 1.0, 1e-12);
}

TEST(FlyCamera, WheelChangesTheSpeedWithinLimits) {
  FlyCamera camera;
  camera.place(looking({0.0, 0.0, 0.0}, {0.0, 0.0, -1.0}), kBounds);
  const double start = camera.speed();
  camera.change_speed(2.0);
  EXPECT_DOUBLE_EQ(camera.speed(), start * 1.5625);
  camera.change_speed(-2.0);
  EXPECT_DOUBLE_EQ(camera.speed(), start);
  camera.change_speed(1000.0);
  EXPECT_DOUBLE_EQ(camera.speed(), 10.0 * std::sqrt(24.0));
  camera.change_speed(-1000.0);
  EXPECT_DOUBLE_EQ(camera.speed(), 1e-3 * std::sqrt(24.0));
}

TEST(Cameras, OrbitToFlyAndBackKeepsTheView) {
  OrbitCamera orbit;
  orbit.place(looking({0.5, 0.5, 5.0}, {-0.1, -0.1, -1.0}), kBounds);
  orbit.orbit(40.0, 25.0);
  const View before = orbit.view();
  FlyCamera fly;
  fly.place(before, kBounds);
  expect_near(fly.view().position, before.position);
  expect_near(fly.view().forward, before.forward);
  fly.move({0.0, 0.0, 1.0}, 0.5);
  const View flown = fly.view();
  orbit.place(flown, kBounds);
  expect_near(orbit.view().position, flown.position, 1e-9);
  expect_near(orbit.view().forward, flown.forward, 1e-9);
}

}  // namespace
}  // namespace rad::app
