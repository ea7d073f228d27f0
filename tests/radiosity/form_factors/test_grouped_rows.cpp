// Rows pooled per element group (radiosity/form_factors/grouped_rows.h).
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "radiosity/form_factors/grouped_rows.h"
#include "radiosity/mesh/element_mesh.h"
#include "tests/support/counting_source.h"
#include "tests/support/element_mesh_builder.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;

// A row over three quarters of the sides, fronts and backs, with random factors and tints, and a
// split over the given receivers where it reaches them.
class RandomRows final : public rad::test::CountingSource {
 public:
  RandomRows(const rad::ElementMesh& mesh, std::vector<std::uint32_t> split_sides)
      : CountingSource("random"), mesh_(mesh), split_sides_(std::move(split_sides)) {}

 private:
  void fill_row(std::uint32_t shooter, double, rad::FormFactorRow& row) override {
    std::mt19937 random(shooter);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    row.split_width = 3;
    for (std::uint32_t side = 0; side < mesh_.side_count(); ++side) {
      if (unit(random) < 0.25) continue;  // a quarter of the sides unseen
      row.receivers.push_back(side);
      row.factors.push_back(1e-4 * (0.1 + unit(random)));
      row.tint.push_back(dvec3(unit(random), unit(random), unit(random)));
      for (const std::uint32_t split : split_sides_) {
        if (split != side) continue;
        row.split_positions.push_back(static_cast<std::uint32_t>(row.receivers.size() - 1));
        const double a = unit(random), b = unit(random) * (1.0 - a);
        row.split_weights.insert(row.split_weights.end(), {a, b, 1.0 - a - b});
      }
    }
    row.blocked = 0.125;
    row.open = dvec3(0.25, 0.5, 0.75);
  }
  const rad::ElementMesh& mesh_;
  std::vector<std::uint32_t> split_sides_;
};

TEST(GroupedRows, AGroupIsOneEntryWithItsSidesFactorsAndTintsAndASplitGroupKeepsItsSides) {
  const rad::ElementMesh mesh = rad::test::grouped_double_sided_floor();
  ASSERT_TRUE(mesh.grouped());
  ASSERT_TRUE(mesh.two_sided());
  // A group of six or more elements whose first four fronts' factors split wherever a row
  // reaches them, and the others pooled.
  std::uint32_t split_group = 0;
  while (mesh.group_size(split_group) < 6) ++split_group;
  const std::uint32_t first = mesh.group_first_element[split_group];
  const std::vector<std::uint32_t> split_sides = {first, first + 1, first + 2, first + 3};
  RandomRows inner(mesh, split_sides);
  rad::GroupedRows grouped(mesh, inner);

  std::size_t pooled_entries = 0, inner_entries = 0;
  for (std::uint32_t shooter = 0; shooter < 3; ++shooter) {
    rad::FormFactorRow plain, pooled;
    inner.compute_row(shooter, plain);
    grouped.compute_row(shooter, pooled);
    inner_entries += plain.receivers.size();
    pooled_entries += pooled.receivers.size();
    EXPECT_EQ(pooled.blocked, plain.blocked);
    EXPECT_EQ(pooled.open, plain.open);
    EXPECT_NEAR(pooled.sum(), plain.sum(), 1e-15);
    // Per group slot: the factors and the tinted factors summed, in the plain row and the pooled.
    std::map<std::uint32_t, std::pair<double, dvec3>> plain_slots, pooled_slots;
    for (std::size_t k = 0; k < plain.receivers.size(); ++k) {
      auto& [factor, tinted] = plain_slots[mesh.group_slot(plain.receivers[k])];
      factor += plain.factors[k];
      tinted += plain.factor(k);
    }
    std::map<std::uint32_t, int> entries;
    for (std::size_t k = 0; k < pooled.receivers.size(); ++k) {
      const std::uint32_t side = pooled.receivers[k];
      const std::uint32_t group = mesh.element_group[mesh.side_element(side)];
      const std::uint32_t slot = mesh.group_slot(side);
      ++entries[slot];
      if (group != split_group || mesh.is_back(side)) {
        // The group's first side names it.
        EXPECT_EQ(side, mesh.side_of(mesh.group_first_element[group], mesh.is_back(side)));
      }
      auto& [factor, tinted] = pooled_slots[slot];
      factor += pooled.factors[k];
      tinted += pooled.factor(k);
    }
    ASSERT_EQ(pooled_slots.size(), plain_slots.size());
    for (const auto& [slot, sums] : plain_slots) {
      const auto& [factor, tinted] = pooled_slots.at(slot);
      EXPECT_NEAR(factor, sums.first, 1e-18) << "slot " << slot;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(tinted[c], sums.second[c], 1e-18) << "slot " << slot;
      const bool one_by_one = slot == split_group && !plain.split_positions.empty();
      if (!one_by_one) {
        EXPECT_EQ(entries.at(slot), 1) << "slot " << slot;
      }
    }
    // The split receivers keep their entries and their weights, at their new positions.
    ASSERT_EQ(pooled.split_width, 3u);
    ASSERT_EQ(pooled.split_positions.size(), plain.split_positions.size());
    ASSERT_EQ(pooled.split_weights, plain.split_weights);
    for (std::size_t k = 0; k < plain.split_positions.size(); ++k) {
      EXPECT_EQ(pooled.receivers[pooled.split_positions[k]],
                plain.receivers[plain.split_positions[k]]);
      EXPECT_EQ(pooled.factors[pooled.split_positions[k]], plain.factors[plain.split_positions[k]]);
    }
    if (!plain.split_positions.empty()) {
      // Every side of the split group the row reaches keeps its own entry, not only the split ones.
      std::size_t reached = 0;
      for (const std::uint32_t side : plain.receivers) {
        reached += !mesh.is_back(side) && mesh.element_group[side] == split_group;
      }
      EXPECT_EQ(entries.at(split_group), static_cast<int>(reached));
    }
  }
  // Groups of several elements, most of whose sides a row reaches: the rows are several times
  // shorter.
  EXPECT_LT(3 * pooled_entries, inner_entries);
  EXPECT_EQ(grouped.entries_pooled(), inner_entries - pooled_entries);
}

