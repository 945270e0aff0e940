#include "opapack/cell/pose_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Random.h>

#include "opapack/core/error.hpp"

namespace opapack::cell {

namespace o3d = open3d;
namespace reg = open3d::pipelines::registration;

void PoseEstimationConfig::validate() const {
  const auto positive = [](const char* name, double value) {
    if (!std::isfinite(value) || value <= 0) throw_usage(fmt::format("pose estimation {} {} must be positive", name, value));
  };
  positive("voxel_m", voxel_m);
  positive("outlier_std_ratio", outlier_std_ratio);
  positive("normal_radius_voxels", normal_radius_voxels);
  positive("feature_radius_voxels", feature_radius_voxels);
  positive("ransac_distance_voxels", ransac_distance_voxels);
  positive("icp_distance_voxels", icp_distance_voxels);
  if (outlier_neighbours < 1) throw_usage(fmt::format("pose estimation outlier_neighbours {} must be at least 1", outlier_neighbours));
  if (model_points < 100) throw_usage(fmt::format("pose estimation model_points {} must be at least 100", model_points));
  if (ransac_iterations < 1) throw_usage(fmt::format("pose estimation ransac_iterations {} must be at least 1", ransac_iterations));
  if (!(ransac_confidence > 0 && ransac_confidence < 1)) {
    throw_usage(fmt::format("pose estimation ransac_confidence {} is outside (0, 1)", ransac_confidence));
  }
}

namespace {

class OpenMpThreads {
 public:
  explicit OpenMpThreads(int threads) : previous_(omp_get_max_threads()) { omp_set_num_threads(threads); }
  ~OpenMpThreads() { omp_set_num_threads(previous_); }
  OpenMpThreads(const OpenMpThreads&) = delete;
  OpenMpThreads& operator=(const OpenMpThreads&) = delete;

