#pragma once
/// @file
/// The OPA reward of one step (docs/learning.md), for the object just placed:
///   R = theta * V_b / V_container - lambda * N_frag(b) * w_b - beta * A(b)
/// N_frag(b): fragile objects that receive any part of b's weight through the support graph;
/// w_b: b's weight over the weight of a container full of water; A(b): 1 when the step brings
/// two objects that must avoid each other within d_close (b and a packed object; in physics also
/// two objects pushed together while settling). An object that fell out of the container earns
/// 0 (and is still charged for a pair its fall made).

#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/learning/config.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::learning {

struct StepReward {
  double compactness = 0;  ///< theta * V_b / V
  double fragility = 0;    ///< lambda * N_frag * w_b (subtracted)
  double avoidance = 0;    ///< beta * A (subtracted)
  int fragile_loaded = 0;  ///< N_frag(b)
  bool avoidance_broken = false;  ///< A: this step made a close avoidance pair
  double total() const { return compactness - fragility - avoidance; }
};

/// The close avoidance pairs of one episode's scene, kept up to date step by step, so that a
/// step is charged for each pair it makes. Without physics only the placed object can make one
/// (A(b) of the paper); with physics a settling object can also push packed objects together,
/// and the step that pushed them is charged.
class AvoidancePairs {
 public:
  void reset();
  /// Re-tests every object of `placed` whose pose or `inside` changed since the last call (the
  /// objects added since included) against every other, by exact convex-part distance.
  /// Returns whether a close avoidance pair appeared that was not there before.
  bool update(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed, double close_distance_m);
  std::size_t size() const { return pairs_.size(); }  ///< close avoidance pairs now

 private:
  std::vector<Eigen::Isometry3d> poses_;  ///< as of the last update, per placed object
  std::vector<bool> inside_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_, previous_;  ///< sorted, first < second
  std::vector<std::size_t> changed_;
};

/// The reward for the object at index `b` of `placed` (the one placed last), on the scene as it
/// is (settled in physics mode); `pairs` follows the episode and gives A.
/// @throws Error(kInternal) when b is out of range.
StepReward step_reward(const packing::PackingModel& model, const std::vector<packing::PlacedObject>& placed, std::size_t b,
                       AvoidancePairs& pairs, const RewardConfig& reward, const packing::MetricsConfig& metrics = {});

}  // namespace opapack::learning
