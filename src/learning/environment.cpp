#include "opapack/learning/environment.hpp"

#include <cmath>
#include <string>

#include "opapack/core/error.hpp"

namespace opapack::learning {
namespace {

ObserverOptions observer_options(const EnvironmentOptions& options) {
  ObserverOptions o;
  o.close_distance_m = options.metrics.close_distance_m;
  o.contact_tolerance_m = options.metrics.contact_tolerance_m;
  o.max_candidates = options.max_candidates;
  return o;
}

const packing::PackingModel& checked(const std::shared_ptr<const packing::PackingModel>& model) {
  if (!model) throw_usage("environment: no packing model");
  return *model;
}

}  // namespace

void EnvironmentOptions::validate() const {
  const auto weight = [](const char* name, double value) {
    if (!std::isfinite(value) || value < 0) throw_usage(std::string("environment: reward weight ") + name + " " + std::to_string(value) + " is not a finite number >= 0");
  };
  weight("theta", reward.theta);
  weight("lambda", reward.lambda);
  weight("beta", reward.beta);
  if (buffer_size < 1 || buffer_size > 100) throw_usage("environment: buffer size " + std::to_string(buffer_size) + " is outside 1..100");
  if (!(metrics.close_distance_m > 0) || !std::isfinite(metrics.close_distance_m)) {
    throw_usage("environment: close distance " + std::to_string(metrics.close_distance_m) + " m is not positive");
  }
  if (max_candidates < 1) throw_usage("environment: max candidates must be at least 1");
  if (points < 1) throw_usage("environment: points " + std::to_string(points) + " must be at least 1");
}

std::optional<std::size_t> CandidateSet::find(std::size_t slot, const packing::Placement& placement) const {
  for (std::size_t i = 0; i < placements.size(); ++i) {
    if (slots[i] == slot && placements[i] == placement) return i;
  }
  return std::nullopt;
}

Environment::Environment(std::shared_ptr<const packing::PackingModel> model, std::unique_ptr<packing::Simulator> simulator,
                         const EnvironmentOptions& options)
    : model_(std::move(model)),
      simulator_(std::move(simulator)),
      options_((options.validate(), options)),
      table_(build_object_table(checked(model_), options.points)),
      observer_(*model_, table_, observer_options(options)) {
  if (!simulator_) throw_usage("environment: no simulator");
}

const packing::PackingState& Environment::state() const {
  if (!state_) throw_usage("environment: reset() it before use");
  return *state_;
}

void Environment::reset(std::vector<std::size_t> sequence) {
  if (sequence.empty()) throw_usage("environment: the sequence is empty");
  for (const std::size_t index : sequence) {
    if (!model_->has(index)) throw_usage("environment: catalog index " + std::to_string(index) + " is not in the packing model");
  }
  state_.emplace(*model_, std::move(sequence), options_.buffer_size);
  simulator_->reset(*model_, *state_);
  observer_.reset(*state_);
  pairs_.reset();
  steps_ = 0;
  ++episode_;
  observe();
}

void Environment::observe() {
  observer_.observe(*state_, observation_);
  avoidance_maps(observation_, table_, avoidance_);
  candidates_.slots.clear();
  candidates_.placements.clear();
  for (std::size_t slot = 0; slot < observation_.count; ++slot) {
    if (observation_.fits[slot] == 0) continue;
    observer_.candidate_placements(*state_, slot, slot_placements_);
    candidates_.slots.insert(candidates_.slots.end(), slot_placements_.size(), slot);
    candidates_.placements.insert(candidates_.placements.end(), slot_placements_.begin(), slot_placements_.end());
  }
  features_ready_ = false;
  terminated_ = candidates_.size() == 0;
}

const CandidateFeatures& Environment::candidate_features() {
  const packing::PackingState& state = this->state();  // throws before the first reset
  if (features_ready_) return features_;
  features_.pose.clear();
  features_.place.clear();
  for (std::size_t slot = 0; slot < observation_.count; ++slot) {
    if (observation_.fits[slot] == 0) continue;
    // The same placements as candidates() holds for this slot: one generator, the same state.
    observer_.observe_candidates(state, observation_, slot, slot_candidates_);
    features_.pose.insert(features_.pose.end(), slot_candidates_.pose.begin(), slot_candidates_.pose.end());
    features_.place.insert(features_.place.end(), slot_candidates_.place.begin(), slot_candidates_.place.end());
  }
  features_ready_ = true;
  return features_;
}

void Environment::check_steppable() const {
  if (!state_) throw_usage("environment: reset() it before step()");
  if (terminated_) throw_usage("environment: the episode has terminated; reset() it");
}

EnvironmentStep Environment::step(std::size_t index) {
  check_steppable();
  if (index >= candidates_.size()) {
    throw_usage("environment: action " + std::to_string(index) + " is outside the " + std::to_string(candidates_.size()) + " candidates");
  }
  return execute(candidates_.slots[index], candidates_.placements[index]);
}

EnvironmentStep Environment::step(std::size_t slot, int orientation, int x, int y) {
  check_steppable();
  const auto& buffer = state_->buffer();
  if (slot >= buffer.size()) throw_usage("environment: slot " + std::to_string(slot) + " is outside the buffer of " + std::to_string(buffer.size()));
  const packing::ObjectModel& object = model_->object(buffer[slot].object);
  if (orientation < 0 || static_cast<std::size_t>(orientation) >= object.orientations.size()) {
    throw_usage("environment: orientation " + std::to_string(orientation) + " is outside 0.." + std::to_string(object.orientations.size() - 1) +
                " of '" + object.object->id + "'");
  }
  const auto& maps = object.orientations[static_cast<std::size_t>(orientation)].maps;
  const int nx = state_->nx(), ny = state_->ny();
  if (x < 0 || y < 0 || x + maps.nx > nx || y + maps.ny > ny) {
    throw_usage("environment: cell (" + std::to_string(x) + ", " + std::to_string(y) + ") puts the footprint of " + std::to_string(maps.nx) +
                " x " + std::to_string(maps.ny) + " cells outside the " + std::to_string(nx) + " x " + std::to_string(ny) + " grid");
  }
  packing::Placement placement{buffer[slot].object, orientation, x, y, packing::placement_height(state_->heightmap(), ny, maps, x, y)};
  if (!state_->is_valid(*model_, placement)) {
    throw_usage("environment: '" + object.object->id + "' at cell (" + std::to_string(x) + ", " + std::to_string(y) + ") in orientation " +
                std::to_string(orientation) + " would stand above the lid");
  }
  return execute(slot, placement);
}

EnvironmentStep Environment::execute(std::size_t slot, const packing::Placement& placement) {
  EnvironmentStep out;
  out.outcome = simulator_->place(*model_, *state_, placement);
  state_->consume(slot);
  ++steps_;
  const auto& placed = state_->placed();
  out.reward = step_reward(*model_, placed, placed.size() - 1, pairs_, options_.reward, options_.metrics);
  observe();
  out.terminated = terminated_;
  return out;
}

}  // namespace opapack::learning
