#pragma once
/// @file
/// The policy interface the episode runner is handed: heuristics here, learned policies in the
/// learning module.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "opapack/packing/state.hpp"

namespace opapack::packing {

/// "No placement fits" is an expected outcome, so it is a status, not an exception.
enum class DecisionStatus { kPlace, kNoPlacement };

struct Decision {
  DecisionStatus status = DecisionStatus::kNoPlacement;
  std::size_t buffer_slot = 0;  ///< index into PackingState::buffer()
  Placement placement;
};

/// One (buffered object, placement) choice with the policy's rating of it.
struct ScoredChoice {
  std::size_t buffer_slot = 0;  ///< index into PackingState::buffer()
  Placement placement;
  /// Higher is better, comparable within one rank() call only: the learned Q-value of the
  /// placement, or for a heuristic (which orders lexicographically, with no scalar score) minus
  /// the choice's position in its order (0, -1, -2, ...).
  double score = 0;
  bool operator==(const ScoredChoice&) const = default;
};

/// Whether a ranking may return a choice (for example: it keeps every avoidance pair apart).
/// Called only for choices good enough to enter the ranking, so it may be expensive.
using ChoiceFilter = std::function<bool(std::size_t buffer_slot, const Placement& placement)>;

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  /// Called once at the start of an episode, before the first decide(). Allocates scratch.
  virtual void reset(const PackingModel& model, const PackingState& state) = 0;
  /// Chooses a buffered object and a valid placement for it, or kNoPlacement.
  virtual Decision decide(const PackingModel& model, const PackingState& state) = 0;
  /// Up to `count` valid choices the policy rates best among those `admissible` accepts, best
  /// first, into `out` (cleared; empty when none is admissible). With a filter that accepts
  /// everything, the first is decide()'s choice. Searches over choices (hard safety, lookahead)
  /// build on this, so they work with every method.
  virtual void rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
                    std::vector<ScoredChoice>& out) = 0;
};

/// A filter that admits every choice.
const ChoiceFilter& admit_all();

/// decide() by ranking, for policies whose choice is their ranking's first: the first of
/// `policy.rank(model, state, 1, admit_all(), scratch)`, or kNoPlacement when it is empty.
Decision first_ranked(Policy& policy, const PackingModel& model, const PackingState& state, std::vector<ScoredChoice>& scratch);

/// The heuristics of the method table: "firstfit", "dbl", "minz", "hm".
const std::vector<std::string>& heuristic_names();
/// @throws Error(kUsage) "unknown method 'X' (known: ...)" for any other name.
std::unique_ptr<Policy> make_heuristic(const std::string& name);

}  // namespace opapack::packing