TEST(GroupedRows, AGroupSeenThroughGlassWithFactorsOfZeroKeepsAFiniteTint) {
  // A row may hold factors of 0: the near field scales the far receivers to nothing where the
  // near ones fill the hemisphere, and shadow rays may find a near receiver hidden. Pooled
  // through glass, their tints weighted by their factors would be 0 / 0, and a NaN in one row
  // spreads to every element (the gas station's bake stopped with an unshot fraction of NaN).
  const rad::ElementMesh mesh = rad::test::grouped_double_sided_floor();
  std::uint32_t group = 0;
  while (mesh.group_size(group) < 3) ++group;
  const std::uint32_t first = mesh.group_first_element[group];
  rad::FormFactorRow row;
  row.receivers = {first + 1, first + 2};
  row.factors = {0.0, 0.0};
  row.tint = {dvec3(0.5), dvec3(0.25)};
  class Fixed final : public rad::test::CountingSource {
   public:
    explicit Fixed(rad::FormFactorRow row) : CountingSource("fixed"), row_(std::move(row)) {}

   private:
    void fill_row(std::uint32_t, double, rad::FormFactorRow& row) override { row = row_; }
    rad::FormFactorRow row_;
  } inner(row);
  rad::GroupedRows grouped(mesh, inner);
  rad::FormFactorRow pooled;
  grouped.compute_row(0, pooled);
  ASSERT_EQ(pooled.receivers, std::vector<std::uint32_t>{first});
  EXPECT_EQ(pooled.factors[0], 0.0);
  EXPECT_EQ(pooled.tint[0], dvec3(0.5));
}

TEST(GroupedRows, RowsOfAMeshWithoutGroupsPassUnchanged) {
  rad::Scene scene;
  const auto grey = rad::test::add_material(scene, "grey", dvec3(0.5));
  rad::test::add_grid_quad(scene, dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(1, 1, 0), dvec3(0, 1, 0),
                           grey, 4);
  rad::MeshingOptions meshing;
  meshing.max_edge = 0.1;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  ASSERT_FALSE(mesh.grouped());
  RandomRows inner(mesh, {1});
  rad::GroupedRows grouped(mesh, inner);
  rad::FormFactorRow plain, pooled;
  inner.compute_row(1, plain);
  grouped.compute_row(1, pooled);
  EXPECT_EQ(pooled.receivers, plain.receivers);
  EXPECT_EQ(pooled.factors, plain.factors);
  EXPECT_EQ(pooled.tint, plain.tint);
  EXPECT_EQ(pooled.split_positions, plain.split_positions);
  EXPECT_EQ(grouped.entries_pooled(), 0u);
}

}  // namespace
