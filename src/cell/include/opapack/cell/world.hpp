#pragma once
/// @file
/// The simulated cell: the world the pipeline senses and acts on. Buffered objects lie in a
/// stable pose at a random yaw in their regions; the box is a Bullet scene (sim::BulletSimulator)
/// where every released object settles. Its two cameras render the true scene with sensor noise,
/// and its suction gripper seals only where the true surface under the cup's lip is flat.
///
/// The pipeline sees the world only through buffer_camera(), box_camera() and gripper(). The
/// ground-truth accessors are for scoring a run, never for the stages.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "opapack/cell/camera.hpp"
#include "opapack/cell/gripper.hpp"
#include "opapack/cell/layout.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/packing/runner.hpp"
#include "opapack/sim/bullet_simulator.hpp"

namespace opapack::cell {

/// Faults the world injects, so that error recovery is exercised.
struct FaultRates {
  /// Probability that a buffer capture has the arm's reflection (no returns) over most of one
  /// occupied region.
  double occlusion = 0.1;
  /// Probability that a pick loses its vacuum although the cup sealed (a leak, a dusty surface).
  double suction = 0.1;
  /// @throws Error(kUsage) naming the rate when it is outside [0, 1).
  void validate() const;
};

struct SimulatedCellConfig {
  CellLayout layout;
  bool sensor_noise = true;
  DepthNoise noise;
  FaultRates faults;
  sim::BulletConfig physics;
  /// A 20 mm and a 12 mm cup; payloads for 70 kPa of vacuum with a safety factor of 1.5.
  std::vector<SuctionCup> cups{{0.010, 1.5}, {0.006, 0.5}};
  double seal_tolerance_m = 0.002;  ///< the lip seals where the surface under it stays within this of its plane
  std::uint64_t seed = 0;           ///< poses in the buffer, sensor noise and faults
  /// @throws Error(kUsage) naming the field when a value is out of range.
  void validate() const;
};

/// Counters of what the world did, for the run's report.
struct WorldLog {
  int occlusions_injected = 0;
  int suction_faults_injected = 0;  ///< random vacuum losses
  int seal_failures = 0;            ///< picks whose lip did not seal (a curved or edged patch, or a miss)
  int slips = 0;                    ///< sealed picks of an object too heavy for the cup
  int picks = 0;
  int placements = 0;
  int fallen = 0;  ///< released objects that left the box
};

class SimulatedCell {
 public:
  /// Fills the buffer's regions with the first objects of `sequence` (catalog indices of
  /// `model`); the rest arrive one by one as regions empty. Keeps references to `model`.
  /// @throws Error(kUsage) from config.validate(); Error(kInternal) for an object the model lacks.
  SimulatedCell(const packing::PackingModel& model, std::vector<std::size_t> sequence, const SimulatedCellConfig& config);
  ~SimulatedCell();
  SimulatedCell(const SimulatedCell&) = delete;
  SimulatedCell& operator=(const SimulatedCell&) = delete;

  DepthCamera& buffer_camera();
  DepthCamera& box_camera();
  Gripper& gripper();
  const CellLayout& layout() const { return config_.layout; }

  // Ground truth, for scoring only.
  /// The catalog index of the object in `region`, if any.
  std::optional<std::size_t> region_object(int region) const;
  /// Its pose (object frame -> world). @throws Error(kInternal) for an empty region.
  const Eigen::Isometry3d& region_pose(int region) const;
  /// The box as it is: every released object where it settled.
  const packing::PackingState& box_state() const { return box_; }
  /// Per object in the box, the vertical contact force from the objects above it / g (kg).
  std::optional<std::vector<double>> contact_loads();
  const WorldLog& log() const { return log_; }
  /// Objects not yet delivered to the buffer.
  std::size_t undelivered() const { return sequence_.size() - next_; }

 private:
  class Camera;
  class SuctionGripper;
  struct Buffered {
    std::size_t object = 0;  ///< catalog index
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  };
  void deliver(std::size_t region);
  std::vector<PosedMesh> scene() const;

  const packing::PackingModel* model_;
  SimulatedCellConfig config_;
  std::vector<std::size_t> sequence_;
  std::size_t next_ = 0;
  std::vector<std::optional<Buffered>> regions_;
  packing::PackingState box_;
  sim::BulletSimulator physics_;
  Rng rng_;
  WorldLog log_;
  std::vector<geometry::TriangleMesh> fixtures_;  ///< table and box walls
  std::unique_ptr<Camera> buffer_camera_;
  std::unique_ptr<Camera> box_camera_;
  std::unique_ptr<SuctionGripper> gripper_;
  // What the cup holds: its region's object and the object's pose in the cup frame.
  std::optional<Buffered> held_;
  Eigen::Isometry3d cup_from_held_ = Eigen::Isometry3d::Identity();
};

}  // namespace opapack::cell
