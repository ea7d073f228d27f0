#pragma once
// The solver's view of the geometry: every scene triangle split into small triangular elements of
// constant radiosity, stored as structure-of-arrays so that a million elements stay compact.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/scene/scene.h"

namespace rad {

struct MeshingOptions {
  // Longest allowed element edge in scene units; 0 picks default_max_edge(scene).
  double max_edge = 0.0;
  // Longest allowed patch edge: patches shoot, elements receive (below). 0, or anything not
  // above max_edge, makes every element its own patch.
  double patch_max_edge = 0.0;
  // Where patch_max_edge is 0: patches this many times the (resolved) max_edge; 0 or 1 for none.
  double patch_edge_ratio = 0.0;
  // Vertices weld across elements of one material whose normals differ by less than this angle.
  double crease_angle_degrees = 60.0;
  // Two-level meshes: gather neighbouring scene triangles smaller than a patch into one patch
  // (patch_gathering.h), so that a dense mesh does not cost one hemicube per triangle.
  bool gather_patches = true;
  // And those smaller than an element into element groups that receive as one element
  // (ElementMesh::group_first_element), so that a receiver is never far below a hemicube pixel.
  // A single-level mesh gathers them too, each patch one group (patch_gathering.h).
  bool group_elements = true;
  // The memory the elements may take, in bytes, against element_count_limit(); 0 for three
  // quarters of this machine's physical memory.
  std::uint64_t memory_bytes = 0;
};

struct ElementMesh {
  // Per element.
  std::vector<double> area;
  std::vector<glm::dvec3> normal;  // unit, on the front side
  std::vector<glm::dvec3> centroid;
  std::vector<glm::dvec3> reflectance;  // linear RGB, base colour times the texture's mean
  std::vector<glm::dvec3> emission;     // radiosity emitted, linear RGB
  // The share of the light arriving that passes through, per channel (Material::transmission,
  // tinted): empty when no element lets light through, which keeps such scenes' paths as they
  // were; reflectance is then the diffuse part's, (1 - t) x the base colour.
  std::vector<glm::dvec3> transmittance;
  std::vector<std::array<std::uint32_t, 3>> element_vertices;  // counter-clockwise from the front
  std::vector<std::uint32_t> element_material;                 // index into Scene::materials
  std::vector<std::uint32_t> element_source_triangle;          // index into the scene's triangles
  // The corners' barycentric weights in the source triangle (of its corners 1 and 2), dyadic
  // fractions and so exact: refinement (adaptive_refinement.h) derives its children's exact areas
  // and texture means from them. Empty in meshes built by hand.
  std::vector<std::array<glm::dvec2, 3>> element_weights;

  // Per welded vertex; its adjacent elements as a compressed list:
  // vertex_elements[vertex_element_offset[v] .. vertex_element_offset[v + 1]).
  std::vector<glm::dvec3> vertex_position;
  std::vector<std::uint32_t> vertex_element_offset;
  std::vector<std::uint32_t> vertex_elements;

  // Patches (two-level substructuring, Cohen, Greenberg, Immel & Brock 1986): pieces of the scene
  // triangles at a coarser bound, each refined into the contiguous run of elements
  // [patch_first_element[p], patch_first_element[p + 1]). Patches shoot, elements receive: the
  // hemicubes follow the number of patches while the picture keeps the elements' detail. Where
  // the bounds agree every element is its own patch and the fields below repeat the elements'.
  std::vector<double> patch_area;
  std::vector<glm::dvec3> patch_normal;
  // The patch's centre, on its surface, where its hemicube's eye goes; where that lies inside a
  // solid standing on the patch, the point of the patch nearest it that does not
  // (move_centres_out_of_solids).
  std::vector<glm::dvec3> patch_centroid;
  // A patch that is a piece of one scene triangle is that triangle, counter-clockwise from the
  // front. A gathered one (patch_gathering.h) is several whole scene triangles; its corners are
  // those of its element nearest patch_centroid, and the patch itself is the union of its elements.
  std::vector<std::array<glm::dvec3, 3>> patch_corners;
  std::vector<std::uint8_t> patch_gathered;        // 1 for a gathered patch; empty if none is
  std::vector<std::uint32_t> patch_first_element;  // patch_count() + 1 entries
  std::vector<std::uint32_t> element_patch;

