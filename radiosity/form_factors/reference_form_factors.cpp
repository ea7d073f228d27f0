#include "radiosity/form_factors/reference_form_factors.h"

#include "radiosity/common/errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "radiosity/common/thread_shares.h"
#include "radiosity/form_factors/element_form_factor.h"
#include "radiosity/form_factors/polygon_form_factor.h"

namespace rad {

namespace {

// Heights above a plane below this fraction of the pair's size count as lying in the plane, so
// that coplanar neighbours, whose corners are the same numbers, never see each other by rounding.
constexpr double relative_plane_tolerance = 1e-10;
// How far shadow rays aimed at a corner of a receiver piece stop short of it, as a fraction of
// the way to the piece's centre.
constexpr double corner_inset = 0.01;
// Elements in a pair's box examined for whether they could come between the two, at most: this
// bounds the cost per pair in large scenes (past it, shadow rays are cast anyway).
constexpr int max_blocker_candidates = 256;

glm::dvec3 point_in(const Triangle& triangle, double weight_1, double weight_2) {
  return triangle[0] + weight_1 * (triangle[1] - triangle[0]) +
         weight_2 * (triangle[2] - triangle[0]);
}

double area_of(const Triangle& triangle) {
  return 0.5 * glm::length(glm::cross(triangle[1] - triangle[0], triangle[2] - triangle[0]));
}

double longest_edge(const Triangle& triangle) {
  return std::max({glm::distance(triangle[0], triangle[1]), glm::distance(triangle[1], triangle[2]),
                   glm::distance(triangle[2], triangle[0])});
}

// Midpoint subdivision into four congruent triangles, orientation kept.
std::array<Triangle, 4> split_in_four(const Triangle& t) {
  const glm::dvec3 m01 = 0.5 * (t[0] + t[1]);
  const glm::dvec3 m12 = 0.5 * (t[1] + t[2]);
  const glm::dvec3 m20 = 0.5 * (t[2] + t[0]);
  return {{{t[0], m01, m20}, {m01, t[1], m12}, {m20, m12, t[2]}, {m01, m12, m20}}};
}

double largest_height(std::span<const glm::dvec3> polygon, const glm::dvec3& plane_point,
                      const glm::dvec3& plane_normal) {
  double largest = -std::numeric_limits<double>::infinity();
  for (const glm::dvec3& vertex : polygon) {
    largest = std::max(largest, glm::dot(vertex - plane_point, plane_normal));
  }
  return largest;
}

int grid_for(int samples) {
  int grid = 1;
  while (grid * grid < samples) ++grid;
  return grid;
}

glm::dvec3 vertex_mean(std::span<const glm::dvec3> polygon) {
  glm::dvec3 sum(0.0);
  for (const glm::dvec3& vertex : polygon) sum += vertex;
  return sum / static_cast<double>(polygon.size());
}

// Whether a plane separates the triangle from the convex hull of `points` (touching counts as
// apart: it can block no segment inside the hull). The axes tried are the normals of all planes
// through three of the points and all cross products of a triangle edge with a segment between
// two points, supersets of the hull's face normals and edge directions, and the triangle's
// normal: if none separates, the two meet.
bool separated(std::span<const glm::dvec3> points, const Triangle& triangle, double tolerance) {
  auto separates = [&](const glm::dvec3& axis) {
    const double length = glm::length(axis);
    if (!(length > 0.0)) return false;
    double hull_low = std::numeric_limits<double>::infinity(), hull_high = -hull_low;
    for (const glm::dvec3& point : points) {
      hull_low = std::min(hull_low, glm::dot(axis, point));
      hull_high = std::max(hull_high, glm::dot(axis, point));
    }
    double triangle_low = glm::dot(axis, triangle[0]), triangle_high = triangle_low;
    for (int k = 1; k < 3; ++k) {
      triangle_low = std::min(triangle_low, glm::dot(axis, triangle[k]));
      triangle_high = std::max(triangle_high, glm::dot(axis, triangle[k]));
    }
    const double slack = tolerance * length;
    return hull_high <= triangle_low + slack || triangle_high <= hull_low + slack;
  };
  if (separates(glm::cross(triangle[1] - triangle[0], triangle[2] - triangle[0]))) return true;
  const std::size_t count = points.size();
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i + 1; j < count; ++j) {
      const glm::dvec3 segment = points[j] - points[i];
      for (int k = 0; k < 3; ++k) {
        if (separates(glm::cross(triangle[(k + 1) % 3] - triangle[k], segment))) return true;
      }
      for (std::size_t l = j + 1; l < count; ++l) {
        if (separates(glm::cross(segment, points[l] - points[i]))) return true;
      }
    }
  }
  return false;
}

