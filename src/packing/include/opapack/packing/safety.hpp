#pragma once
/// @file
/// Hard safety for any method (`--safety hard`): a policy that only makes placements that keep
/// every avoidance pair apart, looks a few placements ahead over the visible buffer so that the
/// buffer keeps safe places, and leaves an object with no safe place in the buffer (put aside).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "opapack/packing/policy.hpp"
#include "opapack/packing/simulator.hpp"

namespace opapack::packing {

struct SafetyOptions {
  double close_distance_m = 0.01;  ///< d_close, metres: no avoided pair may come this close
  /// Placements the search looks at per branch, the choice included: 1 is the one-step mask
  /// (the method's best safe choice); d > 1 rates each of the method's best `width` safe
  /// choices by how many buffered objects keep a safe place over the d - 1 placements after it.
  int lookahead_depth = 2;
  int lookahead_width = 3;  ///< safe choices tried per search node, best first by the method
  /// Kept beyond d_close when planning, metres: in physics, objects settle after they are
  /// placed, and a planned gap just over d_close closes.
  double margin_m = 0.0;
  /// The distance hard safety plans with: d_close plus the margin.
  double planning_distance_m() const { return close_distance_m + margin_m; }
  /// @throws Error(kUsage) naming the field and value when out of range (depth 1..4, width
  /// 1..16, close distance positive and finite, margin 0..0.1 m).
  void validate() const;
};

/// Whether `placement`, made in `state`, is safe: it brings its object within d_close (plus
/// 10 um, against rounding) of no packed object it must avoid (breaks_avoidance, by the exact
/// convex-part distance of the metric), and it puts no weight on an object the model's rules protect from loads
/// (PackingModel::rules(): "nothing on top of", and the fragile load limit counting the load
/// it passes down through the objects it rests on).
bool is_safe_placement(const PackingModel& model, const PackingState& state, const Placement& placement,
                       double close_distance_m);

/// Buffered objects (buffer slots) that have a valid candidate placement (generate_candidates)
/// but no safe one: at the end of a hard-mode episode, the objects put aside for safety rather
/// than for want of room.
std::vector<std::size_t> unsafe_only_slots(const PackingModel& model, const PackingState& state, double close_distance_m);

/// Wraps a policy so that it never makes an unsafe placement (is_safe_placement). It decides by
/// the wrapped policy's own ranking (Policy::rank) with safety as the filter. At depth 1 the
/// choice is the wrapped policy's best safe choice. Deeper, each of its best `width` safe
/// choices is tried on a copy of the state, followed by the best `width` safe choices after it
/// (depth - 1 placements in all), and rated by the number of buffered objects with a safe
/// candidate placement after each placement of the path, summed along the best path; the
/// highest rating wins, ties going to the wrapped policy's order. The search plans over the
/// visible buffer only: it assumes nothing about objects not yet seen (no refill on the path).
/// kNoPlacement when no buffered object has a safe placement: the objects left in the buffer
/// are put aside. With a `predictor` (a physics simulator: Simulator::predict), the choices are
/// tried in the order of their rating, then the method's next best safe choices up to
/// kPredictedChoices, then each buffered object's own two best, and the first whose predicted
/// settled scene adds no close avoidance pair is made; kNoPlacement when none passes. Its name is the wrapped policy's; reports record
/// the safety mode.
class HardSafetyPolicy final : public Policy {
 public:
  /// Choices whose settling hard safety predicts, at most, per decision.
  static constexpr std::size_t kPredictedChoices = 8;
  /// @throws Error(kUsage) when `inner` is null or the options are out of range.
  HardSafetyPolicy(std::unique_ptr<Policy> inner, const SafetyOptions& options, std::unique_ptr<Simulator> predictor = nullptr);
  std::string name() const override;
  void reset(const PackingModel& model, const PackingState& state) override;
  Decision decide(const PackingModel& model, const PackingState& state) override;
  /// The wrapped policy's ranking among the safe choices that `admissible` also accepts (no
  /// lookahead: a ranking is one step).
  void rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
            std::vector<ScoredChoice>& out) override;

 private:
  /// Rating of `state`, reached by a placement at search level `level` - 1, with `plies`
  /// placements left to look at (the one that reached it included), as described above.
  int rate(const PackingModel& model, const PackingState& state, int plies, std::size_t level);
  int objects_with_safe_place(const PackingModel& model, const PackingState& state);
  /// The search's state at `level`, set to a copy of `from`.
  PackingState& scratch_state(std::size_t level, const PackingState& from);
  /// Whether the predicted scene after `choice` has no more close avoidance pairs than now.
  bool settles_safely(const PackingModel& model, const PackingState& state, const ScoredChoice& choice, int pairs_now);
  std::unique_ptr<Policy> inner_;
  SafetyOptions options_;
  std::unique_ptr<Simulator> predictor_;
  std::vector<PackingState> predicted_;  ///< one, reused
  std::vector<ScoredChoice> own_;        ///< one object's best choices, when the predictor rejected the others
  std::vector<std::vector<ScoredChoice>> ranked_;  ///< per search level, reused
  std::vector<PackingState> states_;               ///< per search level, reused
  std::vector<Placement> candidates_;
  /// Per buffered object (serial), a safe placement it had in some state of the search,
  /// checked again before it counts (objects_with_safe_place).
  std::vector<std::pair<std::uint64_t, Placement>> witnesses_;
};

}  // namespace opapack::packing
