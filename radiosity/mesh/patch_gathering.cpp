#include "radiosity/mesh/patch_gathering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "radiosity/mesh/box.h"
#include "radiosity/mesh/closest_point.h"
#include "radiosity/mesh/element_builder.h"

namespace rad {

namespace {

// Per scene triangle (up to the last one the elements come from), how many of `count` units
// (patches, or elements) come from it; source(unit) is a unit's scene triangle.
template <typename Source>
std::vector<std::uint32_t> units_per_triangle(const ElementMesh& mesh, std::size_t count,
                                              Source&& source) {
  std::uint32_t last_triangle = 0;
  for (std::uint32_t t : mesh.element_source_triangle) last_triangle = std::max(last_triangle, t);
  std::vector<std::uint32_t> units(std::size_t(last_triangle) + 1, 0);
  for (std::size_t u = 0; u < count; ++u) ++units[source(u)];
  return units;
}

// The patches worth gathering: a whole scene triangle each (its only patch) that emits nothing.
// Emitters stay as they are: their first shots are the direct light, where the place a
// hemicube stands shows most.
std::vector<bool> gatherable_patches(const ElementMesh& mesh) {
  auto source = [&](std::size_t patch) {
    return mesh.element_source_triangle[mesh.patch_first_element[patch]];
  };
  const std::vector<std::uint32_t> patches_of_triangle =
      units_per_triangle(mesh, mesh.patch_count(), source);
  std::vector<bool> gatherable(mesh.patch_count());
  for (std::size_t p = 0; p < mesh.patch_count(); ++p) {
    gatherable[p] = patches_of_triangle[source(p)] == 1;
    for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1]; ++e) {
      if (mesh.emission[e] != glm::dvec3(0.0)) gatherable[p] = false;
    }
  }
  return gatherable;
}

std::vector<Box> patch_boxes(const ElementMesh& mesh) {
  std::vector<Box> boxes(mesh.patch_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (std::uint32_t v : mesh.element_vertices[e]) {
      boxes[mesh.element_patch[e]].grow(mesh.vertex_position[v]);
    }
  }
  return boxes;
}

// Groups of units (patches, or elements), each the units in the order they joined, the first its
// seed.
struct Groups {
  std::vector<std::uint32_t> members;  // unit ids, group after group
  std::vector<std::uint32_t> first;    // group g is members[first[g] .. first[g + 1])
  std::size_t count() const { return first.size() - 1; }
};

// Grows one group from each seed not yet taken, in order: a seed that can gather takes in,
// breadth first, every unit next to the group (for_each_neighbour(unit, visit) visits them) that
// can gather, that joins(seed, unit) accepts, and that keeps the group's box within `bound`
// across; a seed that cannot gather is a group of its own. Leaves first's closing entry to the
// caller, who may grow more groups into the same list.
template <typename CanGather, typename Joins, typename ForEachNeighbour>
void grow_groups(std::span<const std::uint32_t> seeds, std::span<const Box> boxes, double bound,
                 std::vector<bool>& taken, Groups& groups, CanGather&& can_gather, Joins&& joins,
                 ForEachNeighbour&& for_each_neighbour) {
  for (const std::uint32_t seed : seeds) {
    if (taken[seed]) continue;
    groups.first.push_back(static_cast<std::uint32_t>(groups.members.size()));
    groups.members.push_back(seed);
    taken[seed] = true;
    if (!can_gather(seed)) continue;
    Box box = boxes[seed];
    auto take_in = [&](std::uint32_t candidate) {
      if (taken[candidate] || !can_gather(candidate) || !joins(seed, candidate)) return;
      Box grown = box;
      grown.grow(boxes[candidate]);
      if (grown.diagonal() > bound) return;
      box = grown;
      taken[candidate] = true;
      groups.members.push_back(candidate);
    };
    // Breadth first: the members list is the queue.
    for (std::size_t next = groups.first.back(); next < groups.members.size(); ++next) {
      for_each_neighbour(groups.members[next], take_in);
    }
  }
}

// Calls visit(element) for every element that shares a welded vertex with `element` (welded
// vertices join one material across soft edges only).
template <typename Visit>
void for_each_element_neighbour(const ElementMesh& mesh, std::uint32_t element, Visit&& visit) {
  for (std::uint32_t v : mesh.element_vertices[element]) {
    for (std::uint32_t k = mesh.vertex_element_offset[v]; k < mesh.vertex_element_offset[v + 1];
         ++k) {
      visit(mesh.vertex_elements[k]);
    }
  }
}

