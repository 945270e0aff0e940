#pragma once
/// @file
/// The simulator interface the episode runner is handed. `none` (here) takes every planned pose
/// as final; Bullet physics implements the same interface in the sim module.

#include <optional>
#include <string>
#include <vector>

#include "opapack/packing/state.hpp"

namespace opapack::packing {

/// Contact defaults of the physics mode, kept here once for the simulator and the evaluation's
/// parameters: Coulomb friction typical for cardboard, plastic and wood, and a restitution at
/// which most packed goods barely bounce.
inline constexpr double kDefaultFriction = 0.6;
inline constexpr double kDefaultRestitution = 0.05;

struct StepOutcome {
  int fallen = 0;  ///< objects that left the container during this step
  int moved = 0;   ///< objects that, during this step, first ended more than 2 cm from where they were placed
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  virtual std::string name() const = 0;
  virtual void reset(const PackingModel& model, const PackingState& state) = 0;
  /// Executes a placement: records the object in `state` and updates its heightmap. A physics
  /// simulator also moves every placed object of `state` to where it came to rest (pose,
  /// `inside`, `settled_maps`) and rebuilds the heightmap from the settled scene.
  virtual StepOutcome place(const PackingModel& model, PackingState& state, const Placement& placement) = 0;
  /// Per placed object of `state`, the vertical contact force it receives from objects above
  /// it, divided by g (kg), measured on the scene at rest; nullopt when poses are the planned
  /// ones. May step the simulation to measure, without moving what `state` records.
  virtual std::optional<std::vector<double>> contact_loads(const PackingModel& model, const PackingState& state) = 0;
  /// What executing `placement` in `state` would give, without executing it: `predicted` is set
  /// to `state` with the placement made (and, in physics, every object where it would come to
  /// rest). Returns whether it simulated; without physics the plan is the prediction (false).
  virtual bool predict(const PackingModel& model, const PackingState& state, const Placement& placement, PackingState& predicted) {
    predicted = state;
    predicted.apply(model, placement);
    return false;
  }
};

/// No physics: the planned pose is the final pose and the heightmap follows the object maps.
class NoPhysics final : public Simulator {
 public:
  std::string name() const override { return "none"; }
  void reset(const PackingModel&, const PackingState&) override {}
  StepOutcome place(const PackingModel& model, PackingState& state, const Placement& placement) override {
    state.apply(model, placement);
    return {};
  }
  std::optional<std::vector<double>> contact_loads(const PackingModel&, const PackingState&) override { return std::nullopt; }
};

}  // namespace opapack::packing