  // Two-sided elements (glTF's doubleSided): the back of such an element receives and reflects
  // on its own, with its own radiosity. Sides are numbered after the elements: side e is the
  // front of element e, side element_count() + k the back of element back_element[k]. Shooters
  // likewise: shooter p is the front of patch p, shooter patch_count() + k the back of patch
  // back_patch[k], which shoots its own hemicube. All four are empty when no element has a
  // back, so a one-sided mesh costs nothing more. A patch is one material (patch_gathering.h),
  // so it has a back exactly when its elements do; their backs are then one contiguous run.
  std::vector<std::uint32_t> back_element;  // ascending
  std::vector<std::uint32_t> element_back;  // per element: k, or kNoBack
  std::vector<std::uint32_t> back_patch;    // ascending
  std::vector<std::uint32_t> patch_back;    // per patch: k, or kNoBack
  static constexpr std::uint32_t kNoBack = 0xffffffffu;

  // Per element, the closed solid it bounds (closed_solids.h: a part of the mesh enclosing a
  // volume, its fronts facing out), or kNoSolid; empty when no element bounds one. A view from
  // outside every solid may drop their elements' backs, which their fronts hide.
  std::vector<std::uint32_t> element_solid;
  static constexpr std::uint32_t kNoSolid = 0xffffffffu;

  // Element groups: where a gathered patch's scene triangles are smaller than an element, its
  // neighbouring ones form groups within the element bound (patch_gathering.h; in a single-level
  // mesh each gathered patch is one group, so single_level() is then false), and a group
  // receives as one element: the light a shot or the sky gives any of its sides is shared among
  // them by area (share_within_groups), so a group has one irradiance, as one larger element
  // would, while each triangle keeps its reflectance and the exact light of punctual lights.
  // Group g is the contiguous run of elements [group_first_element[g], group_first_element[g +
  // 1]), inside one patch; a group's elements are one material, so all have a back or none.
  // Both are empty when no group has two elements. Refinement (adaptive_refinement.h) keeps the
  // groups it leaves whole, and makes each triangle of a group it refines an element of its own.
  std::vector<std::uint32_t> group_first_element;  // group_count() + 1 entries
  std::vector<std::uint32_t> element_group;

  double max_edge = 0.0;               // the bound the mesh was built with
  double patch_max_edge = 0.0;         // and that of its patches (max_edge when single-level)
  double crease_angle_degrees = 60.0;  // the welding's, which refinement welds with again

  std::size_t element_count() const { return area.size(); }
  std::size_t patch_count() const { return patch_area.size(); }
  bool single_level() const { return patch_count() == element_count(); }
  std::size_t vertex_count() const { return vertex_position.size(); }
  glm::dvec3 corner(std::size_t element, int k) const {
    return vertex_position[element_vertices[element][k]];
  }
  bool transmissive(std::size_t element) const {
    return !transmittance.empty() && transmittance[element] != glm::dvec3(0.0);
  }
  bool in_solid(std::size_t element) const {
    return !element_solid.empty() && element_solid[element] != kNoSolid;
  }
  bool grouped() const { return !element_group.empty(); }
  std::size_t group_count() const { return group_first_element.size() - 1; }  // when grouped()
  std::uint32_t group_size(std::size_t group) const {
    return group_first_element[group + 1] - group_first_element[group];
  }
  // Where a group's sides are pooled (the solver, grouped_rows.h): the slot of a side is its
  // group's front, or after every group's front, its back.
  std::size_t group_slot_count() const { return (two_sided() ? 2 : 1) * group_count(); }
  std::uint32_t group_slot(std::size_t side) const {
    const std::uint32_t group = element_group[side_element(side)];
    return is_back(side) ? static_cast<std::uint32_t>(group_count()) + group : group;
  }
  bool gathered(std::size_t patch) const {
    return !patch_gathered.empty() && patch_gathered[patch] != 0;
  }

