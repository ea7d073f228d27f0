#include "radiosity/form_factors/receiver_side.h"

#include <algorithm>
#include <numbers>
#include <utility>

#include "radiosity/common/thread_shares.h"
#include "radiosity/form_factors/polygon_form_factor.h"
#include "radiosity/mesh/box.h"

namespace rad {

namespace {

// As the near field reads a hemicube's measure (near_field.h): seen this much, seen whole; and
// below this many top-centre pixels' worth, too coarse to tell the part seen.
constexpr double kSeenWhole = 0.75;
constexpr double kResolvedPixels = 32.0;
// A receiver of less than this many top-centre pixels' worth may fall between the pixels.
constexpr double kMissablePixels = 4.0;
// Rings of such receivers added around those seen, at most: on the 3,072-element furnace at
// N = 64, 1 ring left the worst element 0.71% off, 3 rings 0.24%, 8 rings 0.21% (rows then 0.9986
// to 1); the rest is the point rule's.
constexpr int kMissedRings = 8;
// A gathered patch of more elements than this is left to the inner source. Far from a receiver
// its pieces cost what their outline's edges cost; near it, an area integral each.
constexpr std::size_t kMaxPieces = 1024;
// Shadow rays aim at the Gauss points of each piece while that makes at most this many targets,
// else at the centroids of at most kMaxTargets pieces spread over the patch.
constexpr std::size_t kMaxGaussTargets = 32;
constexpr std::size_t kMaxTargets = 64;
// Heights above a plane below this fraction of the element's size count as in the plane, so
// that coplanar neighbours never see each other by rounding.
constexpr double kPlaneTolerance = 1e-9;
// A receiver in a shadow's edge is split this many times (in four each) where the 7-point rule's
// points disagree on what they see: on the Cornell box at the defaults, 1 took the 99th
// percentile of the per-element error from 0.091 to 0.069, 2 and 3 to 0.071, for more rays.
constexpr int kShadowSplits = 1;
// Rays from a receiver's corner start this far towards its centre, so as not to graze the
// surfaces that meet it there.
constexpr double kCornerInset = 0.05;

glm::dvec3 gauss_point(const Triangle& t, const TrianglePoint& g) {
  return g.barycentric.x * t[0] + g.barycentric.y * t[1] + g.barycentric.z * t[2];
}

double longest(const Triangle& t) {
  return std::max({glm::length(t[1] - t[0]), glm::length(t[2] - t[1]), glm::length(t[0] - t[2])});
}

}  // namespace

ReceiverSideFormFactors::ReceiverSideFormFactors(const ElementMesh& mesh, FormFactorSource& inner,
                                                 const CoincidentFaces* coincident,
                                                 const ReceiverSideOptions& options, const Bvh* bvh)
    : mesh_(mesh),
      inner_(inner),
      coincident_(coincident),
      options_(options),
      traits_(inner.traits()),
      bvh_(bvh) {
  longest_edge_.resize(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    longest_edge_[e] = longest({mesh.corner(e, 0), mesh.corner(e, 1), mesh.corner(e, 2)});
  }
  patch_longest_edge_.resize(mesh.patch_count());
  for (std::size_t p = 0; p < mesh.patch_count(); ++p) {
    const auto& corners = mesh.patch_corners[p];
    double size = longest({corners[0], corners[1], corners[2]});
    if (mesh.gathered(p)) {
      // A gathered patch's size is its extent, as for the near field.
      Box box;
      for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1];
           ++e) {
        for (int k = 0; k < 3; ++k) box.grow(mesh.corner(e, k));
      }
      size = box.diagonal();
    }
    patch_longest_edge_[p] = size;
  }
  thread_count_ = thread_count(options_.threads);
  marks_.assign(mesh.element_count(), 0);
}

ReceiverSideFormFactors::~ReceiverSideFormFactors() = default;

void ReceiverSideFormFactors::make_bvh() {
  if (bvh_ != nullptr) return;
  own_bvh_ = std::make_unique<Bvh>(mesh_);
  bvh_ = own_bvh_.get();
}

