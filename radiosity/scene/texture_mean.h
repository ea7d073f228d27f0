#pragma once
// The mean of a texture over a triangle in texture space, which is what a constant-radiosity
// element sees of a texture mapped onto it.

#include <array>

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"

namespace rad {

// Averages Texture::sample over stratified points of the triangle `uv`, more of them the more
// texels the triangle spans (1 up to 256). Deterministic.
glm::dvec3 texture_mean(const Texture& texture, const std::array<glm::dvec2, 3>& uv);

}  // namespace rad
