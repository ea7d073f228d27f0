// load_gltf walks the chosen scene's node tree and turns every triangle primitive into
// world-space corners with materials (in the rest pose: morph targets at their default weights,
// skins ignored); cameras come along. Parsing, extensions, accessor reads, node
// transforms and materials live in the other gltf_*.cpp files.

#include "radiosity/scene/gltf/gltf_loader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

#include "radiosity/scene/gltf/gltf_reading.h"
#include "radiosity/scene/texture_mean.h"

namespace rad {

namespace {

using gltf::GltfFile;

// Corner index triples in glTF's order for each triangle mode, counter-clockwise from the front.
std::vector<std::array<std::uint32_t, 3>> triangles_of(int mode,
                                                       const std::vector<std::uint32_t>& order) {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  const std::size_t n = order.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (std::size_t i = 0; i + 2 < n; i += 3) {
      triangles.push_back({order[i], order[i + 1], order[i + 2]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    // Every second triangle of a strip runs the other way round; glTF swaps two of its corners.
    for (std::size_t i = 0; i + 2 < n; ++i) {
      const std::size_t odd = i % 2;
      triangles.push_back({order[i], order[i + 1 + odd], order[i + 2 - odd]});
    }
  } else {
    for (std::size_t i = 0; i + 2 < n; ++i) {
      triangles.push_back({order[i + 1], order[i + 2], order[0]});
    }
  }
  return triangles;
}

// Judged by the triangle alone, never by the scene's size, so that a unit scene with one far
// triangle keeps all of its own. A triangle whose longest edge is under 2^-17 of its largest
// coordinate (64 steps of a float there, where its corners are drawn) has a shape that is mostly
// rounding; one whose height is tiny beside its longest edge is a sliver whose normal is noise
// even when the long edges give it some area; repeated corners fail both tests.
bool is_degenerate(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double twice_area = glm::length(glm::cross(b - a, c - a));
  const double longest_squared =
      std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  const glm::dvec3 far = glm::max(glm::max(glm::abs(a), glm::abs(b)), glm::abs(c));
  const double shortest_longest_edge = std::max({far.x, far.y, far.z}) * 0x1p-17;
  return !(twice_area > 1e-7 * longest_squared) ||
         longest_squared <= shortest_longest_edge * shortest_longest_edge;
}

class SceneAssembler {
 public:
  SceneAssembler(GltfFile& file, Scene& scene)
      : file_(file), scene_(scene), materials_(file, scene) {}

  const gltf::MaterialTable& materials() const { return materials_; }

  void add_tree(const std::vector<int>& roots) {
    const auto& nodes = file_.model.nodes;
    std::vector<bool> reached(nodes.size(), false);
    struct Pending {
      int node;
      int parent;  // -1 for a scene root
      glm::dmat4 parent_world;
    };
    std::vector<Pending> pending;
    for (auto root = roots.rbegin(); root != roots.rend(); ++root) {
      pending.push_back({*root, -1, glm::dmat4(1.0)});
    }
    // Depth first without recursion, so that deep hierarchies cannot overflow the stack.
    while (!pending.empty()) {
      const Pending next = pending.back();
      pending.pop_back();
      if (next.node < 0 || static_cast<std::size_t>(next.node) >= nodes.size()) {
        const std::string holder =
            next.parent < 0 ? "the scene" : gltf::describe_node(file_, next.parent);
        file_.refuse(holder + " refers to node " + std::to_string(next.node) +
                     ", which does not exist; re-export the file");
      }
      if (reached[next.node]) {
        file_.refuse(gltf::describe_node(file_, next.node) +
                     " is reached twice (a cycle, or a node with two parents), but glTF nodes "
                     "form trees; re-export the file");
      }
      reached[next.node] = true;
      const glm::dmat4 world = next.parent_world * gltf::local_transform(file_, next.node);
      const tinygltf::Node& node = nodes[static_cast<std::size_t>(next.node)];
      if (node.mesh >= 0) add_mesh(next.node, node.mesh, world);
      if (node.mesh >= 0 && node.skin >= 0 && skinned_nodes_++ == 0) {
        first_skinned_ = gltf::describe_node(file_, next.node);
      }
      if (node.camera >= 0) add_camera(next.node, node.camera, world);
      gltf::add_node_light(file_, next.node, world, scene_);
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
        pending.push_back({*child, next.node, world});
      }
    }
  }

  void finish() {
    drop_degenerate_triangles();
    if (!uses_base_color_uv_) scene_.corner_base_color_uv.clear();
    if (!uses_emissive_uv_) scene_.corner_emissive_uv.clear();
    if (!uses_transmission_uv_) scene_.corner_transmission_uv.clear();
    if (!uses_color_) scene_.corner_color.clear();
    if (skinned_nodes_ > 0) {
      scene_.warnings.push_back(std::to_string(skinned_nodes_) +
                                " skinned mesh node(s) (first: " + first_skinned_ +
                                ") are drawn with the node's own transform in their rest pose; "
                                "joints are ignored");
    }
    if (masked_triangles_ > 0) {
      scene_.warnings.push_back("left out " + std::to_string(masked_triangles_) +
                                " triangle(s) whose mean alpha is below their material's "
                                "alphaCutoff (alphaMode MASK)");
    }
    if (skipped_primitives_ > 0) {
      scene_.warnings.push_back("skipped " + std::to_string(skipped_primitives_) +
                                " primitive(s) of points or lines (first: " + first_skipped_ +
                                "); only triangles take part in radiosity");
    }
    if (ragged_primitives_ > 0) {
      scene_.warnings.push_back(std::to_string(ragged_primitives_) +
                                " triangle primitive(s) have a vertex count that is not a "
                                "multiple of 3; the leftover vertices were ignored");
    }
    if (scene_.triangle_count() == 0) {
      std::string reason = "the scene has no triangle primitives";
      if (masked_triangles_ > 0) {
        reason = "alphaMode MASK leaves out every triangle";
      } else if (dropped_degenerate_ > 0) {
        reason = "all " + std::to_string(dropped_degenerate_) + " triangles are degenerate";
      } else if (skipped_primitives_ > 0) {
        reason = "it holds only points or lines";
      }
      file_.refuse("no triangles to light (" + reason +
                   "); export the surfaces as triangle meshes");
    }
  }

 private:
  void add_mesh(int node, int mesh_index, const glm::dmat4& world) {
    if (static_cast<std::size_t>(mesh_index) >= file_.model.meshes.size()) {
      file_.refuse(gltf::describe_node(file_, node) + " refers to mesh " +
                   std::to_string(mesh_index) + ", which does not exist; re-export the file");
    }
    const tinygltf::Mesh& mesh = file_.model.meshes[static_cast<std::size_t>(mesh_index)];
    // The rest pose: the node's morph weights override the mesh's defaults (glTF 3.7.2.2).
    const std::vector<double>& node_weights =
        file_.model.nodes[static_cast<std::size_t>(node)].weights;
    const std::vector<double>& weights = node_weights.empty() ? mesh.weights : node_weights;
    for (double weight : weights) {
      if (!std::isfinite(weight)) {
        file_.refuse(gltf::describe_node(file_, node) +
                     " has a morph target weight that is not a finite number; re-export the file");
      }
    }
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      add_primitive(node, mesh_index, static_cast<int>(p), world, weights);
    }
  }

  // Adds each POSITION morph target times its weight (missing weights are 0, as in glTF).
  void apply_morph_targets(const tinygltf::Primitive& primitive, const std::vector<double>& weights,
                           const std::string& where, std::vector<glm::dvec3>& points) {
    if (!weights.empty() && weights.size() != primitive.targets.size()) {
      file_.refuse(where + " has " + std::to_string(primitive.targets.size()) +
                   " morph targets but its weights number " + std::to_string(weights.size()) +
                   "; re-export the file");
    }
    for (std::size_t t = 0; t < primitive.targets.size() && t < weights.size(); ++t) {
      const auto position = primitive.targets[t].find("POSITION");
      if (position == primitive.targets[t].end() || weights[t] == 0.0) continue;
      const std::string role = "morph target " + std::to_string(t) + " POSITION of " + where;
      const std::vector<glm::dvec3> offsets = gltf::read_positions(file_, position->second, role);
      if (offsets.size() != points.size()) {
        file_.refuse(role + " has " + std::to_string(offsets.size()) + " values for " +
                     std::to_string(points.size()) + " positions; re-export the file");
      }
      for (std::size_t i = 0; i < points.size(); ++i) points[i] += weights[t] * offsets[i];
    }
  }

  // The mean alpha of a MASK material over one triangle (glTF multiplies the factor, the base
  // colour texture's alpha and COLOR_0's alpha).
  double mean_alpha(const gltf::MaterialReading& reading, const std::array<glm::dvec2, 3>& uv,
                    const std::array<double, 3>& vertex_alpha) const {
    double alpha =
        reading.alpha_factor * (vertex_alpha[0] + vertex_alpha[1] + vertex_alpha[2]) / 3.0;
    if (reading.alpha_texture >= 0) {
      alpha *= texture_mean(materials_.alpha_texture(reading.alpha_texture), uv).x;
    }
    return alpha;
  }

  void add_primitive(int node, int mesh, int index, const glm::dmat4& world,
                     const std::vector<double>& morph_weights) {
    const tinygltf::Primitive& primitive = file_.model.meshes[static_cast<std::size_t>(mesh)]
                                               .primitives[static_cast<std::size_t>(index)];
    const std::string where = gltf::describe_primitive(file_, mesh, index);
    const int mode = primitive.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
      if (skipped_primitives_++ == 0) first_skipped_ = where;
      return;
    }
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN) {
      file_.refuse(where + " has mode " + std::to_string(mode) +
                   ", which glTF does not define; re-export the file");
    }
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) {
      file_.refuse(where + " has no POSITION attribute; re-export the file");
    }
    // Optional Draco compression keeps uncompressed fallback accessors, which are read instead;
    // without a buffer view there is no fallback, only the compressed data.
    if (primitive.extensions.count("KHR_draco_mesh_compression") != 0 &&
        (position->second < 0 ||
         static_cast<std::size_t>(position->second) >= file_.model.accessors.size() ||
         file_.model.accessors[static_cast<std::size_t>(position->second)].bufferView < 0)) {
      file_.refuse(where + " is Draco-compressed, which this loader does not decode; " +
                   "re-export without mesh compression");
    }
    std::vector<glm::dvec3> points =
        gltf::read_positions(file_, position->second, "POSITION of " + where);
    apply_morph_targets(primitive, morph_weights, where, points);
    std::vector<std::uint32_t> order(points.size());
    if (primitive.indices >= 0) {
      order = gltf::read_indices(file_, primitive.indices, "indices of " + where, points.size());
    } else {
      std::iota(order.begin(), order.end(), 0u);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && order.size() % 3 != 0) ++ragged_primitives_;
    const std::uint32_t material = material_index(primitive.material, where);
    const gltf::MaterialReading reading =
        primitive.material >= 0 ? materials_.use(material) : gltf::MaterialReading{};
    const std::vector<glm::dvec2> base_uv =
        texcoords(primitive, reading.base_color, where, points.size());
    const std::vector<glm::dvec2> emissive_uv =
        texcoords(primitive, reading.emissive, where, points.size());
    const std::vector<glm::dvec2> transmission_uv =
        texcoords(primitive, reading.transmission, where, points.size());
    uses_base_color_uv_ |= !base_uv.empty();
    uses_emissive_uv_ |= !emissive_uv.empty();
    uses_transmission_uv_ |= !transmission_uv.empty();
    const std::vector<glm::dvec4> colors = reading.vertex_color_is_reflectance
                                               ? vertex_colors(primitive, where, points.size())
                                               : std::vector<glm::dvec4>{};
    if (!colors.empty() && !uses_color_) {
      // Corners added before the first coloured primitive are white: COLOR_0 defaults to 1.
      scene_.corner_color.assign(scene_.corner_position.size(), glm::dvec3(1.0));
      uses_color_ = true;
    }
    // A BLEND material multiplies its coverage by COLOR_0's alpha, as glTF multiplies the base
    // colour's alpha by it.
    const bool alpha_is_coverage =
        reading.blend &&
        std::any_of(colors.begin(), colors.end(), [](const glm::dvec4& c) { return c.a < 1.0; });
    if (alpha_is_coverage) {
      scene_.materials[material].corner_coverage = true;
      if (!uses_alpha_) scene_.corner_alpha.assign(scene_.corner_position.size(), 1.0);
      uses_alpha_ = true;
    }

