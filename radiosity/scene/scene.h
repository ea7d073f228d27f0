#pragma once
// The scene as loaded from glTF: world-space triangles with materials, textures and cameras.
// No meshing has happened yet; see element_mesh.h for the solver's view of the geometry.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace rad {

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };

// An RGB texture already decoded to linear values (sRGB-decoded for colour textures).
struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> texels;  // row-major, row 0 is the top of the image (v = 0)
  WrapMode wrap_s = WrapMode::Repeat;
  WrapMode wrap_t = WrapMode::Repeat;

  // Bilinearly filtered lookup at texture coordinate `uv`, honouring the wrap modes.
  glm::dvec3 sample(glm::dvec2 uv) const;
};

struct Material {
  std::string name;
  glm::dvec3 base_color{1.0};  // linear RGB reflectance factor
  glm::dvec3 emission{0.0};    // emissiveFactor x KHR_materials_emissive_strength (radiosity units)
  int base_color_texture = -1;  // index into Scene::textures, or -1
  int emissive_texture = -1;    // index into Scene::textures, or -1
  // glTF's doubleSided: the back of the surface shows too, and receives and reflects light of
  // its own (element_mesh.h's sides); the framing (view.h) counts such a surface as a wall from
  // either side.
  bool double_sided = false;
  // Light passing through, going on in its direction (thin-walled glazing: no refraction).
  // KHR_materials_transmission's transmissionFactor t: the surface passes t x the base colour
  // of the light that arrives, and its diffuse part reflects (1 - t) x the base colour.
  // `transmission_texture` (index into Scene::textures, or -1) is transmissionTexture's red
  // channel as a grey, linear texture, read through Scene::corner_transmission_uv: t is the
  // factor times its mean over each element.
  double transmission = 0.0;
  int transmission_texture = -1;
  // alphaMode BLEND's alpha, read as coverage: the part 1 - alpha of the surface is not there
  // and passes the light as it is; the covered part alpha is as above. `coverage` is
  // baseColorFactor's alpha, `coverage_texture` (index into Scene::textures, or -1) the base
  // colour texture's alpha as a grey texture, read through the base colour's coordinates.
  double coverage = 1.0;
  int coverage_texture = -1;
  // And COLOR_0's alpha (Scene::corner_alpha), where a triangle of the material has one below 1.
  bool corner_coverage = false;

  bool transmissive() const {
    return transmission > 0.0 || coverage < 1.0 || coverage_texture >= 0 || corner_coverage;
  }
};

// A perspective or orthographic camera placed in the world (glTF cameras look down their local
// -Z).
struct Camera {
  std::string name;
  glm::dvec3 position{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0};  // unit
  glm::dvec3 up{0.0, 1.0, 0.0};        // unit, orthogonal to forward
  double yfov = 0.8;                   // radians (perspective)
  // Orthographic: half the width and height of the view in scene units (glTF's xmag, ymag).
  bool orthographic = false;
  double xmag = 0.0;
  double ymag = 0.0;
  double aspect = 0.0;  // width / height (xmag / ymag when orthographic); 0: up to the viewport
  double znear = 0.01;
  double zfar = 0.0;  // 0 means infinite (perspective only)
};

// A KHR_lights_punctual light placed in the world by its node. Intensity is in the file's units:
// candela for point and spot lights, lux for directional ones (radiosity/solve/lights.h converts
// them).
struct PunctualLight {
  enum class Type { Point, Spot, Directional };
  std::string name;
  Type type = Type::Point;
  glm::dvec3 color{1.0};  // linear RGB
  double intensity = 1.0;
  glm::dvec3 position{0.0};                      // point and spot
  glm::dvec3 direction{0.0, 0.0, -1.0};          // unit, the way spot and directional lights shine
  double range = 0.0;                            // point and spot; 0 means infinite
  double inner_cone_angle = 0.0;                 // spot, radians
  double outer_cone_angle = 0.7853981633974483;  // spot, radians (pi / 4)
};

struct Bounds {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  glm::dvec3 center() const { return 0.5 * (min + max); }
  double diagonal() const { return glm::length(max - min); }
};

// Triangles are stored as corners: corner 3t, 3t+1 and 3t+2 belong to triangle t, in
// counter-clockwise order seen from the front (mirrored node transforms already undone).
struct Scene {
  std::filesystem::path source;
  std::vector<glm::dvec3> corner_position;
  // Texture coordinates per corner for the material's base colour, emissive and transmission
  // textures, resolved from the texture's `texCoord` set. Empty when no triangle in the scene
  // uses such a texture; otherwise one per corner (zero where the triangle's material has none).
  std::vector<glm::dvec2> corner_base_color_uv;
  std::vector<glm::dvec2> corner_emissive_uv;
  std::vector<glm::dvec2> corner_transmission_uv;
  // COLOR_0 per corner, which multiplies the base colour: empty when no primitive has one
  // (the usual case, which costs nothing), else one per corner (white where absent).
  std::vector<glm::dvec3> corner_color;
  // COLOR_0's alpha per corner where an alphaMode BLEND material reads it as coverage
  // (Material::corner_coverage): empty when no such alpha is below 1, else one per corner (1 for
  // every other corner).
  std::vector<double> corner_alpha;
  std::vector<std::uint32_t> triangle_material;  // index into materials, one per triangle

  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Camera> cameras;
  std::vector<PunctualLight> lights;
  std::vector<std::string> warnings;  // things skipped or approximated while loading
  // How many of the file's images were decoded: each at most once, and only those a material of
  // the scene reads through a texture's `source`.
  std::size_t decoded_images = 0;

  std::size_t triangle_count() const { return triangle_material.size(); }
  Bounds bounds() const;
  bool has_emission() const;
};

// The index of the camera `selector` names: a camera name, else a decimal index. Throws
// InputError naming the cameras there are when none matches.
std::size_t find_camera(const Scene& scene, std::string_view selector);

// A camera that frames the whole scene, for files without one.
Camera frame_scene(const Bounds& bounds, double aspect);

}  // namespace rad
