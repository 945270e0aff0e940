#pragma once
/// @file
/// The episode runner: it owns the loop, asks the policy for a decision, has the simulator
/// execute it and refills the buffer, until no buffered object fits or all are placed.

#include <functional>
#include <vector>

#include "opapack/packing/policy.hpp"
#include "opapack/packing/simulator.hpp"

namespace opapack::packing {

struct EpisodeConfig {
  std::size_t buffer_size = 10;  ///< k, objects visible at once
};

struct EpisodeResult {
  PackingState final_state;
  std::vector<Placement> placements;  ///< in placement order
  std::vector<double> decision_ms;    ///< wall time of every decide() call, the last failed one included
  std::vector<double> settle_ms;      ///< wall time of every Simulator::place() call
  int fallen = 0;
  int moved = 0;
  /// Per placed object, from a physics simulator at the end (Simulator::contact_loads); nullopt
  /// without physics, where the planned poses are final.
  std::optional<std::vector<double>> contact_load_kg;
  bool ended_by_no_fit = false;       ///< false when the sequence and buffer ran out
};

/// Called with the state a policy decided in and its decision, before the decision is executed
/// and outside the timed decide() call (an AvoidanceAudit, for instance).
using DecisionInspector = std::function<void(const PackingState&, const Decision&)>;

/// Executes `decision` (a placement) in `episode.final_state` with `simulator`, and records its
/// settle time, falls, moves and placement in `episode`. The caller takes the object out of its
/// buffer. `policy` names the policy in errors.
/// @throws Error(kInternal) when the decision is not a valid placement of a buffered object.
void execute_placement(const PackingModel& model, const Decision& decision, const Policy& policy, Simulator& simulator,
                       EpisodeResult& episode);

/// Runs one episode over `sequence`; `inspect`, when set, sees every decision.
/// @throws Error(kInternal) when the policy returns an invalid placement.
EpisodeResult run_episode(const PackingModel& model, const std::vector<std::size_t>& sequence, Policy& policy,
                          Simulator& simulator, const EpisodeConfig& config = {}, const DecisionInspector& inspect = {});

}  // namespace opapack::packing
