#pragma once
// The form factors the solver uses by default, assembled in one place: the GPU hemicube, its
// near field made exact (radiosity/form_factors/near_field.h), the factors taken at the
// receivers (radiosity/form_factors/receiver_side.h) and rows kept for repeated shooters
// (radiosity/form_factors/form_factor_cache.h). The GL context must be current while it is used.

#include <cstddef>
#include <functional>
#include <memory>

#include "radiosity/form_factors/form_factor_cache.h"
#include "radiosity/form_factors/near_field.h"
#include "radiosity/form_factors/receiver_side.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl_turns.h"
#include "renderer/hemicube/hemicube.h"

namespace rad::gl {

// Puts another source around the hemicube's own rows, the only part of the stack that draws: a
// caller that must hold a lock around GL work (the viewer's worker) holds it there alone, and
// the near field, the receivers' factors and the cache run outside it.
using HemicubeWrapper =
    std::function<std::unique_ptr<FormFactorSource>(FormFactorSource& hemicube)>;

class HemicubeFormFactors final : public FormFactorSource {
 public:
  // `progress` follows the near field's set-up, the long part (coincident_faces.h). The
  // hemicube is made and dropped through `gl_section`; the rest of the set-up (its culling
  // hierarchy, the near field's search for coincident faces: seconds on a large scene) runs
  // outside it.
  HemicubeFormFactors(const ElementMesh& mesh, const HemicubeOptions& options,
                      std::size_t cache_budget_bytes = FormFactorCache::kDefaultBudget,
                      const SetupProgress& progress = {},
                      const ReceiverSideOptions& receiver_side = {},
                      const HemicubeWrapper& wrap_hemicube = {}, GlSection gl_section = {})
      : hemicube_(make_hemicube(mesh, options, std::move(gl_section))),
        wrapped_(wrap_hemicube ? wrap_hemicube(*hemicube_) : nullptr),
        near_field_(mesh, wrapped_ ? *wrapped_ : static_cast<FormFactorSource&>(*hemicube_),
                    NearFieldCorrection::kDefaultReach, progress),
        receiver_side_(mesh, near_field_, &near_field_.coincident_faces(), receiver_side),
        cache_(receiver_side_, mesh.shooter_count(), cache_budget_bytes) {}

  FormFactorTraits traits() const override { return cache_.traits(); }

  // Hemicubes actually rendered (repeated shooters need none).
  std::uint64_t hemicubes_rendered() const { return hemicube_->rows_computed(); }
  const Hemicube& hemicube() const { return *hemicube_; }
  const FormFactorCache& cache() const { return cache_; }
  const ReceiverSideFormFactors& receiver_side() const { return receiver_side_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override {
    cache_.compute_rows(shooters, rows, importance);
  }

  // Dropped through the GL section it was made in, also when a later member's set-up throws.
  using OwnedHemicube = std::unique_ptr<Hemicube, std::function<void(Hemicube*)>>;
  static OwnedHemicube make_hemicube(const ElementMesh& mesh, const HemicubeOptions& options,
                                     GlSection gl_section) {
    std::unique_ptr<Bvh> hierarchy =
        options.hierarchical_culling ? Hemicube::culling_hierarchy(mesh) : nullptr;
    Hemicube* hemicube = nullptr;
    run_gl(gl_section, [&] { hemicube = new Hemicube(mesh, options, std::move(hierarchy)); });
    return OwnedHemicube(
        hemicube, [gl_section](Hemicube* made) { run_gl(gl_section, [made] { delete made; }); });
  }

  OwnedHemicube hemicube_;
  std::unique_ptr<FormFactorSource> wrapped_;  // around hemicube_; null for none
  NearFieldCorrection near_field_;
  ReceiverSideFormFactors receiver_side_;
  FormFactorCache cache_;
};

}  // namespace rad::gl
