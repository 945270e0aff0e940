#include "opapack/packing/runner.hpp"

#include <chrono>

#include "opapack/core/error.hpp"

namespace opapack::packing {

void execute_placement(const PackingModel& model, const Decision& decision, const Policy& policy, Simulator& simulator,
                       EpisodeResult& episode) {
  PackingState& state = episode.final_state;
  if (decision.buffer_slot >= state.buffer().size() || state.buffer()[decision.buffer_slot].object != decision.placement.object ||
      !state.is_valid(model, decision.placement)) {
    throw_internal("policy '" + policy.name() + "' returned an invalid placement");
  }
  const auto placed_at = std::chrono::steady_clock::now();
  const StepOutcome outcome = simulator.place(model, state, decision.placement);
  episode.settle_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - placed_at).count());
  episode.fallen += outcome.fallen;
  episode.moved += outcome.moved;
  episode.placements.push_back(decision.placement);
}

EpisodeResult run_episode(const PackingModel& model, const std::vector<std::size_t>& sequence, Policy& policy,
                          Simulator& simulator, const EpisodeConfig& config, const DecisionInspector& inspect) {
  EpisodeResult result{PackingState(model, sequence, config.buffer_size), {}, {}, {}, 0, 0, std::nullopt, false};
  PackingState& state = result.final_state;
  policy.reset(model, state);
  simulator.reset(model, state);
  result.decision_ms.reserve(sequence.size() + 1);
  result.placements.reserve(sequence.size());
  result.settle_ms.reserve(sequence.size());
  while (!state.buffer().empty()) {
    const auto start = std::chrono::steady_clock::now();
    const Decision decision = policy.decide(model, state);
    result.decision_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (inspect) inspect(state, decision);
    if (decision.status == DecisionStatus::kNoPlacement) {
      result.ended_by_no_fit = true;
      break;
    }
    execute_placement(model, decision, policy, simulator, result);
    state.consume(decision.buffer_slot);
  }
  result.contact_load_kg = simulator.contact_loads(model, state);
  return result;
}

}  // namespace opapack::packing
