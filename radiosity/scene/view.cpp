#include "radiosity/scene/view.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

namespace rad {

View camera_view(const Scene& scene, const Camera& camera) {
  const Bounds bounds = scene.bounds();
  View view;
  view.position = camera.position;
  view.forward = camera.forward;
  view.up = camera.up;
  view.yfov = camera.yfov;
  view.orthographic = camera.orthographic;
  view.ymag = camera.orthographic ? camera.ymag : 1.0;
  // The far plane must hold the whole scene seen from the camera; the near plane is as far
  // out as the camera allows, for depth precision.
  const double reach = glm::length(camera.position - bounds.center()) + bounds.diagonal();
  view.zfar = camera.zfar > 0.0 ? camera.zfar : reach;
  view.znear = camera.znear > 0.0 ? camera.znear : std::max(1e-6, reach * 1e-4);
  return view;
}

View initial_view(const Scene& scene, double aspect, std::size_t camera) {
  if (scene.cameras.empty()) return camera_view(scene, frame_scene(scene.bounds(), aspect));
  return camera_view(scene, scene.cameras.at(camera));
}

glm::mat4 view_projection(const View& view, double aspect, glm::dvec3 origin) {
  const glm::dvec3 eye = view.position - origin;
  const glm::dmat4 look = glm::lookAt(eye, eye + view.forward, view.up);
  const glm::dmat4 projection = view.orthographic
                                    ? glm::ortho(-view.ymag * aspect, view.ymag * aspect,
                                                 -view.ymag, view.ymag, view.znear, view.zfar)
                                    : glm::perspective(view.yfov, aspect, view.znear, view.zfar);
  return glm::mat4(projection * look);
}

}  // namespace rad
