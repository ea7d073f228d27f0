#include "radiosity/form_factors/near_field.h"

#include <algorithm>

#include "radiosity/common/thread_shares.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/box.h"

namespace rad {

NearFieldCorrection::NearFieldCorrection(const ElementMesh& mesh, FormFactorSource& inner,
                                         double reach, const SetupProgress& progress, int threads)
    : mesh_(mesh),
      inner_(inner),
      traits_(inner.traits()),
      reach_(reach),
      coincident_(find_coincident_faces(mesh, progress)),
      known_(mesh.shooter_count()),
      trees_(mesh.patch_count()),
      thread_count_(thread_count(threads)) {
  auto longest = [](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    return std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  };
  longest_edge_.resize(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    longest_edge_[e] = longest(mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2));
  }
  // A gathered patch's size is its extent, the diagonal of its elements' bounding box.
  patch_longest_edge_.resize(mesh.patch_count());
  for (std::size_t p = 0; p < mesh.patch_count(); ++p) {
    if (!mesh.gathered(p)) {
      const auto& corners = mesh.patch_corners[p];
      patch_longest_edge_[p] = longest(corners[0], corners[1], corners[2]);
      continue;
    }
    Box box;
    for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1]; ++e) {
      for (int k = 0; k < 3; ++k) box.grow(mesh.corner(e, k));
    }
    patch_longest_edge_[p] = box.diagonal();
  }
}

NearFieldCorrection::~NearFieldCorrection() = default;

void NearFieldCorrection::do_compute_rows(std::span<const std::uint32_t> shooters,
                                          std::span<FormFactorRow> rows,
                                          std::span<const double> importance) {
  inner_.compute_rows(shooters, rows, importance);
  // A row's correction reads the mesh and what is known of its own shooter, and writes its row
  // and its shooter's known pairs: rows of different shooters can be corrected at once. They are
  // dealt out in turn (row k to share k mod n), so that the costly ones (gathered patches, with
  // thousands of near receivers) spread over the threads; each row is the same whatever n.
  // Two rows of one shooter would both add to its known pairs. No caller asks for that (a
  // solver's batch takes each shooter off its queue once), but the interface does not forbid it:
  // such a batch is corrected on this thread alone, row after row.
  std::size_t shares = std::min<std::size_t>(thread_count_, shooters.size());
  if (shares > 1) {
    distinct_.assign(shooters.begin(), shooters.end());
    std::sort(distinct_.begin(), distinct_.end());
    if (std::adjacent_find(distinct_.begin(), distinct_.end()) != distinct_.end()) shares = 1;
  }
  // The front and the back of a gathered patch share its tree, and may be in one batch: made
  // first, so that the shares only read it.
  make_trees(shooters);
  if (scratch_.size() < shares) scratch_.resize(shares);
  run_shares(static_cast<unsigned>(shares), [&](unsigned share) {
    for (std::size_t k = share; k < shooters.size(); k += shares) {
      correct(shooters[k], rows[k], scratch_[share]);
    }
  });
  for (Scratch& scratch : scratch_) {
    exact_pairs_ += scratch.exact_pairs;
    scratch.exact_pairs = 0;
  }
}

void NearFieldCorrection::make_trees(std::span<const std::uint32_t> shooters) {
  // Made at a gathered patch's first shot rather than at its first near receiver: its reach is
  // its whole extent, so it all but always has near receivers, and its tree is made once either
  // way.
  for (const std::uint32_t shooter : shooters) {
    const std::uint32_t patch = mesh_.shooter_patch(shooter);
    if (mesh_.gathered(patch) && !trees_[patch]) {
      trees_[patch] = std::make_unique<GatheredPatchTree>(mesh_, patch);
    }
  }
}

void NearFieldCorrection::correct(std::uint32_t shooter, FormFactorRow& row, Scratch& scratch) {
  // What the source saw of a sealed element went through a crack at its contact with the
  // surface pressed against it; the light stops at that surface.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    if (coincident_.sealed[row.receivers[k]]) continue;
    row.receivers[kept] = row.receivers[k];
    if (!row.tint.empty()) row.tint[kept] = row.tint[k];
    row.factors[kept++] = row.factors[k];
  }
  row.receivers.resize(kept);
  row.factors.resize(kept);
  if (!row.tint.empty()) row.tint.resize(kept);

  // The source's row sum is what it measured of light leaving the shooter that lands anywhere;
  // near receivers get their exact share of it and the far ones share the rest as measured.
  // Receivers are sides, shooters a patch's front or back (element_mesh.h); nearness is the
  // elements' and the patch's.
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const glm::dvec3 centre = mesh_.patch_centroid[patch];
  double total = 0.0, near_measured = 0.0, near_exact = 0.0;
  scratch.near.clear();
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    const std::uint32_t receiver = mesh_.side_element(row.receivers[k]);
    total += row.factors[k];
    const double reach = reach_ * (patch_longest_edge_[patch] + longest_edge_[receiver]);
    const glm::dvec3 offset = mesh_.centroid[receiver] - centre;
    if (glm::dot(offset, offset) < reach * reach) {
      near_measured += row.factors[k];
      row.factors[k] = near_factor(shooter, row.receivers[k], row.factors[k], scratch);
      near_exact += row.factors[k];
      scratch.near.push_back(k);
    }
  }
  if (!scratch.new_pairs.empty()) {
    std::vector<Known>& known = known_[shooter];
    const std::size_t old_size = known.size();
    known.insert(known.end(), scratch.new_pairs.begin(), scratch.new_pairs.end());
    scratch.new_pairs.clear();
    auto by_receiver = [](const Known& a, const Known& b) { return a.receiver < b.receiver; };
    std::sort(known.begin() + static_cast<std::ptrdiff_t>(old_size), known.end(), by_receiver);
    std::inplace_merge(known.begin(), known.begin() + static_cast<std::ptrdiff_t>(old_size),
                       known.end(), by_receiver);
  }
  const double far_measured = total - near_measured;
  if (scratch.near.empty() || far_measured <= 0.0) return;
  const double far_scale = std::max(0.0, total - near_exact) / far_measured;
  std::size_t next_near = 0;
  for (std::size_t k = 0; k < row.receivers.size(); ++k) {
    if (next_near < scratch.near.size() && scratch.near[next_near] == k) {
      ++next_near;
    } else {
      row.factors[k] *= far_scale;
    }
  }
}

