#pragma once
/// @file
/// Hard avoidance for any method: a policy that takes its method's best choice among those that
/// keep every avoidance pair apart (the first brick of `--safety hard`; issue 16).

#include <memory>
#include <string>
#include <vector>

#include "opapack/packing/policy.hpp"

namespace opapack::packing {

/// Wraps a policy so that it never makes a placement that brings an object within
/// `close_distance_m` (metres) of a packed object it must avoid, by the exact convex-part
/// distance of the avoidance metric (breaks_avoidance). It decides by the wrapped policy's own
/// ranking (Policy::rank) with that test as the filter: when the wrapped policy's choice is
/// safe it is the choice; otherwise the best safe one; kNoPlacement when no buffered object has
/// a safe valid placement. Named "<method>+hard" in reports.
class HardSafetyPolicy final : public Policy {
 public:
  /// @throws Error(kUsage) when `inner` is null or close_distance_m is not positive and finite.
  HardSafetyPolicy(std::unique_ptr<Policy> inner, double close_distance_m);
  std::string name() const override;
  void reset(const PackingModel& model, const PackingState& state) override;
  Decision decide(const PackingModel& model, const PackingState& state) override;
  /// The wrapped policy's ranking among the safe choices that `admissible` also accepts.
  void rank(const PackingModel& model, const PackingState& state, std::size_t count, const ChoiceFilter& admissible,
            std::vector<ScoredChoice>& out) override;

 private:
  std::unique_ptr<Policy> inner_;
  double close_distance_m_;
  std::vector<ScoredChoice> ranked_;
};

}  // namespace opapack::packing
