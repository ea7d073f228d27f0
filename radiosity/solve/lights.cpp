#include "radiosity/solve/lights.h"

#include <algorithm>
#include <cmath>

namespace rad {

double spot_falloff(const PunctualLight& light, double cos_angle) {
  if (light.type != PunctualLight::Type::Spot) return 1.0;
  const double cos_outer = std::cos(light.outer_cone_angle);
  const double cos_inner = std::cos(light.inner_cone_angle);
  // The spec's guard against a zero-width ramp.
  const double ramp =
      std::clamp((cos_angle - cos_outer) / std::max(1e-3, cos_inner - cos_outer), 0.0, 1.0);
  return ramp * ramp;
}

double range_window(const PunctualLight& light, double distance) {
  if (!(light.range > 0.0)) return 1.0;
  const double x = distance / light.range;
  return std::clamp(1.0 - (x * x) * (x * x), 0.0, 1.0);
}

glm::dvec3 intensity_towards(const PunctualLight& light, glm::dvec3 direction, double distance) {
  const double falloff = spot_falloff(light, glm::dot(direction, light.direction));
  if (falloff == 0.0) return glm::dvec3(0.0);
  return light.color * (light.intensity * falloff * range_window(light, distance));
}

std::vector<glm::dvec3> light_irradiance(const ElementMesh& mesh,
                                         const std::vector<PunctualLight>& lights,
                                         LightTransport& transport) {
  std::vector<glm::dvec3> flux(mesh.side_count(), glm::dvec3(0.0));  // lumens per side
  for (const PunctualLight& light : lights) {
    const glm::dvec3 power = light.color * light.intensity;
    if (power == glm::dvec3(0.0)) continue;
    if (light.type == PunctualLight::Type::Directional) {
      transport.add_parallel_flux(light.direction, power, flux);
    } else {
      transport.add_point_flux(
          light.position,
          [&light](glm::dvec3 direction, double distance) {
            return intensity_towards(light, direction, distance);
          },
          flux);
    }
  }
  for (std::size_t s = 0; s < flux.size(); ++s) {
    flux[s] /= mesh.area[mesh.side_element(s)] * kLuxPerRadiosityUnit;  // lumens -> lux -> units
  }
  return flux;
}

void add_sky_irradiance(const ElementMesh& mesh, glm::dvec3 sky, FormFactorSource& rows,
                        std::vector<glm::dvec3>& irradiance) {
  if (sky == glm::dvec3(0.0)) return;
  // Rows are per shooter: every side of a patch's front or back gets the sky its centre sees.
  const std::size_t count = mesh.shooter_count();
  const std::size_t batch = std::max<std::size_t>(1, rows.traits().preferred_batch);
  std::vector<std::uint32_t> shooters;
  std::vector<FormFactorRow> batch_rows(batch);
  for (std::size_t first = 0; first < count; first += batch) {
    shooters.clear();
    for (std::size_t p = first; p < std::min(count, first + batch); ++p) {
      shooters.push_back(static_cast<std::uint32_t>(p));
    }
    rows.compute_rows(shooters, std::span(batch_rows.data(), shooters.size()));
    for (std::size_t k = 0; k < shooters.size(); ++k) {
      // What sees neither a surface nor a surface's back sees the sky, through any panes.
      const glm::dvec3 open = batch_rows[k].open_sky();
      const auto [first, last] = mesh.shooter_sides(shooters[k]);
      for (std::uint32_t s = first; s < last; ++s) irradiance[s] += sky * open;
    }
  }
}

}  // namespace rad
