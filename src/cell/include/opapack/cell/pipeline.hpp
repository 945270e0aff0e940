#pragma once
/// @file
/// The cell's packing pipeline, one step at a time, as in the paper's Section VII:
///  1. scan the buffer (again while a region returns under 80% of a normal scan), find the
///     occupied regions (150 points or more) and identify their objects;
///  2. estimate each object's pose from its scan;
///  3. plan with any opapack policy, over the orientations a suction gripper can reach: the
///     object's current stable pose, turned about the vertical;
///  4. pick at the flattest point near the projected model centre along its normal (retract,
///     re-scan and pick elsewhere when the vacuum stays low), carry it over the planned pose and
///     release it vertically; then scan the box to update the heightmap the planner sees.
/// It sees the world through its stages only: two depth cameras and a gripper in, and its own
/// belief of the box (the placements it planned, the heights it scanned) out.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "opapack/cell/camera.hpp"
#include "opapack/cell/frames.hpp"
#include "opapack/cell/gripper.hpp"
#include "opapack/cell/identification.hpp"
#include "opapack/cell/layout.hpp"
#include "opapack/cell/perception.hpp"
#include "opapack/cell/pose_estimation.hpp"
#include "opapack/packing/policy.hpp"

namespace opapack::cell {

struct PipelineConfig {
  /// A normal scan returns this share of a region's pixels (the sensor's fill rate on the
  /// table); a region under kRescanFraction of it is scanned again.
  double nominal_fill = 0.97;
  int max_rescans = 4;         ///< re-scans per step before going on with the complete regions
  int max_pick_attempts = 4;   ///< pick points tried on one object before planning another
  /// An object no pick held in this many steps is left in the buffer (unpickable()); after one
  /// such step it is tried only when nothing else can be placed.
  int max_failed_steps = 2;
  /// An orientation is reachable when the object's up direction in it is within this of its up
  /// direction as it lies (degrees).
  double reachable_tilt_deg = 15.0;
  /// Keep each step's images and what the figure of a step shows (StepLog::frames).
  bool keep_frames = false;
  /// @throws Error(kUsage) naming the field when out of range.
  void validate() const;
};

/// What one step did, for the run's log.
struct StepLog {
  enum class Status { kPlaced, kNoPlacement, kBufferEmpty, kPickFailed };
  Status status = Status::kBufferEmpty;
  int region = -1;                 ///< where the object came from
  std::size_t identified = 0;      ///< catalog index identification gave it
  double identification_distance = 0;
  PoseEstimate pose;               ///< its estimated pose
  packing::Placement placement;    ///< the planned placement
  int rescans = 0;                 ///< buffer captures beyond the first
  bool scan_complete = true;       ///< false when a region stayed under the 80% rule after max_rescans
  int pick_attempts = 0;           ///< picks tried, the successful one included
  double identify_s = 0, pose_s = 0, plan_s = 0, grasp_s = 0;  ///< perception and planning wall time
  double step_s() const { return identify_s + pose_s + plan_s + grasp_s; }
  std::shared_ptr<StepFrames> frames;  ///< with PipelineConfig::keep_frames
};
const char* to_string(StepLog::Status status);

class CellPipeline {
 public:
  /// Keeps references to every argument, which must outlive the pipeline.
  /// @throws Error(kUsage) from config.validate() or layout.validate().
  CellPipeline(const packing::PackingModel& model, const CellLayout& layout, DepthCamera& buffer_camera, DepthCamera& box_camera,
               Gripper& gripper, const Identifier& identifier, PoseEstimator& estimator, packing::Policy& planner,
               const PipelineConfig& config = {});
  /// Starts a new box: an empty belief, the policy reset.
  void reset();
  /// One packing step.
  StepLog step();
  /// The planner's view of the box.
  const packing::PackingState& belief() const { return belief_; }
  /// Buffered objects no pick held in two steps: the planner no longer tries them (a chain, a
  /// fork: nothing a suction cup seals on). They stay in the buffer for a person to take.
  std::size_t unpickable() const;

 private:
  struct RegionBelief {
    std::size_t points = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    Identification identification;
    PoseEstimate pose;
    std::vector<Eigen::Vector3d> object_points;
    std::uint64_t serial = 0;
    int failed_steps = 0;  ///< steps in which no pick held it
  };
  std::vector<RegionScan> scan_buffer(StepLog& log, DepthImage& image);
  Eigen::Isometry3d cup_target(const RegionBelief& region, const packing::Placement& placement, const Eigen::Isometry3d& cup_at_pick) const;

  const packing::PackingModel* model_;
  const CellLayout* layout_;
  DepthCamera* buffer_camera_;
  DepthCamera* box_camera_;
  Gripper* gripper_;
  const Identifier* identifier_;
  PoseEstimator* estimator_;
  packing::Policy* planner_;
  PipelineConfig config_;
  packing::PackingState belief_;
  std::vector<std::optional<RegionBelief>> regions_;
  std::uint64_t next_serial_ = 0;
  std::vector<packing::ScoredChoice> choices_;
};

/// The suction cup's pose to pick at `pick`: at the point, its z axis into the surface.
Eigen::Isometry3d cup_pose_at(const PickPoint& pick);

}  // namespace opapack::cell
