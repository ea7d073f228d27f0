#include "radiosity/form_factors/near_field.h"

#include <algorithm>

#include "radiosity/common/thread_shares.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/box.h"

namespace rad {

namespace {

// The pair of `receiver` among a shooter's pairs (by receiver, ascending), or null.
template <typename Pairs>
auto find_pair(Pairs& pairs, std::uint32_t receiver) {
  const auto found =
      std::lower_bound(pairs.begin(), pairs.end(), receiver,
                       [](const auto& pair, std::uint32_t id) { return pair.receiver < id; });
  return found != pairs.end() && found->receiver == receiver ? &*found : nullptr;
}

}  // namespace

NearFieldCorrection::NearFieldCorrection(const ElementMesh& mesh, FormFactorSource& inner,
                                         double reach, const SetupProgress& progress, int threads)
    : mesh_(mesh),
      inner_(inner),
      traits_(inner.traits()),
      reach_(reach),
      bvh_(std::make_unique<Bvh>(mesh)),
      coincident_(find_coincident_faces(mesh, *bvh_, progress)),
      known_(mesh.shooter_count()),
      split_weights_(mesh.shooter_count()),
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
  // Most of the time goes to the exact factors of the near pairs not yet known, and a large
  // scene's hemicube batches hold a single row: those pairs, not the rows, are shared out among
  // the threads. Each pair's factor is arithmetic of its own, and what depends on several (the
  // row sums, the far receivers' scale, the kept pairs' order) is done here before and after, in
  // the rows' order, so the rows are the same bit for bit whatever the number of threads.
  make_trees(shooters);
  near_.resize(std::max(near_.size(), shooters.size()));
  pending_.clear();
  for (std::size_t k = 0; k < shooters.size(); ++k) find_near(shooters[k], k, rows[k], near_[k]);

  // Dealt out in turn, so that each share gets pairs of every row; the threads are started only
  // for enough pairs to pay for them.
  constexpr std::size_t kPairsPerShare = 16;
  const auto shares = static_cast<unsigned>(std::clamp<std::size_t>(
      pending_.size() / kPairsPerShare, 1, static_cast<std::size_t>(thread_count_)));
  if (found_.size() < shares) found_.resize(shares);
  run_shares(shares, [&](unsigned share) {
    for (std::size_t i = share; i < pending_.size(); i += shares) {
      const auto [k, position] = pending_[i];
      FormFactorRow& row = rows[k];
      const std::uint32_t receiver = row.receivers[position];
      // The pairs kept are only read until keep_found().
      const Known* pair = known(shooters[k], receiver);
      FoundPair found{shooters[k], {}, pair != nullptr, {}};
      found.pair = pair != nullptr ? *pair : exact(shooters[k], receiver, found.weights);
      if (needs_rays(found.pair, row.factors[position])) {
        found.pair.visible = static_cast<float>(visible_part(shooters[k], receiver));
      }
      row.factors[position] = near_factor(found.pair, receiver, row.factors[position]);
      found_[share].push_back(found);
    }
  });
  keep_found();
  for (std::size_t k = 0; k < shooters.size(); ++k) {
    scale_far(rows[k], near_[k]);
    split_near(shooters[k], rows[k], near_[k]);
  }
}

std::uint32_t NearFieldCorrection::split_width(std::uint32_t shooter) const {
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const std::uint32_t width =
      mesh_.patch_first_element[patch + 1] - mesh_.patch_first_element[patch];
  return !mesh_.gathered(patch) && width > 1 && width <= kMaxSplit ? width : 0;
}

void NearFieldCorrection::split_near(std::uint32_t shooter, FormFactorRow& row,
                                     const RowNear& near) const {
  row.clear_split();
  const std::uint32_t width = split_width(shooter);
  if (width == 0 || !row.tint.empty()) return;
  const std::vector<double>& weights = split_weights_[shooter];
  for (const std::size_t j : near.positions) {
    const Known* pair = known(shooter, row.receivers[j]);
    if (pair == nullptr || pair->split == kNoSplit) continue;
    row.split_positions.push_back(static_cast<std::uint32_t>(j));
    row.split_weights.insert(row.split_weights.end(), weights.begin() + pair->split,
                             weights.begin() + pair->split + width);
  }
  if (!row.split_positions.empty()) row.split_width = width;
}

