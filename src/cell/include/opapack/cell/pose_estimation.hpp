#pragma once
/// @file
/// Pose estimation of a scanned object against its CAD model, as the paper does it with Open3D:
/// voxel downsampling and statistical outlier removal of the scan, FPFH features on the scan and
/// on points sampled from the model's surface, RANSAC over feature matches, and ICP (point to
/// plane) to refine. The scan is a partial view (a top-down camera sees the top of the object),
/// so it is registered into the model, not the model into the scan.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/catalog/catalog.hpp"
#include "opapack/geometry/mesh.hpp"

namespace opapack::cell {

struct PoseEstimationConfig {
  double voxel_m = 0.003;          ///< downsampling voxel (the paper uses 1 mm at its scanner's density; 3 mm keeps a step within 2 s)
  int outlier_neighbours = 20;     ///< statistical outlier removal: neighbours per point ...
  double outlier_std_ratio = 2.0;  ///< ... and the distance beyond the mean, in standard deviations
  double normal_radius_voxels = 2.5;   ///< normal estimation radius, in voxels
  double feature_radius_voxels = 6.0;  ///< FPFH radius, in voxels
  int model_points = 6000;         ///< at least this many points sampled from the model's surface (more: four per voxel of area)
  int ransac_iterations = 20000;   ///< RANSAC's iteration cap (its cost grows with it; 20k finds every YCB test pose)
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

/// A model prepared for registration once (its sampled cloud and features), for many scans.
class PreparedModel;
/// @throws Error(kUsage) from config.validate(), or Error(kInput) when the model has no faces.
std::shared_ptr<const PreparedModel> prepare_model(const std::vector<const geometry::TriangleMesh*>& model,
                                                   const PoseEstimationConfig& config = {});
/// estimate_pose against a prepared model (made with the same config). When `plausible` is set
/// and rejects the registration's pose, ICP is also run from each of `starts` (world_from_model)
/// and the best fit kept: the highest fitness, then the lowest RMSE, a plausible pose preferred
/// over an implausible one that fits at most 0.05 better.
PoseEstimate estimate_pose(const std::vector<Eigen::Vector3d>& scan, const PreparedModel& model, const PoseEstimationConfig& config = {},
                           const std::function<bool(const Eigen::Isometry3d&)>& plausible = {},
                           const std::vector<Eigen::Isometry3d>& starts = {});

/// The pose estimation stage: an object's scan and identity in, its pose out.
class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual PoseEstimate estimate(const std::vector<Eigen::Vector3d>& scan, std::size_t catalog_index) = 0;
};

/// estimate_pose against the catalog object's mesh, each object prepared on first use. With a
/// `table_z` (m), objects are known to lie on a table there in one of their stable poses: a
/// registration that does not (lowest point more than 5 mm off the table, or an up direction 10
/// degrees from every stable pose's) is a mismatch of the partial view, and ICP from each of the 4
/// most probable stable poses at 12 yaws decides.
class RegistrationPoseEstimator final : public PoseEstimator {
 public:
  /// @throws Error(kUsage) from config.validate().
  explicit RegistrationPoseEstimator(const catalog::Catalog& catalog, const PoseEstimationConfig& config = {},
                                     std::optional<double> table_z = std::nullopt);
  /// @throws Error(kUsage) for a catalog index out of range.
  PoseEstimate estimate(const std::vector<Eigen::Vector3d>& scan, std::size_t catalog_index) override;

 private:
  const catalog::Catalog* catalog_;
  PoseEstimationConfig config_;
  std::optional<double> table_z_;
  std::map<std::size_t, std::shared_ptr<const PreparedModel>> prepared_;
};

/// The rotations that map an object onto itself, about its centre: found by trying turns about
/// its principal axes (every 15 degrees, and half turns) and keeping those after which its
/// sampled surface lies within a tolerance of itself. A body of revolution has a continuous
/// symmetry about `axis`.
struct ObjectSymmetry {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< mesh frame (m): the centre of the sampled surface
  std::vector<Eigen::Matrix3d> rotations;            ///< discrete symmetries, mesh frame (the identity not included)
  std::optional<Eigen::Vector3d> axis;               ///< unit axis of a continuous symmetry, mesh frame
};
/// Symmetries of `mesh` within `tolerance_m` of mean surface distance. Deterministic.
ObjectSymmetry find_symmetries(const geometry::TriangleMesh& mesh, double tolerance_m = 0.0015);

struct PoseError {
  double translation_m = 0;  ///< distance between the object's centre in the two poses
  double rotation_deg = 0;   ///< the smallest rotation between them over the object's symmetries
};
/// How far `estimated` is from `truth` (both world_from_model), symmetry-aware.
PoseError pose_error(const Eigen::Isometry3d& estimated, const Eigen::Isometry3d& truth, const ObjectSymmetry& symmetry);

/// The rotation between two orientations of an object in degrees, the smallest over the given
/// symmetries of the object (rotations in its mesh frame that map it onto itself; the identity is
/// always included). For a body of revolution, pass rotations about its axis.
double rotation_error_deg(const Eigen::Matrix3d& estimated, const Eigen::Matrix3d& truth,
                          const std::vector<Eigen::Matrix3d>& symmetries = {});

}  // namespace opapack::cell
