#pragma once
// Automatic exposure: the radiosity that maps to display white, chosen from what the camera sees,
// so that a scene lit by emission 1 and one lit by emission 1000 both come out well exposed.
//
// The statistic is a high percentile of the luminance of the visible surfaces that reflect (the
// emitters are left out: a lamp may be as bright as it likes, it is what it lights that should
// be seen), each weighted by the solid angle it fills. A percentile rather than the maximum, so
// that a hot spot under a light does not darken the room; a high one, so that with the clamping
// tone map little of the picture clips.

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/view.h"

namespace rad {

// The share of the visible reflecting surface (by solid angle) that shows darker than
// kAutoExposureLevel of white (linear; 0.80 once sRGB-encoded); the rest is brighter, and only
// its brightest part clips with the clamp tone map. Chosen by eye on the Cornell box (which comes
// out close to exposure 1, where its designers' numbers put it) and on rooms lit by emission 1
// (far too dark at exposure 1); a picture of one evenly lit wall stays below 0.8 in the mean.
inline constexpr double kAutoExposurePercentile = 0.9;
inline constexpr double kAutoExposureLevel = 0.6;

// Larger meshes are sampled: every k-th element, k = ceil(elements / kMaxExposureSamples).
inline constexpr std::size_t kMaxExposureSamples = 65536;

struct LuminanceSample {
  double luminance = 0.0;  // linear, Rec. 709 weights
  double weight = 0.0;     // how much of the picture it fills
};

// Rec. 709 / sRGB luminance of a linear RGB value.
double luminance(glm::dvec3 rgb);

// The weighted `percentile` (0..1) of the samples' luminance. 0 when they weigh nothing.
double weighted_percentile(std::vector<LuminanceSample> samples, double percentile);

// The exposure (a multiplier on radiosity before tone mapping) that maps the percentile of the
// samples to kAutoExposureLevel; 1 when they are all black or weigh nothing.
double exposure_for(std::vector<LuminanceSample> samples);

// One sample per element that reflects, does not emit and faces the eye inside the view's
// frustum, weighted by the solid angle it fills (its projected area, for an orthographic view).
// The luminance is that of the mean of its corners' displayed colours (`vertex_colors`, one per
// welded vertex), so the bake and the viewer, which both show vertex colours, agree. Occlusion is
// not tested: from inside a room hardly anything hides, and from outside the hidden surfaces are
// lit much like the visible ones. When no element qualifies (a view of empty space), every
// element that does not emit counts by its area; where every element emits (a furnace), the
// emitters count.
std::vector<LuminanceSample> visible_samples(const ElementMesh& mesh,
                                             std::span<const glm::vec3> vertex_colors,
                                             const View& view, double aspect);

// exposure_for(visible_samples(...)).
double auto_exposure(const ElementMesh& mesh, std::span<const glm::vec3> vertex_colors,
                     const View& view, double aspect);

}  // namespace rad
