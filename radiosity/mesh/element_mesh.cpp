#include "radiosity/mesh/element_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include <unistd.h>
#include <string>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/bvh.h"
#include "radiosity/mesh/closed_solids.h"
#include "radiosity/mesh/element_builder.h"
#include "radiosity/mesh/patch_gathering.h"

namespace rad {

namespace {

// Element and vertex ids are 32-bit, and the item buffers keep a few values of their own: the
// cap never passes 2^30, however much memory the machine has. Where the system does not say
// how much it has, 20 million elements (about 22 GB) stand in for it.
constexpr std::size_t kIdLimit = std::size_t{1} << 30;
constexpr std::size_t kUnknownMemoryLimit = 20'000'000;

// An edge must span many units in the last place of its coordinates, or its midpoint would round
// onto an end point and bisection would never finish: 2^-36 of the largest coordinate leaves
// 2^16 representable values along every edge that gets split.
constexpr double smallest_relative_max_edge = 0x1p-36;

std::string to_text(double value) {
  std::ostringstream text;
  text.precision(3);
  text << value;
  return text.str();
}

// Longest-edge bisection. `emit` sees every final piece, counter-clockwise, in a fixed order; it
// returns false to stop, and bisect then returns false too.
// Conformity rests on two facts: the split point 0.5 * (a + b) is symmetric in a and b, and an edge
// is split exactly when its own length exceeds max_edge (a shorter edge is never the longest of a
// triangle that still has an edge over the bound).
template <typename Emit>
bool bisect(const SubTriangle& whole, double max_edge, std::vector<SubTriangle>& stack,
            Emit&& emit) {
  stack.clear();
  stack.push_back(whole);
  while (!stack.empty()) {
    const SubTriangle piece = stack.back();
    stack.pop_back();
    int longest = 0;
    double longest_squared = -1.0;
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3 edge = piece.position[(e + 1) % 3] - piece.position[e];
      const double squared = glm::dot(edge, edge);
      if (squared > longest_squared) {  // ties go to the lowest corner index
        longest_squared = squared;
        longest = e;
      }
    }
    if (std::sqrt(longest_squared) <= max_edge) {
      if (!emit(piece)) return false;
      continue;
    }
    // The second half goes on top, so the first is emitted first.
    const std::array<SubTriangle, 2> halves = split_edge(piece, longest);
    stack.push_back(halves[1]);
    stack.push_back(halves[0]);
  }
  return true;
}

struct SourceTriangle {
  SubTriangle whole;
  glm::dvec3 cross;  // of the edges from corner 0; its length is twice the area
};

SourceTriangle source_triangle(const Scene& scene, std::size_t t) {
  const glm::dvec3* corner = &scene.corner_position[3 * t];
  return {
      {{corner[0], corner[1], corner[2]}, {glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(0, 1)}},
      glm::cross(corner[1] - corner[0], corner[2] - corner[0])};
}

// Zero-area triangles have no front side and carry no light; they are left out.
bool is_degenerate(const SourceTriangle& triangle) {
  return !(glm::length(triangle.cross) > 0.0);
}

void check_scene(const Scene& scene) {
  const std::size_t corners = 3 * scene.triangle_count();
  if (scene.corner_position.size() != corners) {
    throw InputError("scene has " + std::to_string(scene.corner_position.size()) +
                     " triangle corners for " + std::to_string(scene.triangle_count()) +
                     " triangles");
  }
  for (const std::vector<glm::dvec2>* uv :
       {&scene.corner_base_color_uv, &scene.corner_emissive_uv, &scene.corner_transmission_uv}) {
    if (!uv->empty() && uv->size() != corners) {
      throw InputError("scene has " + std::to_string(uv->size()) + " texture coordinates for " +
                       std::to_string(corners) + " triangle corners");
    }
    for (const glm::dvec2& coordinate : *uv) {
      if (!std::isfinite(coordinate.x) || !std::isfinite(coordinate.y)) {
        throw InputError("scene has a texture coordinate that is not a finite number");
      }
    }
  }
  if (!scene.corner_color.empty() && scene.corner_color.size() != corners) {
    throw InputError("scene has " + std::to_string(scene.corner_color.size()) +
                     " vertex colours for " + std::to_string(corners) + " triangle corners");
  }
  for (const glm::dvec3& color : scene.corner_color) {
    if (!(glm::all(glm::greaterThanEqual(color, glm::dvec3(0.0))) &&
          glm::all(glm::lessThanEqual(color, glm::dvec3(1.0))))) {
      throw InputError("scene has a vertex colour outside [0, 1]");
    }
  }
  if (!scene.corner_alpha.empty() && scene.corner_alpha.size() != corners) {
    throw InputError("scene has " + std::to_string(scene.corner_alpha.size()) +
                     " vertex alphas for " + std::to_string(corners) + " triangle corners");
  }
  for (const double alpha : scene.corner_alpha) {
    if (!(alpha >= 0.0 && alpha <= 1.0))
      throw InputError("scene has a vertex alpha outside [0, 1]");
  }
  for (const glm::dvec3& position : scene.corner_position) {
    if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) {
      throw InputError("scene has a vertex position that is not a finite number");
    }
  }
  for (std::uint32_t material : scene.triangle_material) {
    if (material >= scene.materials.size()) {
      throw InputError("scene has a triangle with material " + std::to_string(material) +
                       " but only " + std::to_string(scene.materials.size()) + " materials");
    }
  }
  for (const Material& material : scene.materials) {
    if (material.corner_coverage && scene.corner_alpha.empty()) {
      throw InputError("material '" + material.name +
                       "' takes its coverage from vertex alphas but the scene has none");
    }
    for (int texture : {material.base_color_texture, material.emissive_texture,
                        material.coverage_texture, material.transmission_texture}) {
      if (texture >= static_cast<int>(scene.textures.size())) {
        throw InputError("material '" + material.name + "' uses texture " +
                         std::to_string(texture) + " but the scene has only " +
                         std::to_string(scene.textures.size()));
      }
    }
  }
}

