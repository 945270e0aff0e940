#pragma once
/// @file
/// A packing episode one step at a time, for learning outside opapack's trainer (the Python
/// module's `Env` is this class): the observation the learned policies see, the candidate
/// placements of every buffered object as one flat action set, and the OPA reward of each step.
///
/// Frames and units are the packing model's: the container frame has its origin at the inner
/// floor's corner, x along the width, z up; grids are nx x ny, row-major over x; heights in the
/// observation's maps are divided by the container height H (BufferObservation). Torch-free.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "opapack/learning/config.hpp"
#include "opapack/learning/observation.hpp"
#include "opapack/learning/reward.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/simulator.hpp"

namespace opapack::learning {

struct EnvironmentOptions {
  std::size_t buffer_size = 10;  ///< k, objects visible at once, 1..100
  RewardConfig reward;           ///< the weights theta, lambda, beta of the OPA reward
  /// d_close (metres) of the reward's avoidance term and of the observation's avoidance
  /// features, and the contact tolerance of the support graph.
  packing::MetricsConfig metrics;
  std::size_t max_candidates = 500;  ///< per buffered object, lowest first (packing::CandidateOptions)
  int points = 32;                   ///< surface points per object in table()
  /// @throws Error(kUsage) naming the field and value when out of range.
  void validate() const;
};

/// The candidate placements of every buffered object that fits, slot by slot in buffer order,
/// each slot's in generate_candidates' order (z, orientation, x, y).
struct CandidateSet {
  std::vector<std::size_t> slots;              ///< [n]: the buffer slot each candidate places
  std::vector<packing::Placement> placements;  ///< [n]
  std::size_t size() const { return placements.size(); }
  /// The index of the candidate placing buffer slot `slot` at `placement`, or nullopt.
  std::optional<std::size_t> find(std::size_t slot, const packing::Placement& placement) const;
};

/// The learned policies' features of every candidate of a CandidateSet, as in CandidateObservation.
struct CandidateFeatures {
  std::vector<float> pose;   ///< [n, kPose]
  std::vector<float> place;  ///< [n, kPlace]
};

struct EnvironmentStep {
  StepReward reward;
  packing::StepOutcome outcome;  ///< objects that fell out or moved while settling (physics)
  bool terminated = false;       ///< no buffered object fits anywhere, or none is left
};

class Environment {
 public:
  /// Keeps `model` (which keeps a reference to its catalog: the caller keeps that alive) and
  /// owns `simulator` (packing::NoPhysics, or Bullet from eval::make_simulator).
  /// @throws Error(kUsage) for bad options or a null model or simulator.
  Environment(std::shared_ptr<const packing::PackingModel> model, std::unique_ptr<packing::Simulator> simulator,
              const EnvironmentOptions& options = {});

  /// Starts an episode over `sequence` (catalog indices): an empty container, the first
  /// buffer_size objects in the buffer.
  /// @throws Error(kUsage) naming the first index the model does not hold, or an empty sequence.
  void reset(std::vector<std::size_t> sequence);
  /// Places candidate `index` of candidates(): settles it (physics), takes the next object of
  /// the sequence into the buffer, earns the step's reward and observes the new state.
  /// @throws Error(kUsage) naming the index when it is out of range, and before reset() or after
  /// the episode terminated.
  EnvironmentStep step(std::size_t index);
  /// Places buffer slot `slot` in orientation `orientation` with its footprint's first cell at
  /// (x, y), at its placement height: any valid placement, candidate or not.
  /// @throws Error(kUsage) naming the value when the slot, orientation or cell is out of range
  /// or the object does not fit there under the lid; as step(index) otherwise.
  EnvironmentStep step(std::size_t slot, int orientation, int x, int y);

  const packing::PackingModel& model() const { return *model_; }
  const std::shared_ptr<const packing::PackingModel>& shared_model() const { return model_; }
  const EnvironmentOptions& options() const { return options_; }
  /// @throws Error(kUsage) before the first reset().
  const packing::PackingState& state() const;
  const BufferObservation& observation() const { return observation_; }
  /// H_D^b of every buffer slot, [observation().slots, nx, ny], divided by H (avoidance_maps).
  const std::vector<float>& avoidance() const { return avoidance_; }
  const CandidateSet& candidates() const { return candidates_; }
  /// The features of candidates(), computed on the first call after each reset() or step()
  /// (they cost about as much as the candidates themselves, and a policy of one's own may not
  /// need them).
  const CandidateFeatures& candidate_features();
  const ObjectTable& table() const { return table_; }
  bool terminated() const { return terminated_; }
  std::size_t steps() const { return steps_; }           ///< placements this episode
  std::uint64_t episode() const { return episode_; }     ///< resets so far, 0 before the first
  std::size_t close_pairs() const { return pairs_.size(); }  ///< close avoidance pairs in the box now

 private:
  void observe();
  /// @throws Error(kUsage) before the first reset() and after the episode terminated.
  void check_steppable() const;
  EnvironmentStep execute(std::size_t slot, const packing::Placement& placement);

  std::shared_ptr<const packing::PackingModel> model_;
  std::unique_ptr<packing::Simulator> simulator_;
  EnvironmentOptions options_;
  ObjectTable table_;
  Observer observer_;
  std::optional<packing::PackingState> state_;
  BufferObservation observation_;
  std::vector<float> avoidance_;
  CandidateSet candidates_;
  CandidateFeatures features_;
  bool features_ready_ = false;
  std::vector<packing::Placement> slot_placements_;  ///< scratch, kept to allocate once
  CandidateObservation slot_candidates_;
  AvoidancePairs pairs_;
  bool terminated_ = true;
  std::size_t steps_ = 0;
  std::uint64_t episode_ = 0;
};

}  // namespace opapack::learning