    for (glm::dvec3& p : points) {
      p = glm::dvec3(world * glm::dvec4(p, 1.0));
      if (!std::isfinite(p.x + p.y + p.z)) {
        file_.refuse(where + " placed by " + gltf::describe_node(file_, node) +
                     " has coordinates beyond the range of doubles; fix the node's transform");
      }
    }
    // A mirroring transform turns counter-clockwise corners clockwise; swapping two corners
    // keeps the front (the side that receives light) where the file meant it.
    const bool mirrored = glm::determinant(glm::dmat3(world)) < 0.0;
    for (std::array<std::uint32_t, 3> corners : triangles_of(mode, order)) {
      if (mirrored) std::swap(corners[1], corners[2]);
      if (reading.mask) {
        std::array<glm::dvec2, 3> uv{};
        std::array<double, 3> vertex_alpha{1.0, 1.0, 1.0};
        for (int k = 0; k < 3; ++k) {
          if (!base_uv.empty()) uv[k] = base_uv[corners[k]];
          if (!colors.empty()) vertex_alpha[k] = colors[corners[k]].a;
        }
        if (mean_alpha(reading, uv, vertex_alpha) < reading.alpha_cutoff) {
          ++masked_triangles_;
          continue;
        }
      }
      for (std::uint32_t corner : corners) {
        scene_.corner_position.push_back(points[corner]);
        scene_.corner_base_color_uv.push_back(base_uv.empty() ? glm::dvec2(0.0) : base_uv[corner]);
        scene_.corner_emissive_uv.push_back(emissive_uv.empty() ? glm::dvec2(0.0)
                                                                : emissive_uv[corner]);
        scene_.corner_transmission_uv.push_back(transmission_uv.empty() ? glm::dvec2(0.0)
                                                                        : transmission_uv[corner]);
        if (uses_color_) {
          scene_.corner_color.push_back(colors.empty() ? glm::dvec3(1.0)
                                                       : glm::dvec3(colors[corner]));
        }
        if (uses_alpha_) scene_.corner_alpha.push_back(alpha_is_coverage ? colors[corner].a : 1.0);
      }
      scene_.triangle_material.push_back(material);
    }
  }

  std::vector<glm::dvec4> vertex_colors(const tinygltf::Primitive& primitive,
                                        const std::string& where, std::size_t vertex_count) {
    const auto found = primitive.attributes.find("COLOR_0");
    if (found == primitive.attributes.end()) return {};
    std::vector<glm::dvec4> colors = gltf::read_colors(file_, found->second, "COLOR_0 of " + where);
    if (colors.size() != vertex_count) {
      file_.refuse(where + " has " + std::to_string(colors.size()) + " COLOR_0 values for " +
                   std::to_string(vertex_count) + " positions; re-export the file");
    }
    return colors;
  }

  // The coordinates texture `coordinates` reads, per vertex, with its texture transform applied.
  std::vector<glm::dvec2> texcoords(const tinygltf::Primitive& primitive,
                                    const gltf::TextureCoordinates& coordinates,
                                    const std::string& where, std::size_t vertex_count) {
    if (coordinates.set < 0) return {};
    const std::string attribute = "TEXCOORD_" + std::to_string(coordinates.set);
    const auto found = primitive.attributes.find(attribute);
    if (found == primitive.attributes.end()) {
      file_.refuse(where + " has a textured material that reads " + attribute +
                   " but no such attribute; re-export with texture coordinates");
    }
    std::vector<glm::dvec2> uvs =
        gltf::read_texcoords(file_, found->second, attribute + " of " + where);
    if (uvs.size() != vertex_count) {
      file_.refuse(where + " has " + std::to_string(uvs.size()) + " " + attribute + " values for " +
                   std::to_string(vertex_count) + " positions; re-export the file");
    }
    for (glm::dvec2& uv : uvs) uv = coordinates.apply(uv);
    return uvs;
  }

  std::uint32_t material_index(int gltf_material, const std::string& where) {
    if (gltf_material >= 0) {
      if (static_cast<std::size_t>(gltf_material) >= materials_.size()) {
        file_.refuse(where + " refers to material " + std::to_string(gltf_material) +
                     ", which does not exist; re-export the file");
      }
      return static_cast<std::uint32_t>(gltf_material);
    }
    if (default_material_ < 0) {
      Material fallback;  // glTF's default: white, not emissive
      fallback.name = "default";
      scene_.materials.push_back(fallback);
      default_material_ = static_cast<int>(scene_.materials.size() - 1);
    }
    return static_cast<std::uint32_t>(default_material_);
  }

  void add_camera(int node, int camera_index, const glm::dmat4& world) {
    const auto& cameras = file_.model.cameras;
    const std::string holder = gltf::describe_node(file_, node);
    if (static_cast<std::size_t>(camera_index) >= cameras.size()) {
      file_.refuse(holder + " refers to camera " + std::to_string(camera_index) +
                   ", which does not exist; re-export the file");
    }
    const tinygltf::Camera& source = cameras[static_cast<std::size_t>(camera_index)];
    const std::string what = "camera " + std::to_string(camera_index) + " (on " + holder + ")";
    Camera camera;
    if (source.type == "orthographic") {
      const tinygltf::OrthographicCamera& lens = source.orthographic;
      const bool sane = std::isfinite(lens.xmag) && std::isfinite(lens.ymag) && lens.xmag != 0.0 &&
                        lens.ymag != 0.0 && lens.znear >= 0.0 && std::isfinite(lens.zfar) &&
                        lens.zfar > lens.znear;
      if (!sane) {
        file_.refuse(what + " has xmag " + std::to_string(lens.xmag) + ", ymag " +
                     std::to_string(lens.ymag) + ", znear " + std::to_string(lens.znear) +
                     ", zfar " + std::to_string(lens.zfar) +
                     ", outside what glTF allows; fix the camera and re-export");
      }
      camera.orthographic = true;
      camera.xmag = std::abs(lens.xmag);
      camera.ymag = std::abs(lens.ymag);
      camera.aspect = camera.xmag / camera.ymag;
      camera.znear = lens.znear;
      camera.zfar = lens.zfar;
    } else if (source.type == "perspective") {
      const tinygltf::PerspectiveCamera& lens = source.perspective;
      const bool sane = lens.yfov > 0.0 && lens.yfov < std::numbers::pi && lens.znear > 0.0 &&
                        lens.aspectRatio >= 0.0 && (lens.zfar == 0.0 || lens.zfar > lens.znear);
      if (!sane) {
        file_.refuse(what + " has yfov " + std::to_string(lens.yfov) + ", znear " +
                     std::to_string(lens.znear) + ", zfar " + std::to_string(lens.zfar) +
                     ", outside what glTF allows; fix the camera and re-export");
      }
      camera.yfov = lens.yfov;
      camera.aspect = lens.aspectRatio;
      camera.znear = lens.znear;
      camera.zfar = lens.zfar;
    } else {
      file_.refuse(what + " has type \"" + source.type +
                   "\", but glTF cameras are perspective or orthographic; re-export the file");
    }
    const glm::dmat3 rotation(world);
    const glm::dvec3 forward = rotation * glm::dvec3(0.0, 0.0, -1.0);
    const glm::dvec3 up = rotation * glm::dvec3(0.0, 1.0, 0.0);
    const glm::dvec3 up_across =
        up - glm::dot(up, glm::normalize(forward)) * glm::normalize(forward);
    if (!(glm::length(forward) > 1e-12) || !(glm::length(up_across) > 1e-12)) {
      file_.refuse(what + " has a degenerate (zero-scale) transform; fix the node and re-export");
    }
    const std::string& node_name = file_.model.nodes[static_cast<std::size_t>(node)].name;
    camera.name = !source.name.empty() ? source.name
                  : !node_name.empty() ? node_name
                                       : "camera " + std::to_string(camera_index);
    camera.position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    camera.forward = glm::normalize(forward);
    camera.up = glm::normalize(up_across);
    scene_.cameras.push_back(camera);
  }

  void drop_degenerate_triangles() {
    std::size_t kept = 0;
    for (std::size_t t = 0; t < scene_.triangle_count(); ++t) {
      const glm::dvec3* p = &scene_.corner_position[3 * t];
      if (is_degenerate(p[0], p[1], p[2])) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        scene_.corner_position[3 * kept + k] = scene_.corner_position[3 * t + k];
        scene_.corner_base_color_uv[3 * kept + k] = scene_.corner_base_color_uv[3 * t + k];
        scene_.corner_emissive_uv[3 * kept + k] = scene_.corner_emissive_uv[3 * t + k];
        scene_.corner_transmission_uv[3 * kept + k] = scene_.corner_transmission_uv[3 * t + k];
        if (uses_color_) scene_.corner_color[3 * kept + k] = scene_.corner_color[3 * t + k];
        if (uses_alpha_) scene_.corner_alpha[3 * kept + k] = scene_.corner_alpha[3 * t + k];
      }
      scene_.triangle_material[kept++] = scene_.triangle_material[t];
    }
    dropped_degenerate_ = scene_.triangle_count() - kept;
    scene_.corner_position.resize(3 * kept);
    scene_.corner_base_color_uv.resize(3 * kept);
    scene_.corner_emissive_uv.resize(3 * kept);
    scene_.corner_transmission_uv.resize(3 * kept);
    if (uses_color_) scene_.corner_color.resize(3 * kept);
    if (uses_alpha_) scene_.corner_alpha.resize(3 * kept);
    scene_.triangle_material.resize(kept);
    if (dropped_degenerate_ > 0 && kept > 0) {
      scene_.warnings.push_back("dropped " + std::to_string(dropped_degenerate_) +
                                " degenerate triangle(s) (repeated corners or near-zero area)");
    }
  }

  GltfFile& file_;
  Scene& scene_;
  gltf::MaterialTable materials_;
  int default_material_ = -1;
  bool uses_base_color_uv_ = false;
  bool uses_emissive_uv_ = false;
  bool uses_transmission_uv_ = false;
  bool uses_color_ = false;
  bool uses_alpha_ = false;
  std::size_t skipped_primitives_ = 0;
  std::string first_skipped_;
  std::size_t ragged_primitives_ = 0;
  std::size_t dropped_degenerate_ = 0;
  std::size_t masked_triangles_ = 0;
  std::size_t skinned_nodes_ = 0;
  std::string first_skinned_;
};

}  // namespace

Scene load_gltf(const std::filesystem::path& path, const LoadOptions& options) {
  GltfFile file = gltf::parse_gltf(path, options);
  Scene scene;
  scene.source = path;
  scene.warnings = file.parser_warnings;
  gltf::check_extensions(file, scene.warnings);
  SceneAssembler assembler(file, scene);
  const std::vector<int> roots = gltf::scene_roots(file, options.scene);
  gltf::check_accessor_budget(file, roots, assembler.materials());
  assembler.add_tree(roots);
  assembler.finish();
  scene.decoded_images = file.decoded_images;
  return scene;
}

}  // namespace rad
