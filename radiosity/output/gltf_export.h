#pragma once
// The meshed scene with its solved radiosity baked into the vertices, as glTF 2.0: one
// primitive per material and unlit materials (KHR_materials_unlit), so any glTF viewer shows
// the radiosity as it is. Two vertex attributes carry it, both linear float RGB:
//   COLOR_0     radiosity times `exposure`, clamped to 0..1 as glTF requires of colours: what
//               the PNG shows before tone mapping and sRGB encoding;
//   _RADIOSITY  the radiosity itself, unclamped (glTF's prefix for application attributes).
// A glTF vertex has one colour: a double-sided surface exports its front's radiosity, and the
// backs' colours (vertex_colors.h) are left out. The source reflectance and emission ride along
// in each material's extras. A .glb path gets
// the binary container, anything else a .gltf with the buffer embedded. Written atomically.

#include <filesystem>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"

namespace rad {

// The bytes write_baked_gltf writes to `path` (whose extension picks the container).
std::string encode_baked_gltf(const std::filesystem::path& path, const Scene& scene,
                              const ElementMesh& mesh, std::span<const glm::vec3> vertex_radiosity,
                              float exposure);
void write_baked_gltf(const std::filesystem::path& path, const Scene& scene,
                      const ElementMesh& mesh, std::span<const glm::vec3> vertex_radiosity,
                      float exposure);

}  // namespace rad
