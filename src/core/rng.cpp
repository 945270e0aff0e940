#include "opapack/core/rng.hpp"

#include <cmath>
#include <numbers>

#include "opapack/core/error.hpp"

namespace opapack {

std::uint64_t Rng::uniform_index(std::uint64_t n) {
  if (n == 0) throw_internal("Rng::uniform_index called with n = 0");
  // Rejection sampling removes the modulo bias.
  const std::uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
  std::uint64_t draw = next_u64();
  while (draw >= limit) draw = next_u64();
  return draw % n;
}

std::int64_t Rng::uniform_int(std::int64_t lo, std::int64_t hi) {
  if (lo > hi) throw_internal("Rng::uniform_int called with lo > hi");
  // In unsigned arithmetic, where wrapping is defined: hi - lo overflows int64 for wide ranges.
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo) + 1;
  const std::uint64_t offset = span == 0 ? next_u64() : uniform_index(span);  // span 0: the full 64-bit range
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(lo) + offset);
}

double Rng::uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double Rng::normal(double mean, double sigma) {
  const double u1 = 1.0 - uniform01();  // in (0, 1], so the log is finite
  const double u2 = uniform01();
  return mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::uint64_t Rng::derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace opapack
