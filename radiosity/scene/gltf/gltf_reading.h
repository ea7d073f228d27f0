#pragma once
// Internal to the glTF loader: the parsed file with its name for error messages, checked accessor
// and buffer-view reads, and the conversion of materials and textures. tinygltf parses the JSON
// and decodes images but trusts every offset and index in the file; these functions do not.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "radiosity/scene/gltf/gltf_loader.h"

#include "radiosity/scene/scene.h"

namespace rad::gltf {

struct GltfFile {
  std::string name;  // the path as the user gave it
  tinygltf::Model model;
  std::vector<std::string> parser_warnings;  // tinygltf's, one per line
  // Each extension some object in the file carries, with the first such object; read only from
  // a file that requires an extension this loader does not support (the one case that needs
  // it), and absent (unknown) otherwise.
  std::optional<std::map<std::string, std::string>> extension_carriers;

  // Throws InputError "name: problem"; `problem` says what is wrong, where, and what to do.
  [[noreturn]] void refuse(const std::string& problem) const;
};

// Reads the file (glTF JSON or GLB, told apart by its first bytes) with tinygltf. Images stored
// in buffer views are left undecoded until decoded_image() has checked their range.
// Files its URIs name are read only from the scene's folder unless `files_anywhere`
// (gltf_external_files.h); JSON nested deeper than `max_json_depth` is refused before parsing.
GltfFile parse_gltf(const std::filesystem::path& path, bool files_anywhere = false,
                    std::size_t max_json_depth = kDefaultMaxJsonDepth);

// Whether this loader follows extension `name` (reads what it adds or changes in the data).
bool understood_extension(const std::string& name);

// Whether `model` lists in extensionsRequired an extension this loader does not follow.
bool requires_unsupported_extension(const tinygltf::Model& model);

// Every extension some JSON object in `json` carries (a key of its "extensions" member, at any
// depth), with the first object carrying it, as `materials[0].pbrMetallicRoughness` or `the
// top-level object`. Nothing where `json` does not parse.
std::optional<std::map<std::string, std::string>> extension_carriers(std::string_view json);

// Refuses a file that requires an extension this loader does not follow when an object carries
// it (or when nobody looked); warns about a required one that no object carries, and about each
// optional one this loader ignores.
void check_extensions(const GltfFile& file, std::vector<std::string>& warnings);

// glTF image `index` with its pixels, decoded in place first if it lives in a buffer view.
const tinygltf::Image& decoded_image(GltfFile& file, int index);

// "node 3" or `node 3 "Lamp"`, for messages.
std::string describe_node(const GltfFile& file, int index);

// Node `index`'s own transform (its matrix, or translation x rotation x scale), checked finite.
glm::dmat4 local_transform(const GltfFile& file, int index);

// The nodes at the top of the scene to draw: scene `chosen` when it is not -1, else the file's
// `scene`, else scene 0, else every node that is nobody's child. A chosen scene the file does
// not have is refused, naming how many it has.
std::vector<int> scene_roots(const GltfFile& file, int chosen);

// Describes mesh `mesh` primitive `primitive` by name when it has one, for messages.
std::string describe_primitive(const GltfFile& file, int mesh, int primitive);

// The bytes of buffer view `view`, after checking that the view and its buffer exist and that
// the view's range lies inside the buffer. `user` names what needs the view, for messages.
std::span<const unsigned char> checked_buffer_view(const GltfFile& file, int view,
                                                   const std::string& user);

// `role` says what the accessor is for, e.g. `POSITION of mesh "Floor" primitive 0`. Every reader
// applies sparse substitutions and honours interleaved (strided) buffer views. Positions and
// texture coordinates may be quantized (byte or short, normalized or not: KHR_mesh_quantization).
std::vector<glm::dvec3> read_positions(const GltfFile& file, int accessor, const std::string& role);
std::vector<glm::dvec2> read_texcoords(const GltfFile& file, int accessor, const std::string& role);
// COLOR_n: float or normalized unsigned byte/short, RGB or RGBA (alpha 1 when RGB).
std::vector<glm::dvec4> read_colors(const GltfFile& file, int accessor, const std::string& role);
// Index values are checked against `vertex_count`.
std::vector<std::uint32_t> read_indices(const GltfFile& file, int accessor, const std::string& role,
                                        std::size_t vertex_count);

// Where a material's texture reads its coordinates: TEXCOORD_<set>, then KHR_texture_transform.
struct TextureCoordinates {
  int set = -1;               // -1 where the material has no such texture
  glm::dmat3 transform{1.0};  // applied to (u, v, 1); the identity without a texture transform

  glm::dvec2 apply(glm::dvec2 uv) const { return glm::dvec2(transform * glm::dvec3(uv, 1.0)); }
};

// What the loader needs of a glTF material beyond the Scene's Material.
struct MaterialReading {
  TextureCoordinates base_color;
  TextureCoordinates emissive;
  // False for KHR_materials_unlit: there COLOR_0 is light baked into the vertices (this
  // program's own --out-gltf writes it so), not a reflectance.
  bool vertex_color_is_reflectance = true;
  // alphaMode MASK: triangles whose mean alpha is below alpha_cutoff are left out. The mean is
  // alpha_factor x the base colour texture's alpha (when it has one) x COLOR_0's alpha.
  bool mask = false;
  double alpha_cutoff = 0.5;
  double alpha_factor = 1.0;
  int alpha_texture = -1;  // index into MaterialReadings::alpha_textures, or -1
};

struct MaterialReadings {
  std::vector<MaterialReading> materials;  // one per glTF material
  // The alpha channels of MASK materials' base colour textures, as grey textures (not
  // sRGB-decoded: glTF stores alpha linearly), with the base colour texture's wrap modes.
  std::vector<Texture> alpha_textures;
};

// Fills scene.materials (one per glTF material, same order) and scene.textures (each distinct
// image and wrap mode once, sRGB-decoded); returns how each material reads its textures.
MaterialReadings convert_materials(GltfFile& file, Scene& scene);

// Adds the KHR_lights_punctual light that node `node` carries, if any, placed by `world`.
void add_node_light(const GltfFile& file, int node, const glm::dmat4& world, Scene& scene);

}  // namespace rad::gltf
