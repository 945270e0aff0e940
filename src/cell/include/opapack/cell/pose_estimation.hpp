#pragma once
/// @file
/// Pose estimation of a scanned object against its CAD model, as the paper does it with Open3D:
/// voxel downsampling and statistical outlier removal of the scan, FPFH features on the scan and
/// on points sampled from the model's surface, RANSAC over feature matches, and ICP (point to
/// plane) to refine. The scan is a partial view (a top-down camera sees the top of the object),
/// so it is registered into the model, not the model into the scan.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/geometry/mesh.hpp"

namespace opapack::cell {

struct PoseEstimationConfig {
  double voxel_m = 0.002;          ///< downsampling voxel (the paper uses 1 mm at its scanner's density)
  int outlier_neighbours = 20;     ///< statistical outlier removal: neighbours per point ...
  double outlier_std_ratio = 2.0;  ///< ... and the distance beyond the mean, in standard deviations
  double normal_radius_voxels = 2.5;   ///< normal estimation radius, in voxels
  double feature_radius_voxels = 6.0;  ///< FPFH radius, in voxels
  int model_points = 6000;         ///< at least this many points sampled from the model's surface (more: four per voxel of area)
  int ransac_iterations = 200000;  ///< RANSAC's iteration cap
  double ransac_confidence = 0.999;
  double ransac_distance_voxels = 1.5;  ///< inlier distance of a RANSAC hypothesis, in voxels
  double icp_distance_voxels = 1.0;     ///< ICP's correspondence distance, in voxels
  std::uint64_t seed = 1;          ///< RANSAC's and the model sampling's generator
  /// @throws Error(kUsage) naming the field when a value is out of range.
  void validate() const;
};

struct PoseEstimate {
  bool found = false;  ///< false when the scan has too few points for features (below 30 after filtering)
  /// World frame from the model's mesh frame (metres).
  Eigen::Isometry3d world_from_model = Eigen::Isometry3d::Identity();
  double fitness = 0;   ///< fraction of the filtered scan's points within ICP's distance of the model
  double rmse_m = 0;    ///< RMS distance of those points (m)
  std::size_t scan_points = 0;  ///< points left after downsampling and outlier removal
};

/// The pose of `model` (its mesh frame) that best explains `scan` (world-frame points of that
/// object alone). Deterministic for a given config.seed: RANSAC runs on one OpenMP thread (the
/// process's OpenMP thread count is restored afterwards).
/// @throws Error(kUsage) from config.validate(), or Error(kInput) when the model has no faces.
PoseEstimate estimate_pose(const std::vector<Eigen::Vector3d>& scan, const std::vector<const geometry::TriangleMesh*>& model,
                           const PoseEstimationConfig& config = {});

/// The rotation between two orientations of an object in degrees, the smallest over the given
/// symmetries of the object (rotations in its mesh frame that map it onto itself; the identity is
/// always included). For a body of revolution, pass rotations about its axis.
double rotation_error_deg(const Eigen::Matrix3d& estimated, const Eigen::Matrix3d& truth,
                          const std::vector<Eigen::Matrix3d>& symmetries = {});

}  // namespace opapack::cell