template <typename Compute>
void ReceiverSideFormFactors::for_each_in_shares(std::size_t count, Compute&& compute) {
  // Items dealt out in turn, so that the costly ones (those with shadow rays) spread over the
  // threads; a share is worth its thread only from some tens of items on.
  const auto threads = static_cast<unsigned>(
      std::min<std::size_t>(thread_count_, std::max<std::size_t>(1, count / 64)));
  std::vector<std::uint64_t> rays(threads, 0);
  run_shares(threads, [&](unsigned first) {
    for (std::size_t k = first; k < count; k += threads) compute(k, rays[first]);
  });
  for (const std::uint64_t n : rays) rays_cast_ += n;
}

void ReceiverSideFormFactors::do_compute_rows(std::span<const std::uint32_t> shooters,
                                              std::span<FormFactorRow> rows,
                                              std::span<const double> importance) {
  inner_.compute_rows(shooters, rows, importance);
  // Two-sided surfaces and glass (element_mesh.h) are not yet taken at the receivers: their rows
  // hold back sides and tints, which the rays here know nothing of. They stay the inner source's.
  if (!mesh_.back_element.empty() || !mesh_.transmittance.empty()) return;
  for (std::size_t k = 0; k < shooters.size(); ++k) {
    // Rows asked for outside a shot (a whole matrix for the direct solver, a test of the rows)
    // carry no importance: they are the inner source's, or weak ones.
    const double weight = importance.empty() ? 0.0 : importance[k];
    if (weight >= options_.rays_from) {
      with_rays(shooters[k], rows[k]);
    } else if (options_.weak_rows) {
      // A coarser hemicube for a weak shot has coarser pixels.
      const RowPrecision& precision = traits_.precision;
      const double coarser =
          precision.levels[0] > 0 ? double(precision.levels[0]) / precision.at(weight) : 1.0;
      receiver_side(shooters[k], rows[k], traits_.pixel_factor * coarser * coarser);
    }
  }
}

bool ReceiverSideFormFactors::shooter_pieces(std::uint32_t shooter) {
  pieces_.clear();
  piece_normals_.clear();
  piece_centroids_.clear();
  piece_sizes_.clear();
  outline_.clear();
  outline_checks_.clear();
  flat_height_.reset();
  targets_.clear();
  if (!mesh_.gathered(shooter)) {
    const auto& corners = mesh_.patch_corners[shooter];
    pieces_.push_back({corners[0], corners[1], corners[2]});
    piece_normals_.push_back(mesh_.patch_normal[shooter]);
  } else {
    const std::uint32_t first = mesh_.patch_first_element[shooter];
    const std::uint32_t last = mesh_.patch_first_element[shooter + 1];
    if (last - first > kMaxPieces) return false;
    for (std::uint32_t e = first; e < last; ++e) {
      pieces_.push_back({mesh_.corner(e, 0), mesh_.corner(e, 1), mesh_.corner(e, 2)});
      piece_normals_.push_back(mesh_.normal[e]);
    }
  }
  for (const Triangle& piece : pieces_) {
    piece_centroids_.push_back((piece[0] + piece[1] + piece[2]) / 3.0);
    piece_sizes_.push_back(longest(piece));
  }
  if (mesh_.gathered(shooter)) {
    make_outline(mesh_.patch_first_element[shooter], mesh_.patch_first_element[shooter + 1]);
  }
  probe_targets_.clear();
  if (!mesh_.gathered(shooter)) {
    const Triangle& piece = pieces_.front();
    const glm::dvec3 centre = piece_centroids_.front();
    for (const glm::dvec3& corner : piece) {
      probe_targets_.push_back(corner + kCornerInset * (centre - corner));
    }
    probe_targets_.push_back(centre);
  } else {
    // The centres of four pieces spread over the patch's list (neighbours lie near in it).
    const std::size_t count = pieces_.size();
    for (std::size_t k = 0; k < std::min<std::size_t>(count, 4); ++k) {
      probe_targets_.push_back(piece_centroids_[count <= 4 ? k : k * (count - 1) / 3]);
    }
  }
  if (pieces_.size() * kGauss7.size() <= kMaxGaussTargets) {
    for (const Triangle& piece : pieces_) {
      for (const TrianglePoint& g : kGauss7) targets_.push_back(gauss_point(piece, g));
    }
  } else {
    const std::size_t count = std::min(pieces_.size(), kMaxTargets);
    for (std::size_t k = 0; k < count; ++k) {
      targets_.push_back(piece_centroids_[k * pieces_.size() / count]);
    }
  }
  return true;
}

