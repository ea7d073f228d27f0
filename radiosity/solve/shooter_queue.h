#pragma once
// Which patch shoots next: a tournament tree over the shooters' (the patches') unshot power.
// Changing one shooter's power is O(log n) and the maximum is read at the root, so choosing a
// shooter never scans all n patches. Each node also keeps the sum of its subtree, recomputed from
// its children on every update, so the total unshot power carries no drift from repeated additions
// and subtractions.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rad {

class ShooterQueue {
 public:
  explicit ShooterQueue(std::size_t count = 0);

  void set(std::size_t shooter, double power);  // power >= 0
  double power(std::size_t shooter) const { return nodes_[leaves_ + shooter].max; }
  std::size_t top() const { return nodes_[1].arg; }  // the shooter with the most power
  double top_power() const { return nodes_[1].max; }
  double total() const { return nodes_[1].sum; }
  std::size_t size() const { return count_; }

 private:
  struct Node {
    double max = 0.0;
    double sum = 0.0;
    std::uint32_t arg = 0;
  };
  std::size_t count_;
  std::size_t leaves_;  // a power of two >= count_; leaf i is node leaves_ + i
  std::vector<Node> nodes_;
};

}  // namespace rad