// The receiver cut into congruent triangles for shadow rays, as barycentric weights.
struct ReceiverGrid {
  std::span<const glm::dvec2> vertices;
  std::span<const std::array<std::uint32_t, 3>> pieces;  // three vertices each
};

// Shadow rays cast from one point at one piece of the receiver.
struct Probe {
  int rays = 0;
  int arriving = 0;
};

// Everything about one (shooter, receiver) pair that the integration over the shooter needs.
class PairIntegral {
 public:
  PairIntegral(const ElementMesh& mesh, const Bvh& bvh, const ReferenceOptions& options,
               ReceiverGrid grid, std::uint32_t shooter, std::uint32_t receiver)
      : bvh_(bvh),
        options_(options),
        grid_(grid),
        shooter_id_(shooter),
        receiver_id_(receiver),
        shooter_normal_(mesh.normal[shooter]),
        shooter_{mesh.corner(shooter, 0), mesh.corner(shooter, 1), mesh.corner(shooter, 2)},
        receiver_{mesh.corner(receiver, 0), mesh.corner(receiver, 1), mesh.corner(receiver, 2)} {
    const glm::dvec3 receiver_normal = mesh.normal[receiver];
    const double size = longest_edge(shooter_) + longest_edge(receiver_) +
                        glm::distance(mesh.centroid[shooter], mesh.centroid[receiver]);
    const double tolerance = relative_plane_tolerance * size;
    // Light leaves the shooter's front and arrives on the receiver's front: only the part of
    // each in front of the other's plane takes part, and both planes are fixed for the pair.
    if (largest_height(receiver_, shooter_[0], shooter_normal_) <= tolerance) return;
    if (largest_height(shooter_, receiver_[0], receiver_normal) <= tolerance) return;
    visible_receiver_ = clip_polygon_to_hemisphere(shooter_[0], shooter_normal_, receiver_);
    visible_shooter_ = clip_polygon_to_hemisphere(receiver_[0], receiver_normal, shooter_);
    if (visible_receiver_.empty() || visible_shooter_.empty()) return;
    receiver_straddles_ = visible_receiver_.size() != 3 || visible_receiver_[0] != receiver_[0] ||
                          visible_receiver_[1] != receiver_[1] ||
                          visible_receiver_[2] != receiver_[2];

    // A blocker must cross a segment between the two, so it must meet the convex hull of their
    // visible parts: inside their common box, in front of both planes (which rules out coplanar
    // neighbours, the usual company in the box) and not separated from the hull.
    std::vector<glm::dvec3> hull = visible_receiver_;
    hull.insert(hull.end(), visible_shooter_.begin(), visible_shooter_.end());
    glm::dvec3 low = hull[0], high = hull[0];
    for (const glm::dvec3& vertex : hull) {
      low = glm::min(low, vertex);
      high = glm::max(high, vertex);
    }
    int turned_away = 0;
    auto may_block = [&](std::uint32_t element, const glm::dvec3& a, const glm::dvec3& b,
                         const glm::dvec3& c) {
      if (element == shooter || element == receiver) return false;
      // In a crowded box, stop sorting candidates out and let the shadow rays decide.
      if (turned_away >= max_blocker_candidates) return true;
      const Triangle corners{a, b, c};
      const bool could_block = largest_height(corners, shooter_[0], shooter_normal_) > tolerance &&
                               largest_height(corners, receiver_[0], receiver_normal) > tolerance &&
                               !separated(hull, corners, tolerance);
      turned_away += !could_block;
      return could_block;
    };
    may_be_blocked_ = bvh.any_element_in_box(low - glm::dvec3(tolerance),
                                             high + glm::dvec3(tolerance), may_block);
    if (!may_be_blocked_) return;
    // Rays aim at the grid's vertices pulled a little towards the receiver's centre: on the
    // shooter's plane or on an edge shared with a wall, a ray would graze whatever touches it.
    const glm::dvec3 centre = (receiver_[0] + receiver_[1] + receiver_[2]) / 3.0;
    for (const glm::dvec2& weights : grid_.vertices) {
      const glm::dvec3 vertex = point_in(receiver_, weights.x, weights.y);
      grid_targets_.push_back(vertex + corner_inset * (centre - vertex));
    }
    for (const auto& piece : grid_.pieces) {
      const Triangle corners{
          point_in(receiver_, grid_.vertices[piece[0]].x, grid_.vertices[piece[0]].y),
          point_in(receiver_, grid_.vertices[piece[1]].x, grid_.vertices[piece[1]].y),
          point_in(receiver_, grid_.vertices[piece[2]].x, grid_.vertices[piece[2]].y)};
      coarse_pieces_.push_back(corners);
    }
    grid_arrives_.resize(grid_targets_.size());
  }