void ReceiverSideFormFactors::make_outline(std::uint32_t first, std::uint32_t last) {
  // The pieces' edges as pairs of vertex indices, wound as the pieces are: an edge two pieces
  // share appears once each way.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * (last - first));
  for (std::uint32_t e = first; e < last; ++e) {
    const auto& v = mesh_.element_vertices[e];
    for (int q = 0; q < 3; ++q) edges.emplace_back(v[q], v[(q + 1) % 3]);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted = edges;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [from, to] : edges) {
    if (std::binary_search(sorted.begin(), sorted.end(), std::pair(to, from))) continue;
    outline_.push_back({mesh_.vertex_position[from], mesh_.vertex_position[to]});
  }
  // Worth it only where the pieces share edges.
  if (2 * outline_.size() > edges.size()) {
    outline_.clear();
    return;
  }
  // In one plane, a receiver's plane has the pieces above it if it has their outline's corners.
  const double size = *std::max_element(piece_sizes_.begin(), piece_sizes_.end());
  bool flat = true;
  for (std::size_t k = 0; k < pieces_.size() && flat; ++k) {
    flat = glm::dot(piece_normals_[k], piece_normals_[0]) > 1.0 - 1e-12;
    for (const glm::dvec3& corner : pieces_[k]) {
      flat = flat && std::abs(glm::dot(corner - pieces_[0][0], piece_normals_[0])) <=
                         kPlaneTolerance * size;
    }
  }
  if (flat) {
    // Twice the pieces' own tolerance (point_to_shooter's), for the plane's own rounding.
    flat_height_ = 2.0 * kPlaneTolerance * size;
    for (const auto& edge : outline_) outline_checks_.push_back(edge[0]);
  } else {
    for (const Triangle& piece : pieces_)
      outline_checks_.insert(outline_checks_.end(), piece.begin(), piece.end());
  }
}

bool ReceiverSideFormFactors::near(std::uint32_t shooter, std::uint32_t receiver) const {
  const double reach =
      options_.near_reach * (patch_longest_edge_[shooter] + longest_edge_[receiver]);
  const glm::dvec3 offset = mesh_.centroid[receiver] - mesh_.patch_centroid[shooter];
  return glm::dot(offset, offset) < reach * reach;
}

bool ReceiverSideFormFactors::outline_holds(glm::dvec3 point, glm::dvec3 normal) const {
  if (outline_.empty()) return false;
  if (flat_height_) {
    if (glm::dot(point - pieces_[0][0], piece_normals_[0]) <= *flat_height_) return false;
  } else {
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      const double height = glm::dot(point - pieces_[k][0], piece_normals_[k]);
      if (height <= kPlaneTolerance * piece_sizes_[k]) return false;
    }
  }
  for (const glm::dvec3& check : outline_checks_) {
    if (glm::dot(check - point, normal) < 0.0) return false;
  }
  return true;
}

double ReceiverSideFormFactors::point_to_shooter(glm::dvec3 point, glm::dvec3 normal,
                                                 std::span<const std::uint32_t> left_out) const {
  if (outline_.size() + 3 * left_out.size() < 3 * (pieces_.size() - left_out.size()) &&
      outline_holds(point, normal)) {
    double sum = 0.0;
    for (const auto& edge : outline_) sum += contour_term(point, normal, edge[0], edge[1]);
    for (const std::uint32_t k : left_out) {
      const Triangle& piece = pieces_[k];
      for (int q = 0; q < 3; ++q) sum -= contour_term(point, normal, piece[q], piece[(q + 1) % 3]);
    }
    return std::abs(sum) / (2.0 * std::numbers::pi);
  }
  double factor = 0.0;
  std::size_t next = 0;  // in left_out
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    if (next < left_out.size() && left_out[next] == k) {
      ++next;
      continue;
    }
    const Triangle& piece = pieces_[k];
    // The shooter sends light from its front only.
    const double height = glm::dot(point - piece[0], piece_normals_[k]);
    if (height <= kPlaneTolerance * piece_sizes_[k]) continue;
    factor += point_to_triangle_above(point, normal, piece);
  }
  return factor;
}

