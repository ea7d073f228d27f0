#pragma once
// Light that comes from outside the element mesh: KHR_lights_punctual lights and a uniform sky.
// They shoot first and never receive: what they give each element is its irradiance H, and its
// first bounce rho H joins the emission as the solver's starting radiosity (progressive_solver.h).
//
// Units. The program's radiosity unit is the emissive value: a material with emission 1 has
// radiosity 1, and irradiance is measured in the same unit (a white surface under irradiance H
// has radiosity H). One unit is taken to be the exitance of a Lambertian surface of luminance
// 1 cd/m2, that is pi lux; so a light's illuminance in lux becomes irradiance in program units
// divided by pi. Lengths are metres, glTF's unit. A point light of I candela at distance d,
// straight above, gives I / (pi d^2); a directional light of E lux at incidence theta gives
// E cos(theta) / pi; a sky of radiosity S gives S times the fraction of the hemisphere that
// sees it.
//
// The geometry (how much of each element a light reaches) sits behind LightTransport,
// implemented by light_rays.h: exact solid angles and shadow rays.

#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/scene.h"

namespace rad {

// Lux per program radiosity unit (see above).
inline constexpr double kLuxPerRadiosityUnit = 3.14159265358979323846;

// KHR_lights_punctual's spot falloff at angle acos(cos_angle) off the axis: 1 inside the inner
// cone, 0 outside the outer one, and between them the spec's reference code: the cosine ramped
// linearly from cos(outer) to cos(inner), then squared (a steep fall that levels off, as the
// spec asks). Point lights: always 1.
double spot_falloff(const PunctualLight& light, double cos_angle);

// The spec's recommended windowing of the inverse square law by `range`:
// clamp(1 - (distance / range)^4, 0, 1). 1 for an infinite range (0).
double range_window(const PunctualLight& light, double distance);

// Luminous intensity (candela, RGB) of a point or spot light towards unit `direction`, at
// `distance`, with the spot falloff and the range window.
glm::dvec3 intensity_towards(const PunctualLight& light, glm::dvec3 direction, double distance);

class LightTransport {
 public:
  virtual ~LightTransport() = default;
  // For a point source at `position`: adds to flux[j] the integral of intensity(direction,
  // distance) over the solid angle in which the light sees side j unblocked (candela x
  // steradian = lumen): flux has one entry per side (element_mesh.h), and the back of a
  // one-sided element blocks but receives nothing. `intensity` may be called from several
  // threads at once.
  using Intensity = std::function<glm::dvec3(glm::dvec3 direction, double distance)>;
  virtual void add_point_flux(glm::dvec3 position, const Intensity& intensity,
                              std::vector<glm::dvec3>& flux) = 0;
  // For parallel light travelling along unit `direction` with `illuminance` (lux) across the
  // beam: adds illuminance x the beam's cross-section that lands unblocked on side j.
  virtual void add_parallel_flux(glm::dvec3 direction, glm::dvec3 illuminance,
                                 std::vector<glm::dvec3>& flux) = 0;
};

// Irradiance in program units on every side from the lights.
std::vector<glm::dvec3> light_irradiance(const ElementMesh& mesh,
                                         const std::vector<PunctualLight>& lights,
                                         LightTransport& transport);

// Adds a uniform sky of radiosity `sky` to every side's irradiance: sky x (1 - the sum of the
// row of its patch's front or back), the part of its hemisphere that sees no element.
// The rows come from `rows` (the solver's source, whose cache then keeps them for the solve).
void add_sky_irradiance(const ElementMesh& mesh, glm::dvec3 sky, FormFactorSource& rows,
                        std::vector<glm::dvec3>& irradiance);

}  // namespace rad