void check_precision(const Scene& scene, double max_edge) {
  double largest_coordinate = 0.0;
  for (const glm::dvec3& position : scene.corner_position) {
    largest_coordinate = std::max(
        {largest_coordinate, std::abs(position.x), std::abs(position.y), std::abs(position.z)});
  }
  if (max_edge < smallest_relative_max_edge * largest_coordinate) {
    throw InputError("max edge " + to_text(max_edge) +
                     " is below the precision of the scene's coordinates (up to " +
                     to_text(largest_coordinate) + "); use a larger --max-edge");
  }
}

double total_area(const Scene& scene) {
  double sum = 0.0;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    sum += 0.5 * glm::length(source_triangle(scene, t).cross);
  }
  return sum;
}

struct ElementLimit {
  std::size_t count;
  std::uint64_t memory_bytes;  // what the count was derived from
};

ElementLimit element_limit(const MeshingOptions& options) {
  const std::uint64_t memory =
      options.memory_bytes != 0 ? options.memory_bytes : physical_memory_bytes() / 4 * 3;
  return {memory != 0 ? element_count_limit(memory) : kUnknownMemoryLimit, memory};
}

std::string gibibytes(std::uint64_t bytes) {
  return to_text(static_cast<double>(bytes) / static_cast<double>(1ull << 30)) + " GiB";
}

[[noreturn]] void refuse_element_count(const Scene& scene, double max_edge,
                                       const std::string& how_many, const ElementLimit& limit) {
  const std::string why = limit.memory_bytes != 0 && limit.count < kIdLimit
                              ? " for " + gibibytes(limit.memory_bytes) + " of memory at about " +
                                    std::to_string(kBytesPerElement) + " bytes an element"
                              : "";
  throw InputError("--max-edge " + to_text(max_edge) + " would make " + how_many +
                   " elements, past the limit of " + std::to_string(limit.count) + why +
                   "; use a larger --max-edge (the default for this scene is " +
                   to_text(default_max_edge(scene)) + ")");
}

// Runs the bisection without building anything, so that the arrays can be sized exactly. No
// formula gives the count: bisection keeps a needle's shape, so a long thin triangle makes far
// more elements than its area suggests. Past the limit counting stops and extrapolates from the
// share of the scene's area counted by then; an area so large that even equilateral elements
// would pass the limit is refused without counting.
std::size_t count_elements(const Scene& scene, double max_edge, const ElementLimit& limit,
                           std::vector<SubTriangle>& stack) {
  const double area_total = total_area(scene);
  const double largest_element_area = std::sqrt(3.0) / 4.0 * max_edge * max_edge;
  if (area_total > largest_element_area * static_cast<double>(limit.count)) {
    refuse_element_count(scene, max_edge, "at least " + to_text(area_total / largest_element_area),
                         limit);
  }
  std::size_t count = 0;
  double area_counted = 0.0;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const SourceTriangle triangle = source_triangle(scene, t);
    if (is_degenerate(triangle)) continue;
    const double area = 0.5 * glm::length(triangle.cross);
    const bool within_limit =
        bisect(triangle.whole, max_edge, stack, [&](const SubTriangle& piece) {
          area_counted += area * share_of_source(piece);
          return ++count <= limit.count;
        });
    if (!within_limit) {
      refuse_element_count(scene, max_edge, "about " + to_text(count * (area_total / area_counted)),
                           limit);
    }
  }
  return count;
}