void NearFieldCorrection::make_trees(std::span<const std::uint32_t> shooters) {
  // Made at a gathered patch's first shot rather than at its first near receiver: its reach is
  // its whole extent, so it all but always has near receivers, and its tree is made once either
  // way. The front and the back of a patch share it and may be in one batch; the threads only
  // read it.
  for (const std::uint32_t shooter : shooters) {
    const std::uint32_t patch = mesh_.shooter_patch(shooter);
    if (mesh_.gathered(patch) && !trees_[patch]) {
      trees_[patch] = std::make_unique<GatheredPatchTree>(mesh_, patch);
    }
  }
}

void NearFieldCorrection::find_near(std::uint32_t shooter, std::size_t k, FormFactorRow& row,
                                    RowNear& near) {
  // What the source saw of a sealed element went through a crack at its contact with the
  // surface pressed against it; the light stops at that surface.
  std::size_t kept = 0;
  near.sealed = 0.0;
  for (std::size_t j = 0; j < row.receivers.size(); ++j) {
    if (coincident_.sealed[row.receivers[j]]) {
      near.sealed += row.factors[j];
      continue;
    }
    row.receivers[kept] = row.receivers[j];
    if (!row.tint.empty()) row.tint[kept] = row.tint[j];
    row.factors[kept++] = row.factors[j];
  }
  row.receivers.resize(kept);
  row.factors.resize(kept);
  if (!row.tint.empty()) row.tint.resize(kept);

  // Near receivers get their exact factors, and the rest of the hemisphere what is left of it
  // (scale_far). Receivers are sides, shooters a patch's front or back (element_mesh.h);
  // nearness is the elements' and the patch's. A pair already known gets its factor here; the
  // others wait for the threads.
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const glm::dvec3 centre = mesh_.patch_centroid[patch];
  near.measured = 0.0;
  near.positions.clear();
  for (std::size_t j = 0; j < row.receivers.size(); ++j) {
    const std::uint32_t receiver = mesh_.side_element(row.receivers[j]);
    const double reach = reach_ * (patch_longest_edge_[patch] + longest_edge_[receiver]);
    const glm::dvec3 offset = mesh_.centroid[receiver] - centre;
    if (glm::dot(offset, offset) < reach * reach) {
      near.measured += row.factors[j];
      near.positions.push_back(j);
      const Known* pair = known(shooter, row.receivers[j]);
      if (pair != nullptr && !needs_rays(*pair, row.factors[j])) {
        row.factors[j] = near_factor(*pair, row.receivers[j], row.factors[j]);
      } else {
        pending_.push_back({k, j});
      }
    }
  }
}

void NearFieldCorrection::keep_found() {
  // By shooter, then receiver. A shooter twice in one batch had its pairs computed twice, to the
  // same values: they are kept, and counted, once.
  all_found_.clear();
  for (std::vector<FoundPair>& found : found_) {
    all_found_.insert(all_found_.end(), found.begin(), found.end());
    found.clear();
  }
  // A pair found twice (its shooter twice in the batch) keeps the visibility traced, if either
  // traced it, whatever the threads' order.
  auto before = [](const FoundPair& a, const FoundPair& b) {
    if (a.shooter != b.shooter) return a.shooter < b.shooter;
    if (a.pair.receiver != b.pair.receiver) return a.pair.receiver < b.pair.receiver;
    return a.pair.visible > b.pair.visible;
  };
  auto same = [](const FoundPair& a, const FoundPair& b) {
    return a.shooter == b.shooter && a.pair.receiver == b.pair.receiver;
  };
  std::sort(all_found_.begin(), all_found_.end(), before);
  all_found_.erase(std::unique(all_found_.begin(), all_found_.end(), same), all_found_.end());
  // Pairs known before get their visibility; the others are new.
  std::size_t fresh = 0;
  for (const FoundPair& found : all_found_) {
    if (!found.update) {
      all_found_[fresh++] = found;
      continue;
    }
    find_pair(known_[found.shooter], found.pair.receiver)->visible = found.pair.visible;
  }
  all_found_.resize(fresh);
  exact_pairs_ += all_found_.size();
  auto by_receiver = [](const Known& a, const Known& b) { return a.receiver < b.receiver; };
  for (std::size_t first = 0, last = 0; first < all_found_.size(); first = last) {
    const std::uint32_t shooter = all_found_[first].shooter;
    std::vector<Known>& known = known_[shooter];
    std::vector<double>& weights = split_weights_[shooter];
    const std::uint32_t width = split_width(shooter);
    const auto old_size = static_cast<std::ptrdiff_t>(known.size());
    for (last = first; last < all_found_.size() && all_found_[last].shooter == shooter; ++last) {
      Known pair = all_found_[last].pair;
      if (pair.split != kNoSplit) {
        pair.split = static_cast<std::uint32_t>(weights.size());
        const SplitWeights& found = all_found_[last].weights;
        weights.insert(weights.end(), found.begin(), found.begin() + width);
      }
      known.push_back(pair);
    }
    std::inplace_merge(known.begin(), known.begin() + old_size, known.end(), by_receiver);
  }
}

