#include "radiosity/output/exposure.h"

#include <algorithm>
#include <cmath>

namespace rad {

double luminance(glm::dvec3 rgb) {
  return 0.2126 * rgb.r + 0.7152 * rgb.g + 0.0722 * rgb.b;
}

double weighted_percentile(std::vector<LuminanceSample> samples, double percentile) {
  double total = 0.0;
  for (const LuminanceSample& sample : samples) total += sample.weight;
  if (!(total > 0.0)) return 0.0;
  const double wanted = std::clamp(percentile, 0.0, 1.0) * total;
  // A weighted quickselect, linear on average where a sort would not be: the viewer runs this
  // whenever the picture changes, on every element of the scene. The answer is the first sample,
  // in order of luminance, whose weight and the weights before it reach `wanted`; it stays in
  // [low, high), and `before` is the weight of everything ordered below `low`.
  const auto by_luminance = [](const LuminanceSample& a, const LuminanceSample& b) {
    return a.luminance < b.luminance;
  };
  std::size_t low = 0;
  std::size_t high = samples.size();
  double before = 0.0;
  while (high - low > 1) {
    const std::size_t middle = low + (high - low) / 2;
    std::nth_element(samples.begin() + low, samples.begin() + middle, samples.begin() + high,
                     by_luminance);
    double left = 0.0;
    for (std::size_t k = low; k < middle; ++k) left += samples[k].weight;
    if (before + left >= wanted) {
      high = middle;
    } else {
      before += left;
      low = middle;
    }
  }
  return samples[low].luminance;
}

double exposure_for(std::vector<LuminanceSample> samples) {
  const double level = weighted_percentile(std::move(samples), kAutoExposurePercentile);
  // Float's range bounds what the display pass can take; a black scene keeps exposure 1.
  if (!(level > 1e-30) || !std::isfinite(level)) return 1.0;
  return std::clamp(kAutoExposureLevel / level, 1e-30, 1e30);
}

std::vector<LuminanceSample> visible_samples(const ElementMesh& mesh,
                                             std::span<const glm::vec3> vertex_colors,
                                             const View& view, double aspect) {
  // The fronts' colours (a two-sided mesh's backs' follow them: vertex_colors.h).
  if (vertex_colors.size() < mesh.vertex_count()) return {};
  // Relative to the eye, for float precision far from the origin.
  const glm::dmat4 to_clip(view_projection(view, aspect, view.position));
  const glm::dvec3 forward = glm::normalize(view.forward);
  std::vector<LuminanceSample> visible;
  std::vector<LuminanceSample> all;
  // Every stride-th element: a percentile of 65,536 samples is as good as one of millions.
  const std::size_t stride = 1 + (mesh.element_count() - 1) / kMaxExposureSamples;
  const auto gather = [&](bool with_emitters) {
    for (std::size_t e = 0; e < mesh.element_count(); e += stride) {
      if (!with_emitters && mesh.emission[e] != glm::dvec3(0.0)) continue;
      glm::dvec3 color(0.0);
      for (const std::uint32_t v : mesh.element_vertices[e]) color += glm::dvec3(vertex_colors[v]);
      const double shown = luminance(color / 3.0);
      all.push_back({shown, mesh.area[e]});
      const glm::dvec3 offset = mesh.centroid[e] - view.position;
      const glm::dvec4 clip = to_clip * glm::dvec4(offset, 1.0);
      if (clip.w <= 0.0 || std::abs(clip.x) > clip.w || std::abs(clip.y) > clip.w ||
          clip.z < -clip.w || clip.z > clip.w) {
        continue;  // behind the eye, outside the picture, or beyond the near or far plane
      }
      const glm::dvec3 towards = view.orthographic ? forward : glm::normalize(offset);
      const double facing = -glm::dot(mesh.normal[e], towards);
      if (facing <= 0.0) continue;  // its back, which the one-sided solve leaves dark
      const double distance_squared = view.orthographic ? 1.0 : glm::dot(offset, offset);
      visible.push_back({shown, mesh.area[e] * facing / distance_squared});
    }
  };
  gather(false);
  // A scene where everything emits (a furnace) has only emitters to go by.
  if (all.empty()) gather(true);
  return visible.empty() ? all : visible;
}

double auto_exposure(const ElementMesh& mesh, std::span<const glm::vec3> vertex_colors,
                     const View& view, double aspect) {
  return exposure_for(visible_samples(mesh, vertex_colors, view, aspect));
}

}  // namespace rad