double resolve_max_edge(const Scene& scene, const MeshingOptions& options) {
  if (options.max_edge == 0.0) return default_max_edge(scene);
  if (!std::isfinite(options.max_edge) || options.max_edge < 0.0) {
    throw InputError("max edge must be a positive finite length, not " + to_text(options.max_edge) +
                     " (use --max-edge with a value > 0)");
  }
  return options.max_edge;
}

}  // namespace

void use_elements_as_patches(ElementMesh& mesh) {
  const std::size_t count = mesh.element_count();
  mesh.patch_area = mesh.area;
  mesh.patch_normal = mesh.normal;
  mesh.patch_centroid = mesh.centroid;
  mesh.patch_corners.resize(count);
  mesh.patch_first_element.resize(count + 1);
  mesh.element_patch.resize(count);
  for (std::uint32_t e = 0; e < count; ++e) {
    if (!mesh.element_vertices.empty()) {
      for (int k = 0; k < 3; ++k) mesh.patch_corners[e][k] = mesh.corner(e, k);
    }
    mesh.patch_first_element[e] = e;
    mesh.element_patch[e] = e;
  }
  mesh.patch_first_element[count] = static_cast<std::uint32_t>(count);
  mesh.patch_max_edge = mesh.max_edge;
}

void share_within_groups(const ElementMesh& mesh, std::span<glm::dvec3> per_side) {
  if (!mesh.grouped()) return;
  for (int back = 0; back <= int(mesh.two_sided()); ++back) {
    for (std::uint32_t g = 0; g < mesh.group_count(); ++g) {
      const std::uint32_t first = mesh.group_first_element[g];
      const std::uint32_t last = mesh.group_first_element[g + 1];
      if (last - first < 2 || (back && mesh.side_of(first, true) == ElementMesh::kNoBack)) continue;
      glm::dvec3 sum(0.0);
      double area = 0.0;
      for (std::uint32_t e = first; e < last; ++e) {
        sum += mesh.area[e] * per_side[mesh.side_of(e, back != 0)];
        area += mesh.area[e];
      }
      const glm::dvec3 mean = area > 0.0 ? sum / area : glm::dvec3(0.0);
      for (std::uint32_t e = first; e < last; ++e) per_side[mesh.side_of(e, back != 0)] = mean;
    }
  }
}

void assign_groups(ElementMesh& mesh, std::vector<std::uint32_t> first) {
  mesh.group_first_element.clear();
  mesh.element_group.clear();
  if (first.empty() || first.size() >= mesh.element_count() + 1) return;  // none, or all alone
  mesh.element_group.resize(mesh.element_count());
  for (std::uint32_t g = 0; g + 1 < first.size(); ++g) {
    for (std::uint32_t e = first[g]; e < first[g + 1]; ++e) mesh.element_group[e] = g;
  }
  mesh.group_first_element = std::move(first);
}

void assign_sides(ElementMesh& mesh, std::span<const Material> materials) {
  auto two_sided = [&](std::uint32_t element) {
    const std::uint32_t m = mesh.element_material[element];
    return m < materials.size() && materials[m].double_sided;
  };
  mesh.back_element.clear();
  mesh.element_back.clear();
  mesh.back_patch.clear();
  mesh.patch_back.clear();
  for (std::uint32_t e = 0; e < mesh.element_count(); ++e) {
    if (two_sided(e)) mesh.back_element.push_back(e);
  }
  if (mesh.back_element.empty()) return;
  mesh.element_back.assign(mesh.element_count(), ElementMesh::kNoBack);
  for (std::uint32_t k = 0; k < mesh.back_element.size(); ++k) {
    mesh.element_back[mesh.back_element[k]] = k;
  }
  mesh.patch_back.assign(mesh.patch_count(), ElementMesh::kNoBack);
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    if (!two_sided(mesh.patch_first_element[p])) continue;
    mesh.patch_back[p] = static_cast<std::uint32_t>(mesh.back_patch.size());
    mesh.back_patch.push_back(p);
  }
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
}

std::size_t element_count_limit(std::uint64_t memory_bytes) {
  return static_cast<std::size_t>(
      std::min<std::uint64_t>(memory_bytes / kBytesPerElement, kIdLimit));
}

double default_max_edge(const Scene& scene) {
  return scene.bounds().diagonal() / 16.0;
}