// The patches' groups: whole-triangle patches that share a vertex, in one material, within the
// angle of the seed's normal and the patch bound across. Of a single-level mesh (each patch one
// element), within the element bound and the element groups' angle, and not through glass: each
// gathered patch is then one element group.
Groups grow_patch_groups(const ElementMesh& mesh, bool single_level) {
  std::vector<bool> gatherable = gatherable_patches(mesh);
  if (single_level) {
    for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
      if (mesh.transmissive(mesh.patch_first_element[p])) gatherable[p] = false;
    }
  }
  const std::vector<Box> boxes = patch_boxes(mesh);
  const double smallest_cosine =
      std::cos(glm::radians(single_level ? kGroupAngleDegrees : kGatherAngleDegrees));
  std::vector<std::uint32_t> seeds(mesh.patch_count());
  for (std::uint32_t p = 0; p < seeds.size(); ++p) seeds[p] = p;
  std::vector<bool> taken(mesh.patch_count(), false);
  Groups groups;
  auto material = [&](std::uint32_t patch) {
    return mesh.element_material[mesh.patch_first_element[patch]];
  };
  grow_groups(
      seeds, boxes, single_level ? mesh.max_edge : mesh.patch_max_edge, taken, groups,
      [&](std::uint32_t patch) { return bool(gatherable[patch]); },
      [&](std::uint32_t seed, std::uint32_t patch) {
        return material(patch) == material(seed) &&
               glm::dot(mesh.patch_normal[patch], mesh.patch_normal[seed]) >= smallest_cosine;
      },
      [&](std::uint32_t patch, auto&& visit) {
        for (std::uint32_t e = mesh.patch_first_element[patch];
             e < mesh.patch_first_element[patch + 1]; ++e) {
          for_each_element_neighbour(mesh, e,
                                     [&](std::uint32_t n) { visit(mesh.element_patch[n]); });
        }
      });
  groups.first.push_back(static_cast<std::uint32_t>(groups.members.size()));
  return groups;
}

// The elements worth grouping: each a whole scene triangle (its only element) that neither emits
// nor lets light through.
std::vector<bool> groupable_elements(const ElementMesh& mesh) {
  const std::vector<std::uint32_t> elements_of_triangle = units_per_triangle(
      mesh, mesh.element_count(), [&](std::size_t e) { return mesh.element_source_triangle[e]; });
  std::vector<bool> groupable(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    groupable[e] = elements_of_triangle[mesh.element_source_triangle[e]] == 1 &&
                   mesh.emission[e] == glm::dvec3(0.0) && !mesh.transmissive(e);
  }
  return groupable;
}

// The elements of each gathered patch in groups within the element bound across, within the
// angle of their seed's normal; `order` holds the elements patch after patch (patch_first's runs)
// and is reordered group after group within each patch. Returns the groups' first positions in
// `order`, and the closing one.
std::vector<std::uint32_t> group_patch_elements(const ElementMesh& mesh,
                                                std::span<const std::uint32_t> patch_first,
                                                std::vector<std::uint32_t>& order) {
  const std::vector<bool> groupable = groupable_elements(mesh);
  std::vector<Box> boxes(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    for (std::uint32_t v : mesh.element_vertices[e]) boxes[e].grow(mesh.vertex_position[v]);
  }
  std::vector<std::uint32_t> new_patch(mesh.element_count());
  for (std::uint32_t p = 0; p + 1 < patch_first.size(); ++p) {
    for (std::uint32_t k = patch_first[p]; k < patch_first[p + 1]; ++k) new_patch[order[k]] = p;
  }
  const double smallest_cosine = std::cos(glm::radians(kGroupAngleDegrees));
  std::vector<bool> taken(mesh.element_count(), false);
  Groups groups;
  for (std::uint32_t p = 0; p + 1 < patch_first.size(); ++p) {
    const auto run = std::span(order).subspan(patch_first[p], patch_first[p + 1] - patch_first[p]);
    grow_groups(
        run, boxes, mesh.max_edge, taken, groups,
        [&](std::uint32_t e) { return run.size() > 1 && bool(groupable[e]); },
        [&](std::uint32_t seed, std::uint32_t e) {
          return new_patch[e] == p &&
                 glm::dot(mesh.normal[e], mesh.normal[seed]) >= smallest_cosine;
        },
        [&](std::uint32_t e, auto&& visit) { for_each_element_neighbour(mesh, e, visit); });
  }
  groups.first.push_back(static_cast<std::uint32_t>(groups.members.size()));
  // Each patch's run holds exactly its groups, so the members are the new order.
  order = std::move(groups.members);
  return std::move(groups.first);
}

template <typename T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  if (values.empty()) return;
  std::vector<T> permuted;
  permuted.reserve(order.size());
  for (std::uint32_t old : order) permuted.push_back(values[old]);
  values.swap(permuted);
}

}  // namespace