double ReceiverSideFormFactors::unoccluded(std::uint32_t shooter, std::uint32_t receiver,
                                           bool gauss) const {
  const Triangle from{mesh_.corner(receiver, 0), mesh_.corner(receiver, 1),
                      mesh_.corner(receiver, 2)};
  const glm::dvec3 normal = mesh_.normal[receiver];
  // The pieces near enough for the point rule to be off: a single triangle's whole, or a
  // gathered patch's pieces each by its own size.
  std::vector<std::uint32_t> close;
  if (near(shooter, receiver)) {
    const glm::dvec3 centre = mesh_.centroid[receiver];
    for (std::uint32_t k = 0; k < pieces_.size(); ++k) {
      const double reach = options_.near_reach * (piece_sizes_[k] + longest_edge_[receiver]);
      const glm::dvec3 offset = piece_centroids_[k] - centre;
      if (!mesh_.gathered(shooter) || glm::dot(offset, offset) < reach * reach) close.push_back(k);
    }
  }
  double factor = 0.0;
  for (const std::uint32_t k : close) {
    factor += triangle_form_factor(from, normal, pieces_[k], piece_normals_[k]);
  }
  if (close.size() == pieces_.size()) return factor;
  if (!gauss) return factor + point_to_shooter(mesh_.centroid[receiver], normal, close);
  for (const TrianglePoint& g : kGauss7) {
    factor += g.weight * point_to_shooter(gauss_point(from, g), normal, close);
  }
  return factor;
}

