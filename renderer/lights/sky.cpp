#include "renderer/lights/sky.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "radiosity/common/errors.h"
#include "radiosity/common/thread_shares.h"
#include "radiosity/form_factors/coincident_faces.h"
#include "radiosity/mesh/box.h"
#include "renderer/lights/light_buffers.h"

namespace rad::gl {

namespace {

// A uniform double in [0, 1) from the generator's 53 high bits: the same on every library, as
// std::uniform_real_distribution is not.
double uniform(std::mt19937_64& random) {
  return static_cast<double>(random() >> 11) * 0x1.0p-53;
}

// Where an element samples the depth maps, as barycentric weights: its centroid, or the three
// points of the symmetric degree-2 rule (2/3 towards each corner's side), which keep clear of
// the element's edges, where a neighbour's pixel could stand in for its own.
constexpr std::array<glm::dvec3, 1> kCentroid = {{{1.0 / 3, 1.0 / 3, 1.0 / 3}}};
constexpr std::array<glm::dvec3, 3> kThreePoints = {{
    {2.0 / 3, 1.0 / 6, 1.0 / 6},
    {1.0 / 6, 2.0 / 3, 1.0 / 6},
    {1.0 / 6, 1.0 / 6, 2.0 / 3},
}};

// Depth maps are float: the vertices reach the rasteriser rounded to 2^-24 of their size and
// the depths are stored so. This margin (in the map's depth range) is far above that rounding
// and far below any real gap between an element and what hides it.
constexpr double kDepthBias = 1e-5;
// The margin, in pixels across the beam (times the slope's factor), for a map's surface that
// faces as the sampled element does (sample()). Measured against shadow rays along the same
// directions (bench_sky --scene; BENCHMARKS.md, "The sky's maps of dense meshes"): 0.15 took a
// 1M-triangle sculpt's worst element from 40% to 10% of the sky (13% with its vertices merged)
// and a 259k-triangle atrium's 99th percentile from 6.4% to 1.7%; at 0.3 light leaks past near
// occluders.
constexpr double kSameFacingMarginPixels = 0.15;
// ...times the slope's factor up to this: beyond it, an element seen nearly edge on would take
// the wall it stands against for its own surface.
constexpr double kSteepestMargin = 4.0;

// Fewer sides than this a thread are not worth its start.
constexpr std::size_t kSidesPerShare = 4096;

// Twice the signed area of a, b, p seen along the view (x and y): positive where p lies to the
// left of a -> b (counter-clockwise).
double turn(glm::dvec3 a, glm::dvec3 b, glm::dvec2 p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// Whether `p` lies in the triangle `t` seen along the view, its edges included.
bool inside(const std::array<glm::dvec3, 3>& t, glm::dvec2 p) {
  const double s0 = turn(t[0], t[1], p), s1 = turn(t[1], t[2], p), s2 = turn(t[2], t[0], p);
  return (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0);
}

void check(bool ok, const std::string& what) {
  if (!ok) throw InputError("sky: " + what);
}

}  // namespace

std::vector<glm::dvec3> sky_directions(int count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  // Shoemake's uniform random rotation from three uniforms.
  const double u1 = uniform(random), u2 = uniform(random), u3 = uniform(random);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const glm::dquat turn(
      std::sqrt(u1) * std::cos(kTwoPi * u3), std::sqrt(1.0 - u1) * std::sin(kTwoPi * u2),
      std::sqrt(1.0 - u1) * std::cos(kTwoPi * u2), std::sqrt(u1) * std::sin(kTwoPi * u3));
  const glm::dmat3 rotation = glm::mat3_cast(glm::normalize(turn));
  // The golden angle between successive points, each on its own band of equal area.
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<glm::dvec3> directions(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    directions[i] = glm::normalize(rotation * glm::dvec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  return directions;
}

struct SkyPasses::Maps {
  glm::dvec3 w{0.0};  // the sky's light travels along -w
  ParallelView view;
  std::vector<float> depths;           // of the opaque elements
  std::vector<std::uint32_t> facings;  // and which way each pixel's faces (LightBuffers)
  std::vector<float> pane_depths;      // of the panes; empty without glass
};

SkyPasses::SkyPasses(const ElementMesh& mesh, const SkyOptions& options)
    : mesh_(mesh), options_(options) {
  check(options.directions >= 1 && options.directions <= 65536,
        "the number of directions " + std::to_string(options.directions) + " is outside 1..65536");
  check(options.samples == 1 || options.samples == 3,
        "samples per element must be 1 or 3, not " + std::to_string(options.samples));
  directions_ = sky_directions(options.directions, options.seed);
  seen_.assign(mesh.side_count(), glm::dvec3(0.0));
  weight_.assign(mesh.side_count(), 0.0);
  if (mesh.element_count() == 0) {
    directions_.clear();  // nothing to light: no pass to render
    return;
  }
  check(options.cluster_pixels >= 0.0 && options.cluster_pixels <= 64.0,
        "the cluster size " + std::to_string(options.cluster_pixels) + " pixels is outside 0..64");
  LightBufferOptions buffer_options;
  buffer_options.parallel_resolution = options.resolution;
  buffer_options.between_draws = options.between_draws;
  buffer_options.cull_closed_backs = options.cull_closed_backs;
  if (options.cluster_pixels > 0.0) {
    // The smallest pixel of the K views, so that a cube is at most cluster_pixels in each.
    Box bounds;
    for (const glm::dvec3& p : mesh.vertex_position) bounds.grow(p);
    double pixel = INFINITY;
    for (const glm::dvec3& w : directions_) {
      pixel = std::min(pixel, parallel_pixel_size(bounds.low, bounds.high, w, options.resolution));
    }
    buffer_options.cluster_cell = options.cluster_pixels * pixel;
  }
  bool glass = false;
  for (std::size_t e = 0; e < mesh.element_count() && !glass; ++e) glass = mesh.transmissive(e);
  try {
    make_buffers(mesh, buffer_options, glass);
  } catch (...) {
    run_gl(options.gl_section, [&] { panes_.reset(); });  // its GL buffers go as they came
    throw;
  }
}

void SkyPasses::make_buffers(const ElementMesh& mesh, LightBufferOptions buffer_options,
                             bool glass) {
  // The merged triangles are made here, outside the GL section (a sort of every vertex and
  // triangle: tens of milliseconds on 250k triangles).
  ClusteredTriangles merged;
  const auto merge = [&] {
    if (buffer_options.cluster_cell > 0.0) {
      merged = merged_depth_triangles(mesh, buffer_options);
      buffer_options.merged = &merged;
    }
  };
  if (glass) {
    buffer_options.drawn = DrawnElements::transmissive;
    merge();
    run_gl(options_.gl_section,
           [&] { panes_ = std::make_unique<LightBuffers>(mesh, buffer_options); });
    buffer_options.drawn = DrawnElements::opaque;
    bvh_ = std::make_unique<Bvh>(mesh);
    reach_ = ray_reach(mesh);
    // The opaque map has already said that nothing opaque is in the way: the rays count the
    // panes alone, so the opaque elements pass all.
    pane_filter_ = mesh.transmittance;
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (!mesh.transmissive(e)) pane_filter_[e] = glm::dvec3(1.0);
    }
  }
  buffer_options.facing = true;  // the opaque map's (sample())
  merge();
  run_gl(options_.gl_section,
         [&] { buffers_ = std::make_unique<LightBuffers>(mesh, buffer_options); });
  origin_ = buffers_->origin();
  triangles_per_pass_ = buffers_->triangles_drawn() + (panes_ ? panes_->triangles_drawn() : 0);
}

SkyPasses::~SkyPasses() = default;

void SkyPasses::render(int passes) {
  if (drawn_ > sampled_) sample_drawn();  // a pass draw_next() left
  // On llvmpipe a pass's draws keep one core submitting triangles while its rasteriser waits
  // for them; the previous pass's sampling (processor work alone) takes the rest meanwhile.
  std::future<void> sampling;
  const auto finish_sampling = [&] {
    if (!sampling.valid()) return;
    sampling.get();
    ++sampled_;
  };
  try {
    for (; passes > 0 && drawn_ < directions_.size(); --passes) {
      if (!spare_maps_) spare_maps_ = std::make_unique<Maps>();
      draw_into(*spare_maps_);
      finish_sampling();
      // The maps just drawn go to the sampler; those it had are drawn into next.
      std::swap(spare_maps_, drawn_maps_);
      sampling = std::async(std::launch::async, [this, &maps = *drawn_maps_] { sample(maps); });
    }
    finish_sampling();
  } catch (...) {
    if (sampling.valid()) sampling.wait();  // it uses the maps and the sums
    throw;
  }
  spare_maps_.reset();
  if (complete()) drawn_maps_.reset();
}

void SkyPasses::draw_next() {
  if (drawn_ > sampled_) throw std::logic_error("SkyPasses: a pass drawn is not yet sampled");
  if (drawn_ == directions_.size()) return;
  if (!drawn_maps_) drawn_maps_ = std::make_unique<Maps>();
  draw_into(*drawn_maps_);
}

void SkyPasses::draw_into(Maps& maps) {
  maps.w = directions_[drawn_++];
  maps.view = buffers_->render_parallel(-maps.w, false, true);
  buffers_->swap_depths(maps.depths);
  buffers_->swap_facings(maps.facings);
  // The panes' map is in the same view (it depends on the mesh's bounds alone).
  if (panes_) {
    panes_->render_parallel(-maps.w, false, true);
    panes_->swap_depths(maps.pane_depths);
  }
  if (drawn_ == directions_.size()) {  // their GL buffers are no longer needed
    buffers_.reset();
    panes_.reset();
  }
}

void SkyPasses::sample_drawn() {
  if (sampled_ == drawn_) return;
  sample(*drawn_maps_);
  ++sampled_;
  if (complete()) drawn_maps_.reset();
}

glm::dvec3 SkyPasses::through_panes(glm::dvec3 point, glm::dvec3 w, std::uint32_t e) const {
  return bvh_->transmittance(point, point + reach_ * w, pane_filter_, e);
}

void SkyPasses::sample(const Maps& maps) {
  const glm::dvec3 w = maps.w;
  const ParallelView& view = maps.view;
  const std::span<const float> depths = maps.depths;
  const std::span<const float> pane_depths = maps.pane_depths;
  const std::span<const std::uint32_t> facings = maps.facings;
  const int m = options_.resolution;
  const glm::dvec3 origin = origin_;
  const std::span<const glm::dvec3> points =
      options_.samples == 1 ? std::span<const glm::dvec3>(kCentroid) : kThreePoints;
  const double share = 1.0 / static_cast<double>(points.size());
  const double pixels_per_unit = m / (2.0 * view.half);
  const glm::dvec2 low = view.centre - view.half;
  const double bias = kDepthBias * view.depth_span;
  // Each side on its own: the sides are dealt out in runs to threads, and each one's sums are the
  // same whatever their number.
  const auto pass = [&](std::size_t s) {
    const glm::dvec3 normal = mesh_.side_normal(s);
    const double cosine = glm::dot(normal, w);
    if (!(cosine > 0.0)) return;  // the sky is behind it (or edge on)
    weight_[s] += cosine;
    const std::uint32_t e = mesh_.side_element(s);
    // The element's plane in the view's frame: depth (along forward) changes by
    // (n . right, n . up) / cos(theta) per unit across the beam.
    const glm::dvec2 slope(glm::dot(normal, view.right) / cosine,
                           glm::dot(normal, view.up) / cosine);
    std::array<glm::dvec3, 3> corner;  // (right, up, forward) coordinates
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = mesh_.corner(e, k) - origin;
      corner[k] =
          glm::dvec3(glm::dot(view.right, p), glm::dot(view.up, p), glm::dot(view.forward, p));
    }
    // The plane's own depth is compared at the centre of the pixel the point falls in (not at
    // the point), so a surface that sees the sky matches its own pixel up to rounding however
    // steeply it is seen; the bias grows with the slope for the rounding of its vertices.
    const double steep = 1.0 + std::abs(slope.x) + std::abs(slope.y);
    const double margin = bias * steep;
    // Where the pixel's centre lies off the element and the map shows a surface there that
    // faces as this one does, it is most likely this surface's neighbour, curved or creased
    // within the pixel: the element's plane extended to the centre misses it by up to a
    // fraction of a pixel, and this margin spares the element that self-shadowing (on a dense
    // curved mesh, a third of some elements' sky). A surface facing the other way is another
    // one, however near (the ground under a box's bottom), and gets the bare margin.
    const double same_facing_margin =
        margin + kSameFacingMarginPixels / pixels_per_unit * std::min(steep, kSteepestMargin);
    // How the map shows the element's own triangle (whichever side this is): counter-clockwise
    // in (right, up) is its front.
    const std::uint32_t own_facing =
        turn(corner[0], corner[1], glm::dvec2(corner[2])) > 0.0 ? 1u : 2u;
    int visible = 0;
    glm::dvec3 tinted(0.0);  // the visible points' transmittances, where a pane is in the way
    // Points in one pixel compare the plane's depth at its centre with the same map values, so
    // they come out alike: on a mesh as fine as the pixels (most of a dense model's elements)
    // one test stands for all of them. Not so where a pane is in the way: its rays start at the
    // points themselves.
    std::array<glm::dvec3, 3> at;
    std::array<int, 3> pixel_x{}, pixel_y{};
    bool one_pixel = pane_depths.empty();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const glm::dvec3& b = points[k];
      at[k] = b.x * corner[0] + b.y * corner[1] + b.z * corner[2];
      pixel_x[k] = std::clamp(static_cast<int>((at[k].x - low.x) * pixels_per_unit), 0, m - 1);
      pixel_y[k] = std::clamp(static_cast<int>((at[k].y - low.y) * pixels_per_unit), 0, m - 1);
      one_pixel = one_pixel && pixel_x[k] == pixel_x[0] && pixel_y[k] == pixel_y[0];
    }
    const std::size_t tested = one_pixel ? 1 : points.size();
    for (std::size_t k = 0; k < tested; ++k) {
      const glm::dvec3& b = points[k];
      const glm::dvec3 q = at[k];
      const int x = pixel_x[k], y = pixel_y[k];
      const glm::dvec2 centre = low + (glm::dvec2(x, y) + 0.5) / pixels_per_unit;
      const double own = q.z + glm::dot(slope, centre - glm::dvec2(q));
      const std::size_t pixel = static_cast<std::size_t>(y) * m + x;
      // Whether a map shows something in front of the point. Where it shows nothing (its clear
      // depth, 0) the point sees the sky, even when its plane, extended steeply to the pixel's
      // centre, leaves the map's depth range.
      const auto in_front = [&](float depth, double by) {
        return depth != 0.0f && own > view.depth_low + (1.0 - depth) * view.depth_span + by;
      };
      // The wider margin only where the pixel's centre lies off the element (a small element, or
      // a point near its edge): on it, the map shows the element itself or what hides it.
      const bool off_element = !inside(corner, centre);
      const bool same_facing = facings[pixel] == own_facing;
      if (in_front(depths[pixel], off_element && same_facing ? same_facing_margin : margin)) {
        continue;
      }
      if (!pane_depths.empty() && in_front(pane_depths[pixel], margin)) {
        // A pane (not the point's own) lies between it and the sky: what gets through them all.
        const glm::dvec3 point =
            b.x * mesh_.corner(e, 0) + b.y * mesh_.corner(e, 1) + b.z * mesh_.corner(e, 2);
        const glm::dvec3 through = through_panes(point, w, e);
        if (through == glm::dvec3(1.0)) {
          ++visible;  // clear panes: as if they were not there, to the last bit
        } else {
          tinted += through;
        }
      } else {
        ++visible;
      }
    }
    if (one_pixel) visible *= static_cast<int>(points.size());
    // All points clear adds exactly cos, so that an unoccluded side's ratio is exactly 1.
    seen_[s] += visible == static_cast<int>(points.size())
                    ? glm::dvec3(cosine)
                    : cosine * share * (glm::dvec3(visible) + tinted);
  };
  const std::size_t sides = mesh_.side_count();
  const unsigned shares =
      static_cast<unsigned>(std::min<std::size_t>(thread_count(0), sides / kSidesPerShare + 1));
  run_shares(shares, [&](unsigned k) {
    for (std::size_t s = sides * k / shares; s < sides * (k + 1) / shares; ++s) pass(s);
  });
}

std::vector<glm::dvec3> SkyPasses::fractions() {
  // A face pressed against another sees its neighbour at its own depth, and would pass for
  // unoccluded: sealed faces get no sky, and faces lying over one another share it.
  if (!coincident_) coincident_ = std::make_unique<CoincidentFaces>(find_coincident_faces(mesh_));
  std::vector<glm::dvec3> fractions(mesh_.side_count(), glm::dvec3(0.0));
  for (std::size_t s = 0; s < fractions.size(); ++s) {
    if (coincident_->sealed[s] || !(weight_[s] > 0.0)) continue;
    glm::dvec3 fraction;
    for (int c = 0; c < 3; ++c)
      fraction[c] = seen_[s][c] == weight_[s] ? 1.0 : seen_[s][c] / weight_[s];
    fractions[s] = fraction * coincident_->own_share[s];
  }
  // A group receives as one element (element_mesh.h), the sky too: with each triangle's own sky
  // beside its group's light from the surfaces, a triangle seeing more sky than its group would
  // see more than its whole hemisphere.
  share_within_groups(mesh_, fractions);
  return fractions;
}

std::vector<glm::dvec3> sky_fractions(const ElementMesh& mesh, const SkyOptions& options,
                                      std::uint64_t* passes) {
  SkyPasses sky(mesh, options);
  sky.render(sky.total());
  if (passes) *passes += sky.done();
  return sky.fractions();
}

void add_sky_fractions(glm::dvec3 sky, std::span<const glm::dvec3> fractions,
                       std::vector<glm::dvec3>& irradiance) {
  for (std::size_t e = 0; e < irradiance.size(); ++e) irradiance[e] += sky * fractions[e];
}

std::vector<glm::dvec3> sky_irradiance(const ElementMesh& mesh, glm::dvec3 sky,
                                       const SkyOptions& options) {
  std::vector<glm::dvec3> irradiance(mesh.side_count(), glm::dvec3(0.0));
  if (sky != glm::dvec3(0.0)) add_sky_fractions(sky, sky_fractions(mesh, options), irradiance);
  return irradiance;
}

}  // namespace rad::gl