  // (1 / A_shooter) * integral over the shooter of F(dA -> receiver) * visibility.
  double form_factor(int base_splits, double shooter_area) {
    if (visible_receiver_.empty() || visible_shooter_.empty()) return 0.0;
    double integral = 0.0;
    for (std::size_t k = 1; k + 1 < visible_shooter_.size(); ++k) {
      const Triangle piece{visible_shooter_[0], visible_shooter_[k], visible_shooter_[k + 1]};
      integral += integrate_uniformly(piece, base_splits);
    }
    return integral / shooter_area;
  }

 private:
  // F(point -> receiver) with no blockers, and the fraction of it that shadow rays let through.
  struct PointFactor {
    double unoccluded;
    double visible_fraction;
  };

  double integrate_uniformly(const Triangle& piece, int splits) {
    if (splits == 0) return integrate_adaptively(piece, 0, 0, -1.0);
    double sum = 0.0;
    for (const Triangle& quarter : split_in_four(piece)) {
      sum += integrate_uniformly(quarter, splits - 1);
    }
    return sum;
  }

  // Splits where the receiver is near (the integrand varies on the scale of the distance) and
  // where the quadrature points disagree on visibility (a shadow edge crosses the piece).
  // `shared_fraction` < 0: none was handed down, and each point finds its own.
  double integrate_adaptively(const Triangle& piece, int depth, int penumbra_splits,
                              double shared_fraction) {
    const bool may_split = depth < options_.max_refinement_depth;
    const glm::dvec3 centroid = (piece[0] + piece[1] + piece[2]) / 3.0;
    const bool near_field = point_triangle_distance(centroid, receiver_) <
                            options_.near_field_ratio * longest_edge(piece);
    if (near_field && may_split) {
      if (shared_fraction < 0.0 && depth >= options_.visibility_depth) {
        shared_fraction = point_factor(centroid).visible_fraction;
      }
      return integrate_quarters(piece, depth, penumbra_splits, shared_fraction);
    }
    std::array<PointFactor, kGauss7.size()> factors;
    bool visibility_varies = false;
    for (std::size_t q = 0; q < kGauss7.size(); ++q) {
      const glm::dvec3& weights = kGauss7[q].barycentric;
      const glm::dvec3 point = weights.x * piece[0] + weights.y * piece[1] + weights.z * piece[2];
      if (shared_fraction >= 0.0) {
        factors[q] = {point_to_polygon_form_factor(point, shooter_normal_, visible_receiver_),
                      shared_fraction};
      } else {
        factors[q] = point_factor(point);
        visibility_varies |= factors[q].visible_fraction != factors[0].visible_fraction;
      }
    }
    if (visibility_varies && may_split && penumbra_splits < options_.penumbra_refinement_depth) {
      return integrate_quarters(piece, depth, penumbra_splits + 1, -1.0);
    }
    double sum = 0.0;
    for (std::size_t q = 0; q < kGauss7.size(); ++q) {
      sum += kGauss7[q].weight * factors[q].unoccluded * factors[q].visible_fraction;
    }
    return area_of(piece) * sum;
  }

