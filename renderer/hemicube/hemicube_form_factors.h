#pragma once
// The form factors the solver uses by default, assembled in one place: the GPU hemicube, its
// near field made exact (radiosity/form_factors/near_field.h), the factors taken at the
// receivers (radiosity/form_factors/receiver_side.h), the rows pooled per element group
// (radiosity/form_factors/grouped_rows.h) and kept for repeated shooters
// (radiosity/form_factors/form_factor_cache.h). The GL context must be current while it is used.

#include <cstddef>
#include <functional>
#include <memory>

#include "radiosity/form_factors/form_factor_cache.h"
#include "radiosity/form_factors/grouped_rows.h"
#include "radiosity/form_factors/near_field.h"
#include "radiosity/form_factors/receiver_side.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl_turns.h"
#include "renderer/hemicube/hemicube.h"

namespace rad::gl {

class HemicubeFormFactors final : public FormFactorSource {
 public:
  // `progress` follows the near field's set-up, the long part (coincident_faces.h). The
  // hemicube is made and dropped, and draws its rows, through `options.gl_section`; the rest of
  // the set-up (its culling hierarchy, the near field's search for coincident faces: seconds on
  // a large scene), its culling and its accumulation, and the near field, the receivers'
  // factors, the pooling and the cache run outside it.
  HemicubeFormFactors(const ElementMesh& mesh, const HemicubeOptions& options,
                      std::size_t cache_budget_bytes = FormFactorCache::kDefaultBudget,
                      const SetupProgress& progress = {},
                      const ReceiverSideOptions& receiver_side = {})
      : hemicube_(make_hemicube(mesh, options)),
        near_field_(mesh, *hemicube_, NearFieldCorrection::kDefaultReach, progress),
        receiver_side_(mesh, near_field_, &near_field_.coincident_faces(), receiver_side,
                       &near_field_.bvh()),
        grouped_(mesh, receiver_side_),
        cache_(grouped_, mesh.shooter_count(), cache_budget_bytes) {}

  FormFactorTraits traits() const override { return cache_.traits(); }

  // Hemicubes actually rendered (repeated shooters need none).
  std::uint64_t hemicubes_rendered() const { return hemicube_->rows_computed(); }
  const Hemicube& hemicube() const { return *hemicube_; }
  const FormFactorCache& cache() const { return cache_; }
  const ReceiverSideFormFactors& receiver_side() const { return receiver_side_; }
  const GroupedRows& grouped_rows() const { return grouped_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override {
    cache_.compute_rows(shooters, rows, importance);
  }

  // Dropped through the GL section it was made in, also when a later member's set-up throws.
  using OwnedHemicube = std::unique_ptr<Hemicube, std::function<void(Hemicube*)>>;
  static OwnedHemicube make_hemicube(const ElementMesh& mesh, const HemicubeOptions& options) {
    std::unique_ptr<Bvh> hierarchy =
        options.hierarchical_culling ? Hemicube::culling_hierarchy(mesh) : nullptr;
    Hemicube* hemicube = nullptr;
    const GlSection& gl_section = options.gl_section;
    run_gl(gl_section, [&] { hemicube = new Hemicube(mesh, options, std::move(hierarchy)); });
    return OwnedHemicube(
        hemicube, [gl_section](Hemicube* made) { run_gl(gl_section, [made] { delete made; }); });
  }

  OwnedHemicube hemicube_;
  NearFieldCorrection near_field_;
  ReceiverSideFormFactors receiver_side_;
  GroupedRows grouped_;
  FormFactorCache cache_;
};

}  // namespace rad::gl
