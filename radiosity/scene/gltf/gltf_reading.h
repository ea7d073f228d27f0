#pragma once
// Internal to the glTF loader: the parsed file with its name for error messages, checked accessor
// and buffer-view reads, and the conversion of materials and textures. tinygltf parses the JSON
// but trusts every offset and index in the file; these functions do not. Images are decoded here,
// not by tinygltf, and only those a material of the chosen scene uses.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "radiosity/scene/gltf/gltf_external_files.h"
#include "radiosity/scene/gltf/gltf_loader.h"

#include "radiosity/scene/scene.h"

namespace rad::gltf {

// Where the encoded bytes of a glTF image are, as parsing left them: nothing is decoded (nor,
// for a file, opened) until a material of the scene uses the image.
struct ImageSource {
  std::string path;                  // a file, read through GltfFile::external when decoded
  std::vector<unsigned char> bytes;  // a data URI's bytes (neither: a buffer view, or missing)
};

struct GltfFile {
  std::string name;  // the path as the user gave it
  LoadOptions options;
  tinygltf::Model model;
  std::unique_ptr<ExternalFiles> external;   // reads the image files, when decoded
  std::vector<ImageSource> image_sources;    // one per image of model.images
  std::size_t decoded_images = 0;            // how many decode_image() has decoded
  std::vector<std::string> parser_warnings;  // tinygltf's, one per line
  // Each extension some object in the file carries, with the first such object; read only from
  // a file that requires an extension this loader does not support (the one case that needs
  // it), and absent (unknown) otherwise.
  std::optional<std::map<std::string, std::string>> extension_carriers;

  // Throws InputError "name: problem"; `problem` says what is wrong, where, and what to do.
  [[noreturn]] void refuse(const std::string& problem) const;
};

// Reads the file (glTF JSON or GLB, told apart by its first bytes) with tinygltf, leaving every
// image undecoded and every image file unopened (image_sources says where each one is).
// Files its URIs name are read only from the scene's folder unless options.files_anywhere
// (gltf_external_files.h); JSON nested deeper than options.max_json_depth is refused before
// parsing.
GltfFile parse_gltf(const std::filesystem::path& path, const LoadOptions& options = {});

// For parse_gltf, before tinygltf reads `json`: refuses a field this loader reads whose JSON type
// or range the glTF 2.0 schema forbids (an index that is a string or negative, a colour that is
// not an array of numbers, an asset version other than 2.x), naming its path, as in
// `nodes[3].mesh must be an index, got a string`. JSON that does not parse is left to tinygltf.
void check_schema(const GltfFile& file, std::string_view json);

// The position of the quote that closes the JSON string opened by the quote at `open`: the next
// one not escaped by an odd run of backslashes, found by memchr-fast find() through a base64
// buffer's megabytes; npos when the text ends first.
std::size_t json_string_end(std::string_view json, std::size_t open);

// tinygltf's JoinPath: the scene's folder, a slash unless it ends in one, the file name.
std::string joined(const std::string& base_dir, const std::string& file);

// For parse_gltf: the paths tinygltf will ask for as the files of the images the JSON lists
// (the scene's folder `base_dir` joined with each percent-decoded URI), less those a buffer also
// names.
std::set<std::string> image_file_paths(std::string_view json, const std::string& base_dir);

// For tinygltf::TinyGLTF::SetImageLoader, with `user_data` an ImageCapture: records where each
// image's bytes are instead of decoding them.
struct ImageCapture {
  ExternalFiles* files;
  std::vector<ImageSource>* sources;
};
bool capture_image(tinygltf::Image* image, int index, std::string* error, std::string* warning,
                   int width, int height, const unsigned char* bytes, int size, void* user_data);

// The pixels of a decoded image as stb_image left them: `channels` per pixel, 8 or 16 bits each.
struct DecodedImage {
  int width = 0;
  int height = 0;
  int channels = 0;
  int bits = 8;
  std::unique_ptr<unsigned char, void (*)(void*)> pixels{nullptr, nullptr};
};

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

// Decodes glTF image `index` (PNG or JPEG) after reading its size from its header: an image of
// more than options.max_image_pixels pixels, or one stb_image's 16-bit path cannot hold, is
// refused before any pixel is decoded. Counts the decode in file.decoded_images and lets go of
// the encoded bytes.
DecodedImage decode_image(GltfFile& file, int index);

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
  TextureCoordinates transmission;  // KHR_materials_transmission's transmissionTexture
  // False for KHR_materials_unlit: there COLOR_0 is light baked into the vertices (this
  // program's own --out-gltf writes it so), not a reflectance.
  bool vertex_color_is_reflectance = true;
  // alphaMode MASK: triangles whose mean alpha is below alpha_cutoff are left out. The mean is
  // alpha_factor x the base colour texture's alpha (when it has one) x COLOR_0's alpha.
  bool mask = false;
  double alpha_cutoff = 0.5;
  double alpha_factor = 1.0;
  int alpha_texture = -1;  // for MaterialTable::alpha_texture, or -1
  // alphaMode BLEND: alpha is coverage (Material::coverage), its texture's alpha a scene
  // texture of its own.
  bool blend = false;
};

class TextureTable;  // gltf_materials.cpp

// The scene's materials. Every glTF material's factors and texture references are read and
// checked up front, into scene.materials in the file's order; a material's textures are decoded
// when a primitive of the scene first uses it, so that images of unused materials (and of other
// scenes) are never opened, and each image is decoded once however many textures share it.
class MaterialTable {
 public:
  MaterialTable(GltfFile& file, Scene& scene);
  MaterialTable(const MaterialTable&) = delete;
  MaterialTable& operator=(const MaterialTable&) = delete;
  ~MaterialTable();

  std::size_t size() const { return readings_.size(); }
  // How material `index` reads its textures as its references say, before any is decoded (one
  // may yet turn out to have no image this loader reads: use() then drops it).
  const MaterialReading& planned(std::size_t index) const { return readings_[index]; }
  // Material `index` as a primitive uses it; its textures are converted on its first use. A
  // texture without an image this loader reads is warned about once, and the material keeps
  // its factor alone.
  const MaterialReading& use(std::size_t index);
  // The alpha texture MaterialReading::alpha_texture names.
  const Texture& alpha_texture(int index) const {
    return alpha_textures_[static_cast<std::size_t>(index)];
  }

 private:
  GltfFile& file_;
  Scene& scene_;
  std::unique_ptr<TextureTable> textures_;
  std::vector<MaterialReading> readings_;  // one per glTF material
  std::vector<bool> used_;
  // The alpha channels of MASK materials' base colour textures, as grey textures (not
  // sRGB-decoded: glTF stores alpha linearly), with the base colour texture's wrap modes.
  std::vector<Texture> alpha_textures_;
};

// Refuses, before any accessor is read, a scene whose accessors would expand to more than
// file.options.max_accessor_bytes as this loader reads them: the values read (positions,
// indices, texture coordinates, colours, morph targets, in the doubles they become) and the
// triangle corners built from them, an accessor shared by several primitives once per use, as
// each use allocates anew. Accessors without a buffer view are zeros of any count at no cost in
// the file, so the file's size bounds nothing.
void check_accessor_budget(const GltfFile& file, const std::vector<int>& roots,
                           const MaterialTable& materials);

// Adds the KHR_lights_punctual light that node `node` carries, if any, placed by `world`.
void add_node_light(const GltfFile& file, int node, const glm::dmat4& world, Scene& scene);

}  // namespace rad::gltf