void ReceiverSideFormFactors::receiver_side(std::uint32_t shooter, FormFactorRow& row,
                                            double pixel_factor) {
  if (!shooter_pieces(shooter)) return;
  make_bvh();
  const glm::dvec3 centre = mesh_.patch_centroid[shooter];
  const glm::dvec3 normal = mesh_.patch_normal[shooter];
  const double shooter_area = mesh_.patch_area[shooter];
  auto own_share = [&](std::uint32_t e) { return coincident_ ? coincident_->own_share[e] : 1.0; };
  // What the source would have measured of a receiver with nothing in the way: the point factor
  // from the hemicube's eye.
  auto from_centre = [&](std::uint32_t e) {
    const Triangle to{mesh_.corner(e, 0), mesh_.corner(e, 1), mesh_.corner(e, 2)};
    return point_to_triangle_above(centre, normal, to);
  };
  // A_e F(e -> shooter) / A_shooter, unoccluded: from the receiver's centre, or area to area
  // where it is near enough for the point rule to be off.
  auto at_receiver = [&](std::uint32_t e) {
    return unoccluded(shooter, e, false) * mesh_.area[e] / shooter_area;
  };
  // The same with the shadows that rays from the receiver's Gauss points find: for a receiver
  // the source saw only in part, and too coarsely to say how much (a shadow's edge runs across
  // it, or it lost a pixel), and for one it missed.
  auto with_rays_at = [&](std::uint32_t e, std::uint64_t& rays) {
    return receiver_factor_with_rays(shooter, e, false, rays) * mesh_.area[e] / shooter_area;
  };
  // Whether rays from the receiver's corners (drawn in a little) and centre all reach the
  // shooter's centre: a small receiver the source saw nearly whole that is also clear of every
  // shadow's edge.
  auto probe_clear = [&](std::uint32_t e, std::uint64_t& rays) {
    const glm::dvec3 c = mesh_.centroid[e];
    rays += 4;
    if (bvh_->occluded(c, centre, e)) return false;
    for (int q = 0; q < 3; ++q) {
      const glm::dvec3 corner = mesh_.corner(e, q);
      if (bvh_->occluded(corner + kCornerInset * (c - corner), centre, e)) return false;
    }
    return true;
  };
  ++stamp_;
  const std::size_t seen_count = row.receivers.size();
  for (const std::uint32_t receiver : row.receivers) marks_[receiver] = stamp_;
  for_each_in_shares(seen_count, [&](std::size_t k, std::uint64_t& rays) {
    const std::uint32_t receiver = row.receivers[k];
    if (mesh_.element_patch[receiver] == shooter) return;
    if (near(shooter, receiver)) {
      // A single triangle's near field is exact and reciprocal. A gathered patch's takes its far
      // elements in clusters, 2% off (near_field.h), which is most of a near receiver's column:
      // 0.69% on a furnace of 3,072 elements in 96 patches. Such a receiver integrates the
      // pieces itself, with the source's visibility where it saw the receiver nearly whole and a
      // probe finds nothing in the way, else with shadow rays.
      if (!mesh_.gathered(shooter)) return;
      const double whole = at_receiver(receiver);
      const bool clear =
          whole > 0.0 && row.factors[k] >= kSeenWhole * whole && probe_clear(receiver, rays);
      row.factors[k] = own_share(receiver) * (clear ? whole : with_rays_at(receiver, rays));
      return;
    }
    const double from_point = from_centre(receiver);
    if (!(from_point > 0.0)) return;
    // Seen nearly whole: whole, if small only where a probe finds nothing in the way. Seen less,
    // which is a shadow's edge or a few pixels too few: the source's measure where the receiver
    // is large enough for it to hold, else shadow rays from its Gauss points (a centre alone
    // puts a floor element half under a block all in the dark).
    const double seen = row.factors[k] / from_point;
    const bool resolved = from_point > kResolvedPixels * pixel_factor;
    if (seen >= kSeenWhole && (resolved || probe_clear(receiver, rays))) {
      row.factors[k] = (resolved ? 1.0 : own_share(receiver)) * at_receiver(receiver);
    } else if (resolved) {
      row.factors[k] = seen * at_receiver(receiver);
    } else {
      row.factors[k] = own_share(receiver) * with_rays_at(receiver, rays);
    }
  });
  // A receiver smaller than a pixel can fall between the pixels and be missed altogether: 1% to
  // 5% of a closed furnace's row at N = 64, and that much off its column. So the row grows from
  // the receivers it has to their neighbours (sharing a corner) that face the shooter and are too
  // small for the source to be sure of seeing, a ring at a time, each counted as far as shadow
  // rays from its Gauss points find the shooter: missed between the pixels, or hidden (a hidden
  // one adds nothing, and the growth stops there).
  std::size_t ring_begin = 0;
  std::size_t ring_end = seen_count;
  for (int ring = 0; ring < kMissedRings && ring_begin < ring_end; ++ring) {
    candidates_.clear();
    for (std::size_t k = ring_begin; k < ring_end; ++k) {
      for (const std::uint32_t vertex : mesh_.element_vertices[row.receivers[k]]) {
        for (std::uint32_t a = mesh_.vertex_element_offset[vertex];
             a < mesh_.vertex_element_offset[vertex + 1]; ++a) {
          const std::uint32_t e = mesh_.vertex_elements[a];
          if (marks_[e] == stamp_) continue;
          marks_[e] = stamp_;
          if (mesh_.element_patch[e] == shooter || (coincident_ && coincident_->sealed[e])) {
            continue;
          }
          const double from_point = from_centre(e);
          if (!(from_point > 0.0) || from_point > kMissablePixels * pixel_factor) continue;
          candidates_.push_back(e);
        }
      }
    }
    candidate_factors_.assign(candidates_.size(), 0.0);
    for_each_in_shares(candidates_.size(), [&](std::size_t k, std::uint64_t& rays) {
      const std::uint32_t e = candidates_[k];
      candidate_factors_[k] =
          own_share(e) * (probe_clear(e, rays) ? at_receiver(e) : with_rays_at(e, rays));
    });
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      if (!(candidate_factors_[k] > 0.0)) continue;
      row.receivers.push_back(candidates_[k]);
      row.factors.push_back(candidate_factors_[k]);
    }
    ring_begin = ring_end;
    ring_end = row.receivers.size();
  }
  cap_row_sum(row);
}