double NearFieldCorrection::near_factor(std::uint32_t shooter, std::uint32_t receiver,
                                        double measured, Scratch& scratch) const {
  // The exact factor knows nothing of what lies between; the hemicube does. Its measure over
  // what it would have measured with nothing in the way (the point-to-area factor from its eye)
  // is the part of the receiver it saw: a receiver partly hidden, or sharing its pixels with a
  // coplanar face over it, gets that part of its exact factor. A receiver seen nearly whole gets
  // all of it, so that aliasing does not cost unoccluded pairs their reciprocity.
  const Known known = exact(shooter, receiver, scratch);
  if (known.from_point > kResolvedPixels * traits_.pixel_factor) {
    const double seen = measured / known.from_point;
    return seen >= kSeenWhole ? known.exact : known.exact * seen;
  }
  // Too small in the hemicube for its measure to say: all of its factor, but what it shares
  // with a face over or under it only half, the other face getting the other half.
  return coincident_.own_share[receiver] * known.exact;
}

namespace {

// The same, and 0 unless the receiver (its centroid and normal) faces the point.
double point_to_facing_triangle(glm::dvec3 point, glm::dvec3 normal, const Triangle& to,
                                glm::dvec3 to_centroid, glm::dvec3 to_normal) {
  return glm::dot(to_normal, point - to_centroid) > 0.0 ? point_to_triangle_above(point, normal, to)
                                                        : 0.0;
}

}  // namespace

double NearFieldCorrection::exact_factor(std::uint32_t shooter, const Triangle& to,
                                         std::uint32_t receiver) const {
  // A patch's back shoots from the same surface along the other normal.
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const double facing = mesh_.is_back_shooter(shooter) ? -1.0 : 1.0;
  const glm::dvec3 receiver_normal = mesh_.side_normal(receiver);
  if (!mesh_.gathered(patch)) {
    const auto& corners = mesh_.patch_corners[patch];
    return triangle_form_factor(Triangle{corners[0], corners[1], corners[2]},
                                mesh_.shooter_normal(shooter), to, receiver_normal);
  }
  // A gathered patch is the union of its elements: A_P F(P -> j) = sum over them of A_e F(e -> j).
  // Its elements are small, so each one's factor is its centre's, point to area, except where
  // the receiver is near enough for that to be off (the same reach as for a whole patch); far
  // clusters of them count as one point each (gathered_patch_tree.h).
  const std::uint32_t receiver_element = mesh_.side_element(receiver);
  const glm::dvec3 receiver_centroid = mesh_.centroid[receiver_element];
  const double receiver_edge = longest_edge_[receiver_element];
  auto from_point = [&](glm::dvec3 point, glm::dvec3 normal) {
    return point_to_facing_triangle(point, facing * normal, to, receiver_centroid, receiver_normal);
  };
  double weighted = 0.0;
  trees_[patch]->visit(
      receiver_centroid, receiver_edge, kClusterReach * reach_,
      [&](double area, glm::dvec3 centroid, glm::dvec3 normal) {
        weighted += area * from_point(centroid, normal);
      },
      [&](std::uint32_t e) {
        if (e == receiver_element) return;  // a flat element does not see itself
        const glm::dvec3 offset = receiver_centroid - mesh_.centroid[e];
        const double reach = reach_ * (longest_edge_[e] + receiver_edge);
        if (glm::dot(offset, offset) < reach * reach) {
          const Triangle from{mesh_.corner(e, 0), mesh_.corner(e, 1), mesh_.corner(e, 2)};
          weighted += mesh_.area[e] *
                      triangle_form_factor(from, facing * mesh_.normal[e], to, receiver_normal);
        } else {
          weighted += mesh_.area[e] * from_point(mesh_.centroid[e], mesh_.normal[e]);
        }
      });
  return weighted / mesh_.patch_area[patch];
}

NearFieldCorrection::Known NearFieldCorrection::exact(std::uint32_t shooter, std::uint32_t receiver,
                                                      Scratch& scratch) const {
  const std::vector<Known>& known = known_[shooter];
  const auto found =
      std::lower_bound(known.begin(), known.end(), receiver,
                       [](const Known& pair, std::uint32_t id) { return pair.receiver < id; });
  if (found != known.end() && found->receiver == receiver) return *found;
  const Triangle to = mesh_.side_corners(receiver);
  const double factor = exact_factor(shooter, to, receiver);
  // From the hemicube's eye (less its hair of lift), over the part of the receiver above the
  // shooter's plane, and only where the receiver faces it.
  const double from_point = point_to_facing_triangle(
      mesh_.patch_centroid[mesh_.shooter_patch(shooter)], mesh_.shooter_normal(shooter), to,
      mesh_.centroid[mesh_.side_element(receiver)], mesh_.side_normal(receiver));
  scratch.new_pairs.push_back({receiver, factor, from_point});
  ++scratch.exact_pairs;
  return scratch.new_pairs.back();
}

}  // namespace rad
