#include "opapack/packing/safety.hpp"

#include <cmath>

#include "opapack/core/error.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::packing {

HardSafetyPolicy::HardSafetyPolicy(std::unique_ptr<Policy> inner, double close_distance_m)
    : inner_(std::move(inner)), close_distance_m_(close_distance_m) {
  if (!inner_) throw_usage("hard safety: no policy to wrap");
  if (!std::isfinite(close_distance_m_) || close_distance_m_ <= 0) {
    throw_usage("hard safety: close distance " + std::to_string(close_distance_m_) + " m must be positive");
  }
}

std::string HardSafetyPolicy::name() const { return inner_->name() + "+hard"; }

void HardSafetyPolicy::reset(const PackingModel& model, const PackingState& state) { inner_->reset(model, state); }

void HardSafetyPolicy::rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
                            std::vector<ScoredChoice>& out) {
  inner_->rank(model, state, count,
               [&](std::size_t slot, const Placement& placement) {
                 return admissible(slot, placement) && !breaks_avoidance(model, state, placement, close_distance_m_);
               },
               out);
}

Decision HardSafetyPolicy::decide(const PackingModel& model, const PackingState& state) {
  return first_ranked(*this, model, state, ranked_);
}

}  // namespace opapack::packing
