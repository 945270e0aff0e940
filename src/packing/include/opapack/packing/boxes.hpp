#pragma once
/// @file
/// Packing one sequence into several boxes of the container's size (`--boxes N|auto`): one
/// buffer shared by every open box, each box with its own policy and simulator. Which box an
/// object goes to is part of the decision.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "opapack/packing/metrics.hpp"
#include "opapack/packing/runner.hpp"

namespace opapack::packing {

/// How a decision picks the box.
enum class BoxAssignment {
  /// The first open box (in opening order) whose policy has a placement: boxes fill in turn.
  kFirstBox,
  /// Every open box's policy ranks its best choice per buffered object; the Hungarian algorithm
  /// assigns objects to boxes one to one (max_score_assignment), and the best-scored pair of
  /// that assignment is placed. Scores are compared across boxes, so this suits the learned
  /// methods (Q-values); a heuristic's scores are ranks within one box.
  kHungarian,
};

struct BoxesConfig {
  std::size_t buffer_size = 10;  ///< k, objects visible at once (shared by the boxes)
  /// At most this many boxes; a new one opens when no buffered object has a placement in any
  /// open box. With `open_when_needed` there is no limit.
  std::size_t max_boxes = 1;
  bool open_when_needed = false;
  BoxAssignment assignment = BoxAssignment::kFirstBox;
};

struct BoxesResult {
  /// Per box in opening order: its final state (its own placed objects; its buffer is the
  /// shared buffer at the end), placements, decision and settle times. The sequence is in
  /// `sequence`, not in the boxes' states.
  std::vector<EpisodeResult> boxes;
  std::vector<std::size_t> sequence;
  /// The shared buffer at the end (catalog indices): objects no open box had a placement for
  /// when no further box could open.
  std::vector<std::size_t> left_in_buffer;
  std::size_t not_reached = 0;  ///< objects of the sequence never buffered
};

using PolicyFactory = std::function<std::unique_ptr<Policy>()>;
using SimulatorFactory = std::function<std::unique_ptr<Simulator>()>;

/// Packs `sequence` into up to `config.max_boxes` boxes (unbounded with open_when_needed), a
/// fresh policy and simulator per box. A box never opens while some open box has a placement,
/// and a new box that has none for any buffered object ends the packing. Every object ends
/// packed in exactly one box, in `left_in_buffer`, or not reached.
/// @throws Error(kUsage) when max_boxes is 0 without open_when_needed or buffer_size is 0;
/// Error(kInternal) when a policy returns an invalid placement.
BoxesResult run_boxes(const PackingModel& model, const std::vector<std::size_t>& sequence, const PolicyFactory& make_policy,
                      const SimulatorFactory& make_simulator, const BoxesConfig& config);

/// The metrics of a packing into several boxes: each box by compute_metrics, then summed
/// (objects, pairs, falls, moves), all-of (avoidance), the mean over boxes (compactness), the
/// mean over every fragile object of every box (pressure), and boxes_used, compactness_closed
/// and the per-box figures. Decision times are per decision step (every open box's work for
/// one placement).
SequenceMetrics compute_box_metrics(const PackingModel& model, const BoxesResult& result, const MetricsConfig& config = {});

/// The Hungarian algorithm (Kuhn-Munkres) on a rows x cols score matrix (row-major, either
/// shape): a one-to-one assignment of rows to columns that pairs as many rows as it can without
/// -infinity entries, and among those maximises the summed score. Returns, per row, its column
/// or -1.
std::vector<int> max_score_assignment(const std::vector<double>& scores, std::size_t rows, std::size_t cols);

}  // namespace opapack::packing