void gather_patches(ElementMesh& mesh, bool group_elements) {
  // Every element its own patch was asked for (a patch bound not above the element bound). Where
  // triangles are smaller than an element, that patch and that element are a group of them, or
  // with the groups off, one triangle.
  const bool single_level = !(mesh.patch_max_edge > mesh.max_edge);
  if (single_level && !group_elements) return;
  const Groups groups = grow_patch_groups(mesh, single_level);
  if (groups.count() == mesh.patch_count()) return;  // nothing to gather

  // The elements in their new order: group after group, each member patch's run in turn.
  std::vector<std::uint32_t> order;
  order.reserve(mesh.element_count());
  ElementMesh patches;  // the new patch arrays
  for (std::size_t g = 0; g < groups.count(); ++g) {
    patches.patch_first_element.push_back(static_cast<std::uint32_t>(order.size()));
    for (std::uint32_t k = groups.first[g]; k < groups.first[g + 1]; ++k) {
      const std::uint32_t patch = groups.members[k];
      for (std::uint32_t e = mesh.patch_first_element[patch];
           e < mesh.patch_first_element[patch + 1]; ++e) {
        order.push_back(e);
      }
    }
  }
  patches.patch_first_element.push_back(static_cast<std::uint32_t>(order.size()));

  for (std::size_t g = 0; g < groups.count(); ++g) {
    const std::uint32_t seed = groups.members[groups.first[g]];
    if (groups.first[g + 1] - groups.first[g] == 1) {
      patches.patch_area.push_back(mesh.patch_area[seed]);
      patches.patch_normal.push_back(mesh.patch_normal[seed]);
      patches.patch_centroid.push_back(mesh.patch_centroid[seed]);
      patches.patch_corners.push_back(mesh.patch_corners[seed]);
      patches.patch_gathered.push_back(0);
      continue;
    }
    double area = 0.0;
    glm::dvec3 normal(0.0), centre(0.0);
    const std::uint32_t first = patches.patch_first_element[g];
    const std::uint32_t last = patches.patch_first_element[g + 1];
    for (std::uint32_t k = first; k < last; ++k) {
      const std::uint32_t e = order[k];
      area += mesh.area[e];
      normal += mesh.area[e] * mesh.normal[e];
      centre += mesh.area[e] * mesh.centroid[e];
    }
    centre /= area;
    std::uint32_t nearest = order[first];
    for (std::uint32_t k = first; k < last; ++k) {
      const glm::dvec3 offset = mesh.centroid[order[k]] - centre;
      const glm::dvec3 best = mesh.centroid[nearest] - centre;
      if (glm::dot(offset, offset) < glm::dot(best, best)) nearest = order[k];
    }
    // The centre itself where it lies on the patch; on a curve it lies off the surface (inside
    // a convex one), and over a gap of a patch that is not convex, so it goes to the nearest
    // point of the element nearest it. On that element's plane but off the element, it could
    // lie inside the solid that a dent of the surface bounds, and shoot into it (6% of a lumpy
    // sculpt's patches did).
    const glm::dvec3 on_surface = closest_point_on_triangle(
        centre, mesh.corner(nearest, 0), mesh.corner(nearest, 1), mesh.corner(nearest, 2));
    patches.patch_area.push_back(area);
    patches.patch_normal.push_back(glm::normalize(normal));
    patches.patch_centroid.push_back(on_surface);
    patches.patch_corners.push_back(
        {mesh.corner(nearest, 0), mesh.corner(nearest, 1), mesh.corner(nearest, 2)});
    patches.patch_gathered.push_back(1);
  }

  std::vector<std::uint32_t> group_first;
  if (single_level) {
    group_first = patches.patch_first_element;
  } else if (group_elements) {
    group_first = group_patch_elements(mesh, patches.patch_first_element, order);
  }

  permute(mesh.area, order);
  permute(mesh.normal, order);
  permute(mesh.centroid, order);
  permute(mesh.reflectance, order);
  permute(mesh.emission, order);
  if (!mesh.transmittance.empty()) permute(mesh.transmittance, order);
  permute(mesh.element_vertices, order);
  permute(mesh.element_material, order);
  permute(mesh.element_source_triangle, order);
  permute(mesh.element_weights, order);
  mesh.patch_area = std::move(patches.patch_area);
  mesh.patch_normal = std::move(patches.patch_normal);
  mesh.patch_centroid = std::move(patches.patch_centroid);
  mesh.patch_corners = std::move(patches.patch_corners);
  mesh.patch_gathered = std::move(patches.patch_gathered);
  mesh.patch_first_element = std::move(patches.patch_first_element);
  for (std::uint32_t p = 0; p < mesh.patch_count(); ++p) {
    for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1]; ++e) {
      mesh.element_patch[e] = p;
    }
  }
  assign_groups(mesh, std::move(group_first));
  build_vertex_adjacency(mesh);
}

}  // namespace rad