double ReceiverSideFormFactors::receiver_factor_with_rays(std::uint32_t shooter,
                                                          std::uint32_t receiver, bool gauss,
                                                          std::uint64_t& rays) const {
  const Triangle to{mesh_.corner(receiver, 0), mesh_.corner(receiver, 1),
                    mesh_.corner(receiver, 2)};
  const glm::dvec3 normal = mesh_.normal[receiver];
  // The shooter must be in front of the receiver, somewhere.
  const double tolerance =
      kPlaneTolerance * (longest_edge_[receiver] + patch_longest_edge_[shooter]);
  bool faces = false;
  for (const Triangle& piece : pieces_) {
    for (const glm::dvec3& corner : piece) faces |= glm::dot(corner - to[0], normal) > tolerance;
  }
  if (!faces) return 0.0;
  // A probe first: rays from the receiver's corners (drawn in) and centre to a few points
  // spread over the shooter. Where all of them arrive, nothing is taken to be in the way (as the
  // exact reference takes it, reference_form_factors.h), which spares most receivers the rays
  // from every Gauss point to every target.
  const glm::dvec3 centre = mesh_.centroid[receiver];
  bool clear = true;
  for (int q = 0; q < 4 && clear; ++q) {
    const glm::dvec3 from = q == 3 ? centre : to[q] + kCornerInset * (centre - to[q]);
    for (const glm::dvec3& target : probe_targets_) {
      ++rays;
      if (bvh_->occluded(from, target, receiver)) {
        clear = false;
        break;
      }
    }
  }
  if (near(shooter, receiver)) {
    // The point rule is off this close; the area-to-area factor is exact, and the shadow is
    // the mean over the receiver of the part of the shooter seen.
    const double whole = unoccluded(shooter, receiver, gauss);
    if (!(whole > 0.0) || clear) return whole;
    return whole * visible_mean(
                       to,
                       [&](glm::dvec3 point) {
                         return std::pair(1.0, visible_fraction(point, receiver, rays));
                       },
                       kShadowSplits)
                       .visible;
  }
  if (clear) return unoccluded(shooter, receiver, gauss);
  // In a shadow's edge, on pieces of the receiver that follow it.
  return visible_mean(
             to,
             [&](glm::dvec3 point) {
               const double unoccluded = point_to_shooter(point, normal);
               return std::pair(unoccluded,
                                unoccluded > 0.0 ? visible_fraction(point, receiver, rays) : 0.0);
             },
             kShadowSplits)
      .visible;
}

double ReceiverSideFormFactors::visible_fraction(glm::dvec3 point, std::uint32_t receiver,
                                                 std::uint64_t& rays) const {
  int arriving = 0;
  for (const glm::dvec3& target : targets_) arriving += !bvh_->occluded(point, target, receiver);
  rays += targets_.size();
  return static_cast<double>(arriving) / static_cast<double>(targets_.size());
}

void ReceiverSideFormFactors::with_rays(std::uint32_t shooter, FormFactorRow& row) {
  if (!shooter_pieces(shooter)) return;
  make_bvh();
  const auto count = static_cast<std::uint32_t>(mesh_.element_count());
  factors_.assign(count, 0.0);
  for_each_in_shares(count, [&](std::size_t k, std::uint64_t& rays) {
    const auto receiver = static_cast<std::uint32_t>(k);
    if (mesh_.element_patch[receiver] == shooter) return;
    if (coincident_ && coincident_->sealed[receiver]) return;
    factors_[receiver] = receiver_factor_with_rays(shooter, receiver, true, rays);
  });
  const double blocked = row.blocked;
  row.clear();
  row.blocked = blocked;
  const double shooter_area = mesh_.patch_area[shooter];
  for (std::uint32_t receiver = 0; receiver < count; ++receiver) {
    if (!(factors_[receiver] > 0.0)) continue;
    // A face lying over another shares the overlap's light with it, as the hemicube has it.
    const double share = coincident_ ? coincident_->own_share[receiver] : 1.0;
    row.receivers.push_back(receiver);
    row.factors.push_back(share * factors_[receiver] * mesh_.area[receiver] / shooter_area);
  }
  cap_row_sum(row);
  ++rows_with_rays_;
}

void ReceiverSideFormFactors::cap_row_sum(FormFactorRow& row) {
  const double most = std::max(0.0, 1.0 - row.blocked);
  const double sum = row.sum();
  if (!(sum > most)) return;
  const double scale = most / sum;
  for (double& factor : row.factors) factor *= scale;
}

}  // namespace rad
