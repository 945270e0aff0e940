#pragma once
/// @file
/// The gripper stage: a suction cup on an arm. The pipeline commands cup poses; the only signal
/// that comes back is the cup's vacuum.
///
/// The cup frame: its origin at the centre of the cup's lip, z along the approach (into the
/// surface it picks), world frame poses in metres.
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

namespace opapack::cell {

struct SuctionReading {
  double vacuum_kpa = 0;  ///< below ambient pressure: high when the lip seals on a surface
};

/// A cup holds an object when its vacuum reaches this (kPa).
inline constexpr double kSealedVacuumKpa = 40.0;

/// A suction cup the gripper can pick with: a wide one for heavy objects, a narrow one for the
/// thin parts (a spoon's handle, a clamp's jaw) where a wide lip does not fit.
struct SuctionCup {
  double lip_radius_m = 0.010;
  double max_payload_kg = 1.5;  ///< heavier objects slip off while lifting
};

class Gripper {
 public:
  virtual ~Gripper() = default;
  /// The cups it has, widest first.
  virtual const std::vector<SuctionCup>& cups() const = 0;
  /// Moves cup `cup` (an index into cups()) along its z axis onto `world_from_cup`, switches the
  /// vacuum on, lifts and reports the vacuum. Below kSealedVacuumKpa nothing is held.
  virtual SuctionReading pick(const Eigen::Isometry3d& world_from_cup, std::size_t cup) = 0;
  /// Carries what the cup holds so that the cup ends at `world_from_cup`, coming down vertically
  /// and stopping early on contact, and releases it.
  virtual void place(const Eigen::Isometry3d& world_from_cup) = 0;
  /// Switches the vacuum off and moves the arm out of the cameras' view (after a failed pick).
  virtual void retract() = 0;
};

}  // namespace opapack::cell
