#pragma once
/// @file
/// The explicit, seeded random generator every random choice in opapack goes through.
/// Output is identical on every platform and standard library: the engine is std::mt19937_64
/// (its sequence is fixed by the C++ standard) and the distributions are implemented here,
/// not taken from <random> (whose distributions are implementation-defined).

#include <cstdint>
#include <random>

namespace opapack {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// A raw 64-bit draw.
  std::uint64_t next_u64() { return engine_(); }
  /// Uniform integer in [0, n). @throws Error(kInternal) when n == 0.
  std::uint64_t uniform_index(std::uint64_t n);
  /// Uniform integer in [lo, hi], inclusive. @throws Error(kInternal) when lo > hi.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi);
  /// Uniform double in [0, 1), 53 random bits.
  double uniform01();
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// A normal draw with the given mean and standard deviation, by Box-Muller on two uniform
  /// draws (libm's log and cos: the same on every platform whose libm rounds them correctly).
  double normal(double mean, double sigma);

  /// A seed for an independent stream, derived from (seed, stream) by SplitMix64 mixing. Used so
  /// that sequence i of an evaluation has the same objects whatever the thread count.
  static std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

 private:
  std::mt19937_64 engine_;
};

}  // namespace opapack