void NearFieldCorrection::scale_far(FormFactorRow& row, const RowNear& near) const {
  // The source measured from the shooter's centre, the near factors are the whole patch's: where
  // the patch sees less of what is near than its centre does, it sees more of everything else,
  // the open sky included. So what the near receivers gave up or took goes to the far ones, the
  // backs and the sky alike, in proportion to what the source measured of each. In a closed
  // scene (no sky) that is the far receivers alone; in an open one it is mostly the sky: a
  // patch beside a dense model sees most of its hemisphere near, and the few far receivers
  // must not take the whole difference (they came out hundreds of times too bright).
  if (near.positions.empty()) return;
  double near_exact = 0.0;
  for (const std::size_t j : near.positions) near_exact += row.factors[j];
  const double rest_measured = 1.0 - near.sealed - near.measured;
  if (rest_measured <= 0.0) return;
  const double far_scale = std::max(0.0, 1.0 - near.sealed - near_exact) / rest_measured;
  row.blocked *= far_scale;
  row.open *= far_scale;
  std::size_t next_near = 0;
  for (std::size_t j = 0; j < row.receivers.size(); ++j) {
    if (next_near < near.positions.size() && near.positions[next_near] == j) {
      ++next_near;
    } else {
      row.factors[j] *= far_scale;
    }
  }
}

double NearFieldCorrection::near_factor(const Known& pair, std::uint32_t receiver,
                                        double measured) const {
  // The exact factor knows nothing of what lies between; the hemicube does. Its measure over
  // what it would have measured with nothing in the way (the point-to-area factor from its eye)
  // is the part of the receiver it saw: a receiver partly hidden, or sharing its pixels with a
  // coplanar face over it, gets that part of its exact factor. A receiver seen nearly whole gets
  // all of it, so that aliasing does not cost unoccluded pairs their reciprocity.
  if (pair.from_point > kResolvedPixels * traits_.pixel_factor) {
    const double seen = measured / pair.from_point;
    return seen >= kSeenWhole ? pair.exact : pair.exact * seen;
  }
  // Too small in the hemicube for its measure to say: all of its factor, or where the shadow
  // rays were asked, what they found of it; but what it shares with a face over or under it
  // only half, the other face getting the other half.
  const double visible = pair.visible == kNotYet ? 1.0 : double(pair.visible);
  return coincident_.own_share[receiver] * visible * pair.exact;
}

bool NearFieldCorrection::needs_rays(const Known& pair, double measured) const {
  return pair.visible == kNotYet && pair.from_point > 0.0 &&
         pair.from_point <= kResolvedPixels * traits_.pixel_factor &&
         measured < kSeenWhole * pair.from_point;
}