  // Sides (receivers) and shooters, as numbered above.
  bool two_sided() const { return !back_element.empty(); }
  std::size_t side_count() const { return element_count() + back_element.size(); }
  bool is_back(std::size_t side) const { return side >= element_count(); }
  std::uint32_t side_element(std::size_t side) const {
    return is_back(side) ? back_element[side - element_count()] : static_cast<std::uint32_t>(side);
  }
  // The side of `element` that faces along `normal[element] * (back ? -1 : 1)`, or kNoBack.
  std::uint32_t side_of(std::uint32_t element, bool back) const {
    if (!back) return element;
    if (element_back.empty() || element_back[element] == kNoBack) return kNoBack;
    return static_cast<std::uint32_t>(element_count()) + element_back[element];
  }
  glm::dvec3 side_normal(std::size_t side) const {
    const glm::dvec3 n = normal[side_element(side)];
    return is_back(side) ? -n : n;
  }
  std::size_t shooter_count() const { return patch_count() + back_patch.size(); }
  bool is_back_shooter(std::size_t shooter) const { return shooter >= patch_count(); }
  std::uint32_t shooter_patch(std::size_t shooter) const {
    return is_back_shooter(shooter) ? back_patch[shooter - patch_count()]
                                    : static_cast<std::uint32_t>(shooter);
  }
  glm::dvec3 shooter_normal(std::size_t shooter) const {
    const glm::dvec3 n = patch_normal[shooter_patch(shooter)];
    return is_back_shooter(shooter) ? -n : n;
  }
  // The shooter whose sides include `side`: the front or back of the side's element's patch.
  std::uint32_t side_shooter(std::size_t side) const {
    const std::uint32_t patch = element_patch[side_element(side)];
    return is_back(side) ? static_cast<std::uint32_t>(patch_count()) + patch_back[patch] : patch;
  }
  // The shooter's sides, [first, last): its patch's elements' fronts or backs.
  std::array<std::uint32_t, 2> shooter_sides(std::size_t shooter) const {
    const std::uint32_t patch = shooter_patch(shooter);
    const std::uint32_t first = patch_first_element[patch], last = patch_first_element[patch + 1];
    if (!is_back_shooter(shooter)) return {first, last};
    const auto base = static_cast<std::uint32_t>(element_count());
    return {base + element_back[first], base + element_back[last - 1] + 1};
  }
  // An element's corners as seen from the side: counter-clockwise about side_normal().
  std::array<glm::dvec3, 3> side_corners(std::size_t side) const {
    const std::uint32_t e = side_element(side);
    if (is_back(side)) return {corner(e, 0), corner(e, 2), corner(e, 1)};
    return {corner(e, 0), corner(e, 1), corner(e, 2)};
  }
};

// What one element costs through a bake (the mesh, the solver's arrays, the form factors'
// buffers), as measured on dense bakes; the element cap follows from it.
inline constexpr std::uint64_t kBytesPerElement = 1100;

// Physical memory from sysconf, in bytes; 0 where the system does not say.
std::uint64_t physical_memory_bytes();

// The most elements mesh_scene makes: what `memory_bytes` holds at kBytesPerElement, and never
// more than 2^30 (its 32-bit ids).
std::size_t element_count_limit(std::uint64_t memory_bytes);

// 1/16 of the scene's bounding-box diagonal.
double default_max_edge(const Scene& scene);

// Makes every element its own patch, for meshes built by hand (tests); mesh_scene does this
// itself when the mesh is single-level.
void use_elements_as_patches(ElementMesh& mesh);

// Gives a back side to every element whose material is double-sided, and to its patch (the
// side tables above); clears them when none is. mesh_scene and refinement call it; a mesh built
// by hand with element_material set may too.
void assign_sides(ElementMesh& mesh, std::span<const Material> materials);

// Replaces each element group's values (per side, element_mesh.h's numbering) by their
// area-weighted mean, on each side: the light a group receives as one element. Nothing on a mesh
// without groups.
void share_within_groups(const ElementMesh& mesh, std::span<glm::dvec3> per_side);

// Sets the mesh's element groups from their first elements (`first`, one per group and the
// closing element_count(), covering every element in order); none where no group has two.
void assign_groups(ElementMesh& mesh, std::vector<std::uint32_t> first);

// Moves the centre of each patch (not gathered, one-sided) that lies inside a solid standing on it
// to the point of its elements nearest it in the open (their centres and Gauss points), so that
// its hemicube sees the room and not the inside of the box. mesh_scene calls it.
void move_centres_out_of_solids(ElementMesh& mesh);

// Splits every triangle by longest-edge bisection until no edge exceeds the bound. Since an edge is
// split only at its midpoint and only by its own length, two triangles sharing an edge split it at
// the same points: the mesh conforms (no T-vertices) across shared edges.
ElementMesh mesh_scene(const Scene& scene, const MeshingOptions& options = {});

}  // namespace rad
