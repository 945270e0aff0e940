#include "opapack/learning/replay.hpp"

#include <algorithm>
#include <cmath>

#include "opapack/core/error.hpp"

namespace opapack::learning {

PrioritizedReplay::PrioritizedReplay(std::size_t capacity, double alpha) : capacity_(capacity), leaves_(1), alpha_(alpha) {
  if (capacity == 0) throw_usage("replay capacity must be at least 1");
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw_usage("replay alpha " + std::to_string(alpha) + " is outside [0, 1]");
  while (leaves_ < capacity_) leaves_ *= 2;
  tree_.assign(2 * leaves_, 0.0);
}

void PrioritizedReplay::set(std::size_t slot, double priority) {
  std::size_t node = leaves_ + slot;
  tree_[node] = priority;
  for (node /= 2; node >= 1; node /= 2) tree_[node] = tree_[2 * node] + tree_[2 * node + 1];
}

std::size_t PrioritizedReplay::push() {
  const std::size_t slot = next_;
  set(slot, max_priority_);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  return slot;
}

void PrioritizedReplay::update(std::size_t slot, double td_error) {
  if (slot >= size_) throw_internal("replay: update of empty slot " + std::to_string(slot));
  const double priority = std::pow(std::abs(td_error) + 1e-3, alpha_);
  max_priority_ = std::max(max_priority_, priority);
  set(slot, priority);
}

double PrioritizedReplay::probability(std::size_t slot) const { return tree_[leaves_ + slot] / tree_[1]; }

void PrioritizedReplay::sample(std::size_t count, double beta, Rng& rng, std::vector<std::size_t>& slots,
                               std::vector<double>& weights) const {
  if (size_ == 0 || tree_[1] <= 0) throw_internal("replay: sampling from an empty memory");
  slots.resize(count);
  weights.resize(count);
  const double total = tree_[1];
  const double slice = total / static_cast<double>(count);
  double max_weight = 0;
  for (std::size_t i = 0; i < count; ++i) {
    double target = std::min((static_cast<double>(i) + rng.uniform01()) * slice, std::nextafter(total, 0.0));
    std::size_t node = 1;
    while (node < leaves_) {
      const double left = tree_[2 * node];
      if (target < left || tree_[2 * node + 1] <= 0) {
        node = 2 * node;
      } else {
        target -= left;
        node = 2 * node + 1;
      }
    }
    std::size_t slot = node - leaves_;
    if (slot >= size_ || tree_[node] <= 0) slot = size_ - 1;  // float rounding at the right edge
    slots[i] = slot;
    const double p = tree_[leaves_ + slot] / total;
    weights[i] = std::pow(static_cast<double>(size_) * p, -beta);
    max_weight = std::max(max_weight, weights[i]);
  }
  for (auto& w : weights) w /= max_weight;
}

}  // namespace opapack::learning
