#pragma once
/// @file
/// Where things are in the robot cell: the buffer's regions on the table, the box, and the two
/// top-down depth cameras over them. The paper's cell by default: 5 buffer regions and a
/// 30 x 30 x 20 cm box.
///
/// Frames: the world frame has z up with the table top at z = 0 (metres). The box's container
/// frame (packing::ContainerConfig) has its origin at the inner floor corner, at `box_origin` in
/// the world, with the world's axes; its floor is on the table.
#include <vector>

#include <Eigen/Geometry>

#include "opapack/cell/camera.hpp"
#include "opapack/packing/container.hpp"

namespace opapack::cell {

/// An axis-aligned rectangle of the table, [x0, x1) x [y0, y1), world frame (m).
struct TableRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  Eigen::Vector2d centre() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
};

struct CellLayout {
  /// The box's inside, and the heightmap grid the planner sees. 30 / 32 cm cells give the same
  /// 32 x 32 grid as the 32 cm containers the shipped models were trained on.
  packing::ContainerConfig box{0.30, 0.30, 0.20, 0.30 / 32};
  Eigen::Vector3d box_origin{0.60, 0.0, 0.0};  ///< world position of the container frame's origin (m)
  double wall_m = 0.01;                        ///< wall thickness of the box (m)
  /// The buffer: 5 regions of 32 x 32 cm in two rows, one object each (the longest YCB scans
  /// fit across a region's diagonal).
  std::vector<TableRect> regions{{-0.50, 0.00, -0.18, 0.32}, {-0.16, 0.00, 0.16, 0.32}, {0.18, 0.00, 0.50, 0.32},
                                 {-0.50, 0.34, -0.18, 0.66}, {-0.16, 0.34, 0.16, 0.66}};
  /// The buffer camera: 1280 x 960 pixels, 90 cm above the table, about 0.8 mm per pixel there.
  PinholeIntrinsics buffer_intrinsics{1280, 960, 1100.0, 1100.0, 640.0, 480.0};
  Eigen::Isometry3d buffer_camera = top_down_camera({0.0, 0.33, 0.0}, 0.90);
  /// The box camera: 640 x 480 pixels, 65 cm above the box floor.
  PinholeIntrinsics box_intrinsics{};
  Eigen::Isometry3d box_camera = top_down_camera({0.75, 0.15, 0.0}, 0.65);
  /// @throws Error(kUsage) naming the field when the box is invalid, there are no regions, a
  /// region is empty or regions overlap, or a camera's intrinsics are invalid.
  void validate() const;
  /// Container frame -> world frame.
  Eigen::Isometry3d world_from_box() const;
};

/// A region holds an object when at least this many of its points rise above the table (the
/// paper's rule).
inline constexpr std::size_t kOccupiedRegionPoints = 150;
/// A scan is incomplete, and is taken again, when a region returns fewer than this share of the
/// points a normal scan of it gives.
inline constexpr double kRescanFraction = 0.8;

}  // namespace opapack::cell
