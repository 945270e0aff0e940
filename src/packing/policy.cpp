#include "opapack/packing/policy.hpp"

namespace opapack::packing {

const ChoiceFilter& admit_all() {
  static const ChoiceFilter filter = [](std::size_t, const Placement&) { return true; };
  return filter;
}

Decision first_ranked(Policy& policy, const PackingModel& model, const PackingState& state, std::vector<ScoredChoice>& scratch) {
  policy.rank(model, state, 1, admit_all(), scratch);
  Decision decision;
  if (scratch.empty()) return decision;
  decision.status = DecisionStatus::kPlace;
  decision.buffer_slot = scratch.front().buffer_slot;
  decision.placement = scratch.front().placement;
  return decision;
}

}  // namespace opapack::packing
