#include "radiosity/solve/shooter_queue.h"

namespace rad {

ShooterQueue::ShooterQueue(std::size_t count) : count_(count), leaves_(1) {
  while (leaves_ < count) leaves_ *= 2;
  nodes_.resize(2 * leaves_);
  for (std::size_t i = 0; i < leaves_; ++i) nodes_[leaves_ + i].arg = static_cast<std::uint32_t>(i);
  for (std::size_t node = leaves_ - 1; node >= 1; --node) nodes_[node].arg = nodes_[2 * node].arg;
}

void ShooterQueue::set(std::size_t element, double power) {
  std::size_t node = leaves_ + element;
  nodes_[node].max = power;
  nodes_[node].sum = power;
  for (node /= 2; node >= 1; node /= 2) {
    const Node& left = nodes_[2 * node];
    const Node& right = nodes_[2 * node + 1];
    Node& parent = nodes_[node];
    const Node& larger = right.max > left.max ? right : left;
    parent.max = larger.max;
    parent.arg = larger.arg;
    parent.sum = left.sum + right.sum;
  }
}

}  // namespace rad
