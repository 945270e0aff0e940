#pragma once
/// @file
/// Proportional prioritised replay (Schaul et al. 2016) over a ring of `capacity` slots: a
/// sum tree gives O(log n) updates and stratified sampling. It stores priorities only; the
/// trainer keeps the transitions in a ring of the same capacity.

#include <cstddef>
#include <vector>

#include "opapack/core/rng.hpp"

namespace opapack::learning {

class PrioritizedReplay {
 public:
  /// @param alpha how strongly priorities shape sampling (0: uniform).
  /// @throws Error(kUsage) when capacity is 0 or alpha is outside [0, 1].
  PrioritizedReplay(std::size_t capacity, double alpha = 0.6);

  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return size_; }
  /// Takes the next ring slot (overwriting the oldest when full) at the highest priority seen,
  /// so new transitions are replayed at least once soon. Returns the slot.
  std::size_t push();
  /// Sets a slot's priority from its TD error: (|error| + 1e-3)^alpha.
  void update(std::size_t slot, double td_error);
  /// `count` slots, one from each of `count` equal slices of the total priority, with their
  /// importance weights (N P(i))^-beta normalised by the largest weight of the batch.
  /// @throws Error(kInternal) when the memory is empty.
  void sample(std::size_t count, double beta, Rng& rng, std::vector<std::size_t>& slots, std::vector<double>& weights) const;
  /// Sampling probability of a slot (for tests).
  double probability(std::size_t slot) const;

 private:
  void set(std::size_t slot, double priority);
  std::size_t capacity_;
  std::size_t leaves_;  ///< power of two >= capacity
  double alpha_;
  std::vector<double> tree_;  ///< 2 * leaves_, node 1 is the root
  std::size_t next_ = 0, size_ = 0;
  double max_priority_ = 1.0;
};

}  // namespace opapack::learning
