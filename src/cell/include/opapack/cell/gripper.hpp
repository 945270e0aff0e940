#pragma once
/// @file
/// The gripper stage: a suction cup on an arm. The pipeline commands cup poses; the only signal
/// that comes back is the cup's vacuum.
///
/// The cup frame: its origin at the centre of the cup's lip, z along the approach (into the
/// surface it picks), world frame poses in metres.
#include <Eigen/Geometry>

namespace opapack::cell {

struct SuctionReading {
  double vacuum_kpa = 0;  ///< below ambient pressure: high when the lip seals on a surface
};

/// A cup holds an object when its vacuum reaches this (kPa).
inline constexpr double kSealedVacuumKpa = 40.0;

class Gripper {
 public:
  virtual ~Gripper() = default;
  /// Moves the cup along its z axis onto `world_from_cup`, switches the vacuum on, lifts and
  /// reports the vacuum. Below kSealedVacuumKpa nothing is held.
  virtual SuctionReading pick(const Eigen::Isometry3d& world_from_cup) = 0;
  /// Carries what the cup holds so that the cup ends at `world_from_cup`, coming down vertically
  /// and stopping early on contact, and releases it.
  virtual void place(const Eigen::Isometry3d& world_from_cup) = 0;
  /// Switches the vacuum off and moves the arm out of the cameras' view (after a failed pick).
  virtual void retract() = 0;
};

}  // namespace opapack::cell
