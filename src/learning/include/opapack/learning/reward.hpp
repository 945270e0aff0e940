#pragma once
/// @file
/// The OPA reward of one step (docs/learning.md), for the object just placed:
///   R = theta * V_b / V_container - lambda * N_frag(b) * w_b - beta * A(b)
/// N_frag(b): fragile objects that receive any part of b's weight through the support graph;
/// w_b: b's weight over the weight of a container full of water; A(b): 1 when b is within
/// d_close of an object it must avoid. An object that fell out of the container earns 0.

#include <optional>
#include <vector>

#include "opapack/learning/config.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/simulator.hpp"

namespace opapack::learning {

struct StepReward {
  double compactness = 0;  ///< theta * V_b / V
  double fragility = 0;    ///< lambda * N_frag * w_b (subtracted)
  double avoidance = 0;    ///< beta * A (subtracted)
  int fragile_loaded = 0;  ///< N_frag(b)
  bool close_to_avoided = false;
  double total() const { return compactness - fragility - avoidance; }
};

/// The reward for the object at index `b` of `placed` (the one placed last), on the final
/// scene: the settled one when `settled` holds a physics scene, else the planned one.
/// @throws Error(kInternal) when b is out of range.
StepReward step_reward(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed, std::size_t b,
                       const std::optional<packing::SettledScene>& settled, const RewardConfig& reward,
                       const packing::MetricsConfig& metrics = {});

}  // namespace opapack::learning