ElementMesh mesh_scene(const Scene& scene, const MeshingOptions& options) {
  check_scene(scene);
  if (!(options.crease_angle_degrees >= 0.0 && options.crease_angle_degrees <= 180.0)) {
    throw InputError("crease angle must be between 0 and 180 degrees, not " +
                     to_text(options.crease_angle_degrees));
  }
  ElementMesh mesh;
  mesh.max_edge = resolve_max_edge(scene, options);
  if (mesh.max_edge == 0.0) return mesh;  // no extent, so no triangle with an area
  check_precision(scene, mesh.max_edge);

  std::vector<SubTriangle> stack;
  ElementAppender appender(scene, mesh, options.crease_angle_degrees,
                           count_elements(scene, mesh.max_edge, element_limit(options), stack));
  const double patch_bound = options.patch_max_edge > 0.0
                                 ? options.patch_max_edge
                                 : std::max(options.patch_edge_ratio, 0.0) * mesh.max_edge;
  mesh.patch_max_edge = std::max(patch_bound, mesh.max_edge);
  std::vector<SubTriangle> patch_stack;
  for (std::size_t t = 0; t < scene.triangle_count(); ++t) {
    const SourceTriangle triangle = source_triangle(scene, t);
    if (is_degenerate(triangle)) continue;
    const double source_area = 0.5 * glm::length(triangle.cross);
    const glm::dvec3 normal = glm::normalize(triangle.cross);
    // Bisecting to the patch bound and then each patch to the element bound gives exactly the
    // elements (and their order) of bisecting to the element bound at once: the same splits
    // happen, depth first either way. So patches never cost the mesh its conformity.
    bisect(triangle.whole, mesh.patch_max_edge, patch_stack, [&](const SubTriangle& patch) {
      const auto patch_index = static_cast<std::uint32_t>(mesh.patch_area.size());
      mesh.patch_first_element.push_back(static_cast<std::uint32_t>(mesh.area.size()));
      mesh.patch_area.push_back(source_area * share_of_source(patch));
      mesh.patch_normal.push_back(normal);
      mesh.patch_centroid.push_back((patch.position[0] + patch.position[1] + patch.position[2]) /
                                    3.0);
      mesh.patch_corners.push_back(patch.position);
      bisect(patch, mesh.max_edge, stack, [&](const SubTriangle& piece) {
        appender.add(t, piece, patch_index);
        return true;
      });
      return true;
    });
  }
  mesh.patch_first_element.push_back(static_cast<std::uint32_t>(mesh.area.size()));
  appender.finish();
  if (options.gather_patches) gather_patches(mesh, options.group_elements);
  assign_sides(mesh, scene.materials);
  move_centres_out_of_solids(mesh);
  assign_closed_solids(mesh);
  return mesh;
}

void move_centres_out_of_solids(ElementMesh& mesh) {
  // A patch across the edge of a box standing on it may have its centre under the box: a
  // hemicube there sees the box's inside, and the patch's light stays in it (on the Cornell box,
  // the floor beside the blocks came out a fifth too dark). Patches cut from one triangle with
  // no back are looked at; a gathered one's centre is its elements' mean.
  std::vector<std::uint32_t> patches;
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    const bool one_sided = mesh.patch_back.empty() || mesh.patch_back[p] == ElementMesh::kNoBack;
    if (!mesh.gathered(p) && one_sided) patches.push_back(p);
  }
  if (patches.empty()) return;
  const Bvh bvh(mesh);
  // The centre and six points about it, well inside a triangle, as barycentric weights.
  constexpr double kSixth = 1.0 / 6.0, kFiveTwelfths = 5.0 / 12.0;
  constexpr std::array<glm::dvec3, 7> kPoints{glm::dvec3(1.0 / 3.0),
                                              glm::dvec3(4.0 * kSixth, kSixth, kSixth),
                                              glm::dvec3(kSixth, 4.0 * kSixth, kSixth),
                                              glm::dvec3(kSixth, kSixth, 4.0 * kSixth),
                                              glm::dvec3(kSixth, kFiveTwelfths, kFiveTwelfths),
                                              glm::dvec3(kFiveTwelfths, kSixth, kFiveTwelfths),
                                              glm::dvec3(kFiveTwelfths, kFiveTwelfths, kSixth)};
  for (const std::uint32_t p : patches) {
    const double lift = 1e-5 * std::sqrt(mesh.patch_area[p]);  // clear of a face pressed on it
    const glm::dvec3 centre = mesh.patch_centroid[p];
    if (!inside_a_solid(bvh, mesh, centre, mesh.patch_normal[p], lift)) continue;
    // The point of its elements nearest the old centre that is in the open: its elements'
    // centres and points about them.
    double nearest = INFINITY;
    for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1]; ++e) {
      for (const glm::dvec3& weights : kPoints) {
        const glm::dvec3 point = weights.x * mesh.corner(e, 0) + weights.y * mesh.corner(e, 1) +
                                 weights.z * mesh.corner(e, 2);
        const double distance = glm::length(point - centre);
        if (distance < nearest && !inside_a_solid(bvh, mesh, point, mesh.normal[e], lift)) {
          nearest = distance;
          mesh.patch_centroid[p] = point;
        }
      }
    }
  }
}

}  // namespace rad
