#pragma once
/// @file
/// What the pipeline makes of the cameras' images: the buffer's regions cut out of the buffer
/// camera's cloud (with the 150-point and 80% rules), the box's heightmap from the box camera,
/// and pick points on a scanned surface.
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/cell/camera.hpp"
#include "opapack/cell/layout.hpp"

namespace opapack::cell {

/// One buffer region in one image.
struct RegionScan {
  int region = 0;
  std::size_t pixels = 0;   ///< pixels whose ray meets the table inside the region
  std::size_t returns = 0;  ///< of those, the pixels with a return
  /// World points (m) inside the region more than the clearance above the table: the object.
  std::vector<Eigen::Vector3d> object_points;
  /// The 150-point rule (kOccupiedRegionPoints).
  bool occupied() const { return object_points.size() >= kOccupiedRegionPoints; }
  /// The 80% rule (kRescanFraction): fewer returns than that share of a normal scan's, which
  /// returns `nominal_fill` of the region's pixels (the sensor's fill rate on a matte table).
  bool incomplete(double nominal_fill) const;
};

/// The regions of `layout` in a buffer image, in region order. Points less than
/// `table_clearance_m` above the table are the table.
/// @throws Error(kUsage) when the image's shape is not the buffer camera's.
std::vector<RegionScan> scan_regions(const DepthImage& image, const CellLayout& layout, double table_clearance_m = 0.004);

/// The box's heightmap (nx x ny of layout.box, row-major over x as packing::PackingState's,
/// metres above its floor) seen by the box camera: per cell the highest return over it, clamped
/// to [0, box height]. Cells without any return (hidden by a wall, or dropped) keep
/// `previous[cell]`, the planner's own belief.
/// @throws Error(kUsage) when the image's shape is not the box camera's, or `previous` is not
/// nx x ny.
std::vector<float> box_heightmap(const DepthImage& image, const CellLayout& layout, const std::vector<float>& previous);

/// A place to put the suction cup: a point on the scanned surface and the surface's normal there
/// (pointing out of the object, towards the camera), with its curvature (the smallest
/// eigenvalue's share of the neighbourhood covariance: 0 on a plane, 1/3 at most).
struct PickPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double curvature = 0;
};

/// Pick points on the object's scanned surface `points` (world, m), best first: points within
/// `search_radius_m` (horizontally) of `centre`, the estimated model's centre, where a lip of
/// `lip_radius_m` (the cup's, with a margin) lies on the scan all round, within 2 mm of the
/// patch's plane, and whose normal is within 30 degrees of the vertical (the arm picks from
/// above); ranked by the patch's curvature plus penalties for distance from the centre and for a
/// tilted normal. Each further one at least `spacing_m` from those before it.
/// At most `count`; empty when no patch near the centre can take the lip.
std::vector<PickPoint> pick_points(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre, std::size_t count,
                                   double search_radius_m = 0.06, double lip_radius_m = 0.011, double spacing_m = 0.012);

}  // namespace opapack::cell
