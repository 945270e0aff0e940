#pragma once
/// @file
/// The policy interface the episode runner is handed: heuristics here, learned policies in the
/// learning module.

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

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string name() const = 0;
  /// Called once at the start of an episode, before the first decide(). Allocates scratch.
  virtual void reset(const PackingModel& model, const PackingState& state) = 0;
  /// Chooses a buffered object and a valid placement for it, or kNoPlacement.
  virtual Decision decide(const PackingModel& model, const PackingState& state) = 0;
};

/// The heuristics of the method table: "firstfit", "dbl", "minz", "hm".
const std::vector<std::string>& heuristic_names();
/// @throws Error(kUsage) "unknown method 'X' (known: ...)" for any other name.
std::unique_ptr<Policy> make_heuristic(const std::string& name);

}  // namespace opapack::packing
