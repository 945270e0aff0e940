#pragma once
/// @file
/// Physics for every placement, in Bullet (double precision). The container is a static floor
/// and four walls; each object is a rigid compound of its convex parts, with its catalog weight
/// as mass and the inertia of its parts. A placed object is released just above its planned
/// pose and the scene is stepped at a fixed 1/240 s until every simulated object is at rest (or
/// a step limit). Objects at rest are static until an object moving faster than a wake speed
/// touches them (BulletConfig::freeze_at_rest), so a settle simulates the objects a placement
/// disturbs, not the whole pile. Afterwards every object's pose is read back into the state
/// with its settled maps, the container heightmap is rebuilt by rasterising the settled convex
/// parts (the core's conservative rule), and objects that fell out or moved more than 2 cm are
/// counted. Single-threaded and inserted in a fixed order, so the same sequence gives the same
/// settled poses to the byte.

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/packing/simulator.hpp"

namespace opapack::sim {

struct BulletConfig {
  double time_step_s = 1.0 / 240.0;
  double friction = packing::kDefaultFriction;
  double restitution = packing::kDefaultRestitution;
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
  /// Bullet puts a body to sleep after this long below its rest thresholds. Bullet keeps it in a
  /// process-wide global (gDeactivationTime, 2 s by default); each opapack world applies its own,
  /// so that other Bullet users in the process keep theirs. 0.1 s: settled objects sleep as soon
  /// as they count as at rest, so stepping a full container stays cheap.
  double sleep_after_s = 0.1;
  /// An object at rest for rest_steps consecutive steps becomes static, during a settle as soon
  /// as it is (while others still move) and at its end, and one wakes when an object moving faster
  /// than wake_speed_m_s (at the contact point) comes within touch_m of it. Off: every object
  /// touching the pile is simulated at every step (the reference the fast mode is checked against).
  bool freeze_at_rest = true;
  double wake_speed_m_s = 0.01;
  double touch_m = 0.0005;
  /// Each object's mass is its catalog weight times a scale drawn uniformly from
  /// [mass_scale_min, mass_scale_max] (domain randomisation; 1 and 1: the catalog weight), by a
  /// generator seeded with mass_seed at reset(), in placement order.
  double mass_scale_min = 1.0, mass_scale_max = 1.0;
  std::uint64_t mass_seed = 0;
  /// An object with more convex parts is simulated with this many (simulation_parts): a scan
  /// decomposed into 16 parts costs about 7 times more per step than with 4. Built-in objects
  /// and the YCB scans' provided decompositions have at most 4.
  int max_parts = 4;
  /// @throws Error(kUsage) naming the field and value when one is out of range.
  void validate() const;
};

/// The convex parts an object is simulated with: `parts` when there are at most `max_parts`,
/// else parts merged two at a time, each time the pair whose joint convex hull adds the least
/// volume, until `max_parts` remain. Merging fills some of the space between the merged parts,
/// the price of a cheaper contact test; the packing model keeps every part. Deterministic.
/// @throws Error(kUsage) when max_parts < 1.
std::vector<geometry::TriangleMesh> simulation_parts(const std::vector<geometry::TriangleMesh>& parts, int max_parts);

/// Ranges of domain randomisation, for training a policy that does not rely on one world: the
/// friction and restitution of an episode and the mass scale of each object are drawn
/// uniformly from them. A range whose ends are equal fixes the value.
struct PhysicsRandomization {
  double friction_min = 0.6, friction_max = 0.6;
  double restitution_min = 0.05, restitution_max = 0.05;
  double mass_scale_min = 1.0, mass_scale_max = 1.0;
  /// Whether any range has width.
  bool varies() const;
  /// @throws Error(kUsage) naming the range when an end is out of range or min > max.
  void validate() const;
};

/// `base` with an episode's friction and restitution drawn from `ranges` by a generator seeded
/// with `seed`, and the mass-scale range with a seed for the per-object draws. The same seed
/// gives the same config.
BulletConfig randomized(const BulletConfig& base, const PhysicsRandomization& ranges, std::uint64_t seed);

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
  /// Executes `placement` with its object released at `released_pose` (object frame -> container
  /// frame) instead of just above its planned pose: a robot's placement, where the object sits in
  /// the gripper a little off from where perception believed. The state records the placement as
  /// the plan (`moved` is measured from it) and the settled poses as place() does.
  packing::StepOutcome place_released(const packing::PackingModel& model, packing::PackingState& state,
                                      const packing::Placement& placement, const Eigen::Isometry3d& released_pose);
  /// Wakes every object and steps rest_steps more steps to measure the contact impulses: call it
  /// after the last placement. @throws Error(kInternal) when `state` is not this scene's.
  std::optional<std::vector<double>> contact_loads(const packing::PackingModel& model, const packing::PackingState& state) override;
  /// Simulates `placement` in a world of its own rebuilt from `state`: every packed object at
  /// its pose in `state`, static until a moving object touches it (with BulletConfig::
  /// freeze_at_rest), the new object released and settled as place() does. This simulator's
  /// episode world is untouched. A prediction: the episode's world also carries its contact
  /// history, so the real settle can differ slightly.
  bool predict(const packing::PackingModel& model, const packing::PackingState& state, const packing::Placement& placement,
               packing::PackingState& predicted) override;

  /// Steps taken by the last placement's settle (for benchmarks and tests).
  int last_settle_steps() const;
  /// The simulated mass of placed object `i` (placement order), kg. @throws Error(kInternal) out of range.
  double body_mass_kg(std::size_t i) const;
  /// Advances the scene one fixed step (for benchmarks).
  void step();
  /// Wakes every sleeping or static object, so the next steps simulate all of them.
  void wake_all();

 private:
  struct World;
  struct Body;
  /// Adds the body of `placement`'s object with its object frame at `object_pose` (container
  /// frame); the plan it is measured against for `moved` is the placement's pose.
  Body& add_body(const packing::PackingModel& model, const packing::Placement& placement, const Eigen::Isometry3d& object_pose);
  int settle();  ///< steps until at rest; returns the steps taken
  packing::StepOutcome read_back(const packing::PackingModel& model, packing::PackingState& state);
  BulletConfig config_;
  std::unique_ptr<World> world_;
  /// simulation_parts per catalog index, computed once per simulator.
  std::unordered_map<std::size_t, std::vector<geometry::TriangleMesh>> parts_;
  const catalog::Catalog* parts_catalog_ = nullptr;
};

/// A simulator by physics mode: "none" (planned poses are final) or "bullet" with `config`.
/// @throws Error(kUsage) "unknown physics mode 'X' (known: none, bullet)", or a config field out of range.
std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const BulletConfig& config = {});

}  // namespace opapack::sim