  double integrate_quarters(const Triangle& piece, int depth, int penumbra_splits,
                            double shared_fraction) {
    double sum = 0.0;
    for (const Triangle& quarter : split_in_four(piece)) {
      sum += integrate_adaptively(quarter, depth + 1, penumbra_splits, shared_fraction);
    }
    return sum;
  }

  PointFactor point_factor(const glm::dvec3& point) {
    const double unoccluded =
        point_to_polygon_form_factor(point, shooter_normal_, visible_receiver_);
    if (!may_be_blocked_ || unoccluded <= 0.0) return {unoccluded, 1.0};
    const int subdivisions = options_.penumbra_subdivisions;
    double visible = 0.0;
    if (receiver_straddles_) {
      for (const Triangle& piece : coarse_pieces_) {
        visible += resolve(point, piece, probe(point, piece), subdivisions);
      }
    } else {
      // The pieces share their corners: one ray per grid vertex serves all that meet there.
      for (std::size_t v = 0; v < grid_targets_.size(); ++v) {
        grid_arrives_[v] = arrives(point, grid_targets_[v]);
      }
      for (std::size_t k = 0; k < coarse_pieces_.size(); ++k) {
        const Triangle& piece = coarse_pieces_[k];
        const int arriving = grid_arrives_[grid_.pieces[k][0]] + grid_arrives_[grid_.pieces[k][1]] +
                             grid_arrives_[grid_.pieces[k][2]] +
                             arrives(point, (piece[0] + piece[1] + piece[2]) / 3.0);
        visible += resolve(point, piece, {4, arriving}, subdivisions);
      }
    }
    return {unoccluded, std::clamp(visible / unoccluded, 0.0, 1.0)};
  }

  // Shadow rays to the corners (pulled a little inwards, see above) and the centre of the part of
  // `piece` in front of the shooter.
  Probe probe(const glm::dvec3& point, const Triangle& piece) {
    std::vector<glm::dvec3> front;
    std::span<const glm::dvec3> polygon = piece;
    if (receiver_straddles_) {
      front = clip_polygon_to_hemisphere(shooter_[0], shooter_normal_, piece);
      polygon = front;
    }
    if (polygon.empty()) return {0, 0};
    const glm::dvec3 centre = vertex_mean(polygon);
    int arriving = arrives(point, centre);
    for (const glm::dvec3& vertex : polygon) {
      arriving += arrives(point, vertex + corner_inset * (centre - vertex));
    }
    return {static_cast<int>(polygon.size()) + 1, arriving};
  }

  // F(point -> piece) as far as the probe's rays let it through: whole when all arrive, nothing
  // when none do, and where they disagree the sum over its quarters, down to `subdivisions`
  // levels (below which the fraction of rays that arrive stands for the piece).
  double resolve(const glm::dvec3& point, const Triangle& piece, Probe rays, int subdivisions) {
    if (rays.arriving == 0) return 0.0;
    if (rays.arriving == rays.rays || subdivisions == 0) {
      return unoccluded_form_factor(point, piece) * rays.arriving / rays.rays;
    }
    double sum = 0.0;
    for (const Triangle& quarter : split_in_four(piece)) {
      sum += resolve(point, quarter, probe(point, quarter), subdivisions - 1);
    }
    return sum;
  }

  bool arrives(const glm::dvec3& point, const glm::dvec3& target) const {
    return !bvh_.occluded(point, target, shooter_id_, receiver_id_);
  }

  double unoccluded_form_factor(const glm::dvec3& point, const Triangle& piece) const {
    if (!receiver_straddles_) return point_to_polygon_form_factor(point, shooter_normal_, piece);
    const std::vector<glm::dvec3> front =
        clip_polygon_to_hemisphere(shooter_[0], shooter_normal_, piece);
    return front.empty() ? 0.0 : point_to_polygon_form_factor(point, shooter_normal_, front);
  }

