#pragma once
// Records what every benchmark report must carry: seed, host, commit, units.
#include <cstdint>

namespace opapack::bench {

inline constexpr std::uint64_t kSeed = 20261213;

/// Adds seed, host, commit and opapack version to the benchmark context (printed in the
/// header and written to --benchmark_out JSON). Times are per iteration, in the unit each
/// benchmark sets.
void add_context();

}  // namespace opapack::bench