 private:
  int previous_;
};

// The model's surface as a cloud with outward normals (the triangles' own), downsampled as the
// scan is, so that both clouds have the same density for FPFH.
std::shared_ptr<o3d::geometry::PointCloud> model_cloud(const std::vector<const geometry::TriangleMesh*>& model, const PoseEstimationConfig& c) {
  o3d::geometry::TriangleMesh mesh;
  double area = 0;
  for (const auto* part : model) {
    const auto offset = static_cast<int>(mesh.vertices_.size());
    mesh.vertices_.insert(mesh.vertices_.end(), part->vertices.begin(), part->vertices.end());
    for (const auto& f : part->faces) mesh.triangles_.emplace_back(f[0] + offset, f[1] + offset, f[2] + offset);
    area += part->area();
  }
  if (mesh.triangles_.empty()) throw_input("pose estimation", "the model has no faces");
  mesh.ComputeTriangleNormals();
  // At least four samples per voxel of surface, so that the downsampled model is as dense as the
  // downsampled scan.
  const double per_voxel = 4.0 * area / (c.voxel_m * c.voxel_m);
  const auto count = static_cast<std::size_t>(std::clamp(per_voxel, static_cast<double>(c.model_points), 400000.0));
  const auto dense = mesh.SamplePointsUniformly(count, true);
  auto cloud = dense->VoxelDownSample(c.voxel_m);
  // Scanned meshes are often wound inconsistently, so the triangles' normals can point inwards
  // in places; FPFH depends on the normals' sense. Normals from the points, each turned away from
  // the centroid, are consistent for the convex-ish shapes of packed objects.
  cloud->EstimateNormals(o3d::geometry::KDTreeSearchParamHybrid(c.normal_radius_voxels * c.voxel_m, 30));
  const Eigen::Vector3d centroid = cloud->GetCenter();
  for (std::size_t i = 0; i < cloud->points_.size(); ++i) {
    if (cloud->normals_[i].dot(cloud->points_[i] - centroid) < 0) cloud->normals_[i] = -cloud->normals_[i];
  }
  return cloud;
}

}  // namespace

PoseEstimate estimate_pose(const std::vector<Eigen::Vector3d>& scan, const std::vector<const geometry::TriangleMesh*>& model,
                           const PoseEstimationConfig& config) {
  config.validate();
  // Open3D's sampling and RANSAC draw from its process-wide generator: seed it per call, so that
  // an estimate depends on its inputs and config alone.
  o3d::utility::random::Seed(static_cast<int>(config.seed % 2147483647u));
  // RANSAC's threads draw in an order that differs from run to run: one thread, as the cell's
  // time budget assumes, makes the estimate repeatable. The caller's setting is restored.
  const OpenMpThreads one_thread(1);
  const auto target = model_cloud(model, config);
  PoseEstimate out;
  o3d::geometry::PointCloud raw;
  raw.points_ = scan;
  const auto down = raw.VoxelDownSample(config.voxel_m);
  auto [source, kept] = down->RemoveStatisticalOutliers(static_cast<std::size_t>(config.outlier_neighbours), config.outlier_std_ratio);
  out.scan_points = source->points_.size();
  if (source->points_.size() < 30) return out;

  const double normal_radius = config.normal_radius_voxels * config.voxel_m;
  const double feature_radius = config.feature_radius_voxels * config.voxel_m;
  // Scan normals face the camera, which looks down: up is towards it.
  source->EstimateNormals(o3d::geometry::KDTreeSearchParamHybrid(normal_radius, 30));
  source->OrientNormalsToAlignWithDirection(Eigen::Vector3d::UnitZ());
  const auto source_features = reg::ComputeFPFHFeature(*source, o3d::geometry::KDTreeSearchParamHybrid(feature_radius, 100));
  const auto target_features = reg::ComputeFPFHFeature(*target, o3d::geometry::KDTreeSearchParamHybrid(feature_radius, 100));

  const double ransac_distance = config.ransac_distance_voxels * config.voxel_m;
  const reg::CorrespondenceCheckerBasedOnEdgeLength edges(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance distance(ransac_distance);
  const auto coarse = reg::RegistrationRANSACBasedOnFeatureMatching(
      *source, *target, *source_features, *target_features, false, ransac_distance, reg::TransformationEstimationPointToPoint(false), 3,
      {std::cref<reg::CorrespondenceChecker>(edges), std::cref<reg::CorrespondenceChecker>(distance)},
      reg::RANSACConvergenceCriteria(config.ransac_iterations, config.ransac_confidence));
  // ICP from a wide correspondence distance down to the fine one, so that a RANSAC pose a few
  // voxels off is pulled in before the fine distance would see too few correspondences.
  reg::RegistrationResult fine(coarse.transformation_);
  for (const double scale : {4.0, 2.0, 1.0}) {
    fine = reg::RegistrationICP(*source, *target, scale * config.icp_distance_voxels * config.voxel_m, fine.transformation_,
                                reg::TransformationEstimationPointToPlane(), reg::ICPConvergenceCriteria(1e-7, 1e-7, 50));
  }
  // The registration maps scan points into the model frame: the model's pose is its inverse.
  Eigen::Isometry3d model_from_world(fine.transformation_);
  out.world_from_model = model_from_world.inverse();
  out.fitness = fine.fitness_;
  out.rmse_m = fine.inlier_rmse_;
  out.found = true;
  return out;
}

double rotation_error_deg(const Eigen::Matrix3d& estimated, const Eigen::Matrix3d& truth, const std::vector<Eigen::Matrix3d>& symmetries) {
  const auto angle = [&](const Eigen::Matrix3d& symmetry) {
    // The estimate is right when it equals the truth composed with a symmetry of the object.
    const Eigen::Matrix3d difference = estimated.transpose() * truth * symmetry;
    const double c = std::clamp((difference.trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * 180.0 / std::numbers::pi;
  };
  double best = angle(Eigen::Matrix3d::Identity());
  for (const auto& s : symmetries) best = std::min(best, angle(s));
  return best;
}

}  // namespace opapack::cell
