#pragma once
/// @file
/// A minimal parallel loop for embarrassingly parallel work (evaluation sequences).

#include <cstddef>
#include <functional>

namespace opapack {

/// Calls body(index, worker) for every index in [0, count) on `workers` threads (0 means one per
/// hardware core). `worker` in [0, workers) lets the body use per-worker scratch. Indices are
/// handed out in increasing order; results must not depend on which worker ran them. The first
/// exception thrown by a body stops the hand-out and is rethrown here.
void parallel_for(std::size_t count, std::size_t workers,
                  const std::function<void(std::size_t index, std::size_t worker)>& body);

/// The worker count parallel_for uses for `requested` (0: hardware cores, at least 1).
std::size_t resolve_workers(std::size_t requested);

}  // namespace opapack