  const Bvh& bvh_;
  const ReferenceOptions& options_;
  ReceiverGrid grid_;
  std::uint32_t shooter_id_;
  std::uint32_t receiver_id_;
  glm::dvec3 shooter_normal_;
  Triangle shooter_;
  Triangle receiver_;
  std::vector<glm::dvec3> visible_receiver_;  // the receiver clipped to the shooter's front
  std::vector<glm::dvec3> visible_shooter_;   // the shooter clipped to the receiver's front
  bool receiver_straddles_ = false;           // the shooter's plane cuts the receiver
  bool may_be_blocked_ = false;
  std::vector<glm::dvec3> grid_targets_;  // where rays to the grid's vertices aim
  std::vector<char> grid_arrives_;
  std::vector<Triangle> coarse_pieces_;  // the receiver cut for shadow rays
};

}  // namespace

ReferenceFormFactors::ReferenceFormFactors(const ElementMesh& mesh, const ReferenceOptions& options)
    : mesh_(mesh), options_(options), bvh_(mesh) {
  if (mesh.patch_count() != 0 && !mesh.single_level()) {
    throw InputError(
        "the exact reference form factors shoot from elements, not patches; leave "
        "--patch-max-edge unset with --form-factors reference");
  }
  if (mesh.two_sided()) {
    throw InputError(
        "the exact reference form factors light the fronts of surfaces only, and this scene has "
        "double-sided materials; use --form-factors hemicube");
  }
  if (!mesh.transmittance.empty()) {
    throw InputError(
        "the exact reference form factors treat every surface as opaque, and this scene has "
        "glass (transmission or alphaMode BLEND); use --form-factors hemicube");
  }
  while (7 << (2 * base_splits_) < options_.shooter_points && base_splits_ < 10) ++base_splits_;
  // The receiver's cut for shadow rays, in barycentric weights of corners 1 and 2: vertex (i, j)
  // of the grid, i + j <= grid, comes after the rows i' < i of grid + 1 - i' vertices each.
  const int grid = grid_for(options_.visibility_samples);
  auto index = [&](int i, int j) {
    return static_cast<std::uint32_t>(i * (grid + 1) - i * (i - 1) / 2 + j);
  };
  for (int i = 0; i <= grid; ++i) {
    for (int j = 0; i + j <= grid; ++j)
      grid_vertices_.emplace_back(double(i) / grid, double(j) / grid);
  }
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; i + j < grid; ++j) {
      grid_pieces_.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});
      if (i + j + 1 < grid) {
        grid_pieces_.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      }
    }
  }
  thread_count_ = thread_count(options_.threads);
}

double ReferenceFormFactors::form_factor(std::uint32_t shooter, std::uint32_t receiver) const {
  if (shooter == receiver || !(mesh_.area[shooter] > 0.0) || !(mesh_.area[receiver] > 0.0)) {
    return 0.0;
  }
  PairIntegral pair(mesh_, bvh_, options_, {grid_vertices_, grid_pieces_}, shooter, receiver);
  return pair.form_factor(base_splits_, mesh_.area[shooter]);
}

void ReferenceFormFactors::do_compute_rows(std::span<const std::uint32_t> shooters,
                                           std::span<FormFactorRow> rows,
                                           std::span<const double> /*importance*/) {
  for (std::size_t k = 0; k < shooters.size(); ++k) compute_one_row(shooters[k], rows[k]);
}

void ReferenceFormFactors::compute_one_row(std::uint32_t shooter, FormFactorRow& row) {
  const auto count = static_cast<std::uint32_t>(mesh_.element_count());
  std::vector<double> factors(count, 0.0);
  // Receivers are dealt out in turn, so that neighbours (costly near-field pairs) spread over
  // the threads; each value depends only on its pair, never on which thread computed it.
  const unsigned threads = std::min<unsigned>(thread_count_, std::max(1u, count / 8));
  auto compute_share = [&](unsigned first) {
    for (std::uint32_t receiver = first; receiver < count; receiver += threads) {
      factors[receiver] = form_factor(shooter, receiver);
    }
  };
  run_shares(threads, compute_share);
  row.clear();
  for (std::uint32_t receiver = 0; receiver < count; ++receiver) {
    if (factors[receiver] > 0.0) {
      row.receivers.push_back(receiver);
      row.factors.push_back(factors[receiver]);
    }
  }
  ++rows_computed_;
}

}  // namespace rad
