#pragma once
/// @file
/// Physics for every placement, in Bullet (double precision). The container is a static floor
/// and four walls; each object is a rigid compound of its convex parts, with its catalog weight
/// as mass and the inertia of its parts. A placed object is released just above its planned
/// pose and the scene is stepped at a fixed 1/240 s until every object is at rest (or a step
/// limit). Afterwards every object's pose is read back, the container heightmap is rebuilt by
/// rasterising the settled convex parts (the core's conservative rule), and objects that fell
/// out or moved more than 2 cm are counted. Single-threaded and inserted in a fixed order, so
/// the same sequence gives the same settled poses to the byte.

#include <memory>

#include "opapack/packing/simulator.hpp"

namespace opapack::sim {

struct BulletConfig {
  double time_step_s = 1.0 / 240.0;
  double friction = 0.6;          ///< Coulomb friction, typical for cardboard, plastic and wood
  double restitution = 0.05;      ///< most packed goods barely bounce
  double rolling_friction = 0.01; ///< rolling and spinning resistance (m), so round objects stop
  double linear_damping = 0.04;   ///< PyBullet's default, stands in for air and contact losses
  double angular_damping = 0.1;
  double release_height_m = 0.002;  ///< gap between the planned pose and the release pose
  double rest_linear_m_s = 0.02;  ///< an object is at rest below this speed ...
  double rest_angular_rad_s = 0.5;  ///< ... and this angular speed (thin parts jitter)
  int rest_steps = 24;            ///< ... for this many consecutive steps (0.1 s)
  int max_steps = 480;            ///< at most 2 s per placement
  double moved_threshold_m = 0.02;  ///< a settled object this far from its planned position has moved
  double margin_m = 0.0002;       ///< Bullet collision margin of every shape (it pads the shapes)
  /// @throws Error(kUsage) naming the field and value when one is out of range.
  void validate() const;
};

class BulletSimulator final : public packing::Simulator {
 public:
  explicit BulletSimulator(BulletConfig config = {});
  ~BulletSimulator() override;
  BulletSimulator(const BulletSimulator&) = delete;
  BulletSimulator& operator=(const BulletSimulator&) = delete;

  std::string name() const override { return "bullet"; }
  void reset(const packing::PackingModel& model, const packing::PackingState& state) override;
  packing::StepOutcome place(const packing::PackingModel& model, packing::PackingState& state,
                             const packing::Placement& placement) override;
  std::optional<packing::SettledScene> settled_scene(const packing::PackingModel& model,
                                                     const packing::PackingState& state) const override;

  /// Steps taken by the last placement's settle (for benchmarks and tests).
  int last_settle_steps() const;
  /// Advances the scene one fixed step (for benchmarks).
  void step();
  /// Wakes every sleeping object, so the next steps simulate all of them (for benchmarks).
  void wake_all();

 private:
  struct World;
  BulletConfig config_;
  std::unique_ptr<World> world_;
};

/// A simulator by physics mode: "none" (planned poses are final) or "bullet" with `config`.
/// @throws Error(kUsage) "unknown physics mode 'X' (known: none, bullet)", or a config field out of range.
std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const BulletConfig& config = {});

}  // namespace opapack::sim
