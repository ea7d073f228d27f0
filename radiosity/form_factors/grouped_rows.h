#pragma once
// An element group (element_mesh.h) receives as one element: the solver pools what a shot gives
// any of its sides and shares it among them by area. So a row need not name the group's sides one
// by one. GroupedRows wraps a source and pools each row per group: the group's sides become one
// entry, on the group's first side, with their factors summed (and their tints through glass
// averaged by factor). A row then holds one receiver per group, not one per scene triangle, and
// the solver's loops and the row cache (form_factor_cache.h) follow the surface, not the file:
// on a dense export, rows several times shorter.
//
// The exact near field corrects receivers triangle by triangle (near_field.h), and so do the
// factors taken at the receivers (receiver_side.h), so the pooling comes after them. A group
// with a receiver whose factor splits among the shooter's elements keeps its sides one by one:
// the solver lights each such side from the elements (progressive_solver.h), which one entry per
// group could not say. The solver treats either form alike.

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "radiosity/form_factors/form_factors.h"
#include "radiosity/mesh/element_mesh.h"

namespace rad {

class GroupedRows final : public FormFactorSource {
 public:
  // The mesh and `inner` must outlive this. On a mesh without groups the rows pass unchanged.
  GroupedRows(const ElementMesh& mesh, FormFactorSource& inner);

  FormFactorTraits traits() const override { return traits_; }

  // Pools one row as compute_rows does.
  void pool(FormFactorRow& row);

  // Receivers pooled away so far (entries in the inner rows less those in the pooled ones).
  std::uint64_t entries_pooled() const { return entries_pooled_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  const ElementMesh& mesh_;
  FormFactorSource& inner_;
  FormFactorTraits traits_;  // the inner source's
  std::uint64_t entries_pooled_ = 0;
  // Scratch of pool(), per group slot (ElementMesh::group_slot): where the slot's pooled entry is
  // in the row being made (kNone for none yet), and whether the slot keeps its sides one by one;
  // the slots touched.
  std::vector<std::uint32_t> position_;
  std::vector<std::uint8_t> one_by_one_;
  std::vector<std::uint32_t> touched_;
  FormFactorRow pooled_;
  // Per entry of pooled_, for a row through glass: its members' factors times their tints,
  // summed; whether it has two members or more.
  std::vector<glm::dvec3> tinted_;
  std::vector<std::uint8_t> merged_;
};

}  // namespace rad
