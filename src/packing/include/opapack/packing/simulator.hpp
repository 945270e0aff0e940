#pragma once
/// @file
/// The simulator interface the episode runner is handed. `none` (here) takes every planned pose
/// as final; Bullet physics implements the same interface in the sim module.

#include <optional>
#include <string>
#include <vector>

#include "opapack/packing/state.hpp"

namespace opapack::packing {

struct StepOutcome {
  int fallen = 0;  ///< objects that left the container during this step
  int moved = 0;   ///< objects that, during this step, first ended more than 2 cm from where they were placed
};

/// An object's surfaces on the container grid after settling (container frame, metres): the
/// maps of its settled convex parts with their footprint's first cell at (x, y).
struct SettledFootprint {
  int x = 0, y = 0;
  float z = 0;  ///< height of the maps' zero
  geometry::HeightMaps maps;
};

/// What a physics simulator knows about the final scene, for the metrics.
struct SettledScene {
  std::vector<SettledFootprint> footprints;  ///< per placed object, in placement order
  std::vector<double> contact_load_kg;       ///< per placed object: vertical contact force from objects above it / g
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  virtual std::string name() const = 0;
  virtual void reset(const PackingModel& model, const PackingState& state) = 0;
  /// Executes a placement: records the object in `state` and updates its heightmap.
  virtual StepOutcome place(const PackingModel& model, PackingState& state, const Placement& placement) = 0;
  /// The settled scene after the last placement; nullopt when poses are the planned ones.
  virtual std::optional<SettledScene> settled_scene(const PackingModel& model, const PackingState& state) const = 0;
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
  std::optional<SettledScene> settled_scene(const PackingModel&, const PackingState&) const override { return std::nullopt; }
};

}  // namespace opapack::packing