double NearFieldCorrection::visible_part(std::uint32_t shooter, std::uint32_t receiver) const {
  const std::uint32_t patch = mesh_.shooter_patch(shooter);
  const std::uint32_t element = mesh_.side_element(receiver);
  const Triangle to = mesh_.side_corners(receiver);
  const glm::dvec3 normal = mesh_.side_normal(receiver);
  // Points on the shooter: its Gauss points, or a gathered patch's elements' centres, at most
  // kRayTargets of them spread over it; each with its triangle, for the point factors.
  std::array<glm::dvec3, kRayTargets> targets;
  std::array<Triangle, kRayTargets> target_triangles;
  std::size_t target_count = 0;
  if (!mesh_.gathered(patch)) {
    const auto& corners = mesh_.patch_corners[patch];
    const Triangle whole{corners[0], corners[1], corners[2]};
    for (const TrianglePoint& g : kGauss7) {
      targets[target_count] =
          g.barycentric.x * whole[0] + g.barycentric.y * whole[1] + g.barycentric.z * whole[2];
      target_triangles[target_count++] = whole;
    }
  } else {
    const std::uint32_t first = mesh_.patch_first_element[patch];
    const std::uint32_t count = mesh_.patch_first_element[patch + 1] - first;
    const std::uint32_t step = std::max<std::uint32_t>(1, count / kRayTargets);
    for (std::uint32_t e = first; e < first + count && target_count < kRayTargets; e += step) {
      targets[target_count] = mesh_.centroid[e];
      target_triangles[target_count++] = {mesh_.corner(e, 0), mesh_.corner(e, 1),
                                          mesh_.corner(e, 2)};
    }
  }
  // The probe: from the receiver's centre and its corners drawn in, to the shooter's centre and
  // a few of its points spread over it.
  const glm::dvec3 centre = mesh_.centroid[element];
  bool clear = true;
  for (int q = 0; q < 4 && clear; ++q) {
    const glm::dvec3 from = q == 3 ? centre : to[q] + kCornerInset * (centre - to[q]);
    for (std::size_t t = 0; t < target_count && clear;
         t += std::max<std::size_t>(1, target_count / 3)) {
      clear = !bvh_->occluded(from, targets[t], element);
    }
    clear = clear && !bvh_->occluded(from, mesh_.patch_centroid[patch], element);
  }
  if (clear) return 1.0;
  // Else from the receiver's Gauss points (not split: kShadowSplits) to each of the targets,
  // weighted by the point factor to its piece of the shooter.
  const double facing = mesh_.is_back_shooter(shooter) ? -1.0 : 1.0;
  const VisibleMean mean = visible_mean(
      to,
      [&](glm::dvec3 point) {
        double weight = 0.0, seen = 0.0;
        for (std::size_t t = 0; t < target_count; ++t) {
          // Light leaves the shooter's front only.
          if (facing * glm::dot(point - targets[t], mesh_.patch_normal[patch]) <= 0.0) continue;
          const double factor = point_to_triangle_above(point, normal, target_triangles[t]);
          weight += factor;
          if (factor > 0.0 && !bvh_->occluded(point, targets[t], element)) seen += factor;
        }
        return std::pair(weight, weight > 0.0 ? seen / weight : 0.0);
      },
      kShadowSplits);
  return mean.all > 0.0 ? mean.visible / mean.all : 1.0;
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
          weighted += mesh_.area[e] * triangle_form_factor(from, facing * mesh_.normal[e], to,
                                                           receiver_normal, kGatheredQuadrature);
        } else {
          weighted += mesh_.area[e] * from_point(mesh_.centroid[e], mesh_.normal[e]);
        }
      });
  return weighted / mesh_.patch_area[patch];
}

const NearFieldCorrection::Known* NearFieldCorrection::known(std::uint32_t shooter,
                                                             std::uint32_t receiver) const {
  return find_pair(known_[shooter], receiver);
}

NearFieldCorrection::Known NearFieldCorrection::exact(std::uint32_t shooter, std::uint32_t receiver,
                                                      SplitWeights& weights) const {
  const Triangle to = mesh_.side_corners(receiver);
  const double factor = exact_factor(shooter, to, receiver);
  // The split: A_e F(e -> j) for each of the shooter's elements (its sides facing the shooter's
  // way), over their sum. That is A_j F(j -> e), and F(j -> e) is taken from the receiver's
  // centre: one contour integral an element, where the area-to-area factor would take dozens.
  std::uint32_t split = kNoSplit;
  if (const std::uint32_t width = split_width(shooter); width > 0 && factor > 0.0) {
    const auto [first, last] = mesh_.shooter_sides(shooter);
    const glm::dvec3 receiver_centroid = mesh_.centroid[mesh_.side_element(receiver)];
    const glm::dvec3 receiver_normal = mesh_.side_normal(receiver);
    double sum = 0.0;
    for (std::uint32_t s = first; s < last; ++s) {
      const double weighted =
          point_to_facing_triangle(receiver_centroid, receiver_normal, mesh_.side_corners(s),
                                   mesh_.centroid[mesh_.side_element(s)], mesh_.side_normal(s));
      weights[s - first] = weighted;
      sum += weighted;
    }
    if (sum > 0.0) {
      for (std::uint32_t e = 0; e < width; ++e) weights[e] /= sum;
      split = 0;  // kept_found() gives it its place
    }
  }
  // From the hemicube's eye (less its hair of lift), over the part of the receiver above the
  // shooter's plane, and only where the receiver faces it.
  const double from_point = point_to_facing_triangle(
      mesh_.patch_centroid[mesh_.shooter_patch(shooter)], mesh_.shooter_normal(shooter), to,
      mesh_.centroid[mesh_.side_element(receiver)], mesh_.side_normal(receiver));
  return {receiver, split, factor, from_point, kNotYet};
}

}  // namespace rad
