#include "opapack/cell/pose_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numbers>

#include <Eigen/Eigenvalues>

#include <fmt/format.h>
#include <omp.h>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Random.h>

#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/sampling.hpp"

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

class PreparedModel {
 public:
  std::shared_ptr<o3d::geometry::PointCloud> cloud;
  std::shared_ptr<reg::Feature> features;
  double voxel_m = 0;
};

namespace {

// Open3D draws from one process-wide generator. Seeding it and drawing (surface sampling,
// RANSAC) under this lock makes each call's draws its own when several threads estimate poses
// at once; without it, two cell-run workers interleave their draws and a run with the same seed
// differs from the last.
std::mutex& open3d_random_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

std::shared_ptr<const PreparedModel> prepare_model(const std::vector<const geometry::TriangleMesh*>& model, const PoseEstimationConfig& config) {
  config.validate();
  const std::lock_guard<std::mutex> draws(open3d_random_mutex());
  o3d::utility::random::Seed(static_cast<int>(config.seed % 2147483647u));
  const OpenMpThreads one_thread(1);
  auto prepared = std::make_shared<PreparedModel>();
  prepared->cloud = model_cloud(model, config);
  prepared->features = reg::ComputeFPFHFeature(
      *prepared->cloud, o3d::geometry::KDTreeSearchParamHybrid(config.feature_radius_voxels * config.voxel_m, 100));
  prepared->voxel_m = config.voxel_m;
  return prepared;
}

PoseEstimate estimate_pose(const std::vector<Eigen::Vector3d>& scan, const std::vector<const geometry::TriangleMesh*>& model,
                           const PoseEstimationConfig& config) {
  return estimate_pose(scan, *prepare_model(model, config), config);
}

PoseEstimate estimate_pose(const std::vector<Eigen::Vector3d>& scan, const PreparedModel& model, const PoseEstimationConfig& config,
                           const std::function<bool(const Eigen::Isometry3d&)>& plausible, const std::vector<Eigen::Isometry3d>& starts) {
  config.validate();
  if (model.voxel_m != config.voxel_m) throw_usage(fmt::format("pose estimation voxel_m {} is not the prepared model's {}", config.voxel_m, model.voxel_m));
  // RANSAC's threads draw in an order that differs from run to run: one thread, as the cell's
  // time budget assumes, makes the estimate repeatable. The caller's setting is restored.
  const OpenMpThreads one_thread(1);
  const auto& target = model.cloud;
  const auto& target_features = model.features;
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

  const double ransac_distance = config.ransac_distance_voxels * config.voxel_m;
  const reg::CorrespondenceCheckerBasedOnEdgeLength edges(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance distance(ransac_distance);
  // RANSAC draws from Open3D's process-wide generator: seeded per call, under the lock, so that
  // an estimate depends on its inputs and config alone.
  const reg::RegistrationResult coarse = [&] {
    const std::lock_guard<std::mutex> draws(open3d_random_mutex());
    o3d::utility::random::Seed(static_cast<int>(config.seed % 2147483647u));
    return reg::RegistrationRANSACBasedOnFeatureMatching(
        *source, *target, *source_features, *target_features, false, ransac_distance, reg::TransformationEstimationPointToPoint(false), 3,
        {std::cref<reg::CorrespondenceChecker>(edges), std::cref<reg::CorrespondenceChecker>(distance)},
        reg::RANSACConvergenceCriteria(config.ransac_iterations, config.ransac_confidence));
  }();
  // ICP from a wide correspondence distance down to the fine one, so that a RANSAC pose a few
  // voxels off is pulled in before the fine distance would see too few correspondences.
  const auto refine = [&](const Eigen::Matrix4d& model_from_world) {
    reg::RegistrationResult fine(model_from_world);
    for (const double scale : {4.0, 2.0, 1.0}) {
      fine = reg::RegistrationICP(*source, *target, scale * config.icp_distance_voxels * config.voxel_m, fine.transformation_,
                                  reg::TransformationEstimationPointToPlane(), reg::ICPConvergenceCriteria(1e-7, 1e-7, 50));
    }
    return fine;
  };
  reg::RegistrationResult best = refine(coarse.transformation_);
  if (plausible && !plausible(Eigen::Isometry3d(best.transformation_).inverse())) {
    // Every start gets one coarse ICP; the three that fit best are refined in full.
    struct Rough {
      double fitness, rmse;
      Eigen::Matrix4d transformation;
    };
    std::vector<Rough> rough;
    for (const auto& start : starts) {
      const auto r = reg::RegistrationICP(*source, *target, 4.0 * config.icp_distance_voxels * config.voxel_m, start.inverse().matrix(),
                                          reg::TransformationEstimationPointToPlane(), reg::ICPConvergenceCriteria(1e-6, 1e-6, 15));
      rough.push_back({r.fitness_, r.inlier_rmse_, r.transformation_});
    }
    std::stable_sort(rough.begin(), rough.end(), [](const Rough& a, const Rough& b) {
      return a.fitness != b.fitness ? a.fitness > b.fitness : a.rmse < b.rmse;
    });
    if (rough.size() > 3) rough.resize(3);
    for (const Rough& start : rough) {
      const reg::RegistrationResult candidate = refine(start.transformation);
      const bool better = candidate.fitness_ > best.fitness_ + 1e-3 ||
                          (std::abs(candidate.fitness_ - best.fitness_) <= 1e-3 && candidate.inlier_rmse_ < best.inlier_rmse_);
      if (better || (!plausible(Eigen::Isometry3d(best.transformation_).inverse()) && plausible(Eigen::Isometry3d(candidate.transformation_).inverse()) &&
                     candidate.fitness_ > best.fitness_ - 0.05)) {
        best = candidate;
      }
    }
  }
  // The registration maps scan points into the model frame: the model's pose is its inverse.
  Eigen::Isometry3d model_from_world(best.transformation_);
  out.world_from_model = model_from_world.inverse();
  out.fitness = best.fitness_;
  out.rmse_m = best.inlier_rmse_;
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

RegistrationPoseEstimator::RegistrationPoseEstimator(const catalog::Catalog& catalog, const PoseEstimationConfig& config,
                                                     std::optional<double> table_z)
    : catalog_(&catalog), config_(config), table_z_(table_z) {
  config_.validate();
}

PoseEstimate RegistrationPoseEstimator::estimate(const std::vector<Eigen::Vector3d>& scan, std::size_t catalog_index) {
  if (catalog_index >= catalog_->size()) throw_usage(fmt::format("pose estimation of object {} of a catalog of {}", catalog_index, catalog_->size()));
  auto found = prepared_.find(catalog_index);
  if (found == prepared_.end()) found = prepared_.emplace(catalog_index, prepare_model({&catalog_->objects()[catalog_index].mesh}, config_)).first;
  if (!table_z_) return estimate_pose(scan, *found->second, config_);
  // On a table, the object lies in one of its stable poses: a registration that puts it through
  // the table or on no face of its own is a symmetric mismatch of the partial view, so each
  // stable pose at 12 yaws over the scan is refined too and the best fit kept.
  const catalog::CatalogObject& object = catalog_->objects()[catalog_index];
  const double table_z = *table_z_;
  const auto lowest = [&](const Eigen::Isometry3d& pose) {
    double low = std::numeric_limits<double>::infinity();
    for (const auto& v : object.hull.mesh.vertices) low = std::min(low, (pose * v).z());
    return low;
  };
  const double min_cos = std::cos(10.0 * std::numbers::pi / 180);
  const auto plausible = [&](const Eigen::Isometry3d& pose) {
    if (std::abs(lowest(pose) - table_z) > 0.005) return false;
    const Eigen::Vector3d up = pose.linear().transpose() * Eigen::Vector3d::UnitZ();
    return std::any_of(object.poses.begin(), object.poses.end(), [&](const geometry::StablePose& p) {
      return (p.rotation.transpose() * Eigen::Vector3d::UnitZ()).dot(up) >= min_cos;
    });
  };
  Eigen::Vector2d scan_centre = Eigen::Vector2d::Zero();
  for (const auto& p : scan) scan_centre += p.head<2>();
  scan_centre /= std::max<double>(1.0, static_cast<double>(scan.size()));
  std::vector<Eigen::Isometry3d> starts;
  const std::size_t poses = std::min<std::size_t>(object.poses.size(), 4);
  for (std::size_t k = 0; k < poses; ++k) {
    for (int step = 0; step < 12; ++step) {
      Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
      start.linear() = Eigen::AngleAxisd(step * std::numbers::pi / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix() * object.poses[k].rotation;
      const Eigen::Vector3d centre = start.linear() * Eigen::Vector3d((object.mesh.bounds().min + object.mesh.bounds().max) / 2);
      start.translation() = Eigen::Vector3d(scan_centre.x() - centre.x(), scan_centre.y() - centre.y(), 0);
      start.translation().z() = table_z - lowest(start);
      starts.push_back(start);
    }
  }
  return estimate_pose(scan, *found->second, config_, plausible, starts);
}

ObjectSymmetry find_symmetries(const geometry::TriangleMesh& mesh, double tolerance_m) {
  ObjectSymmetry out;
  Rng rng(1);
  const std::vector<Eigen::Vector3d> points = geometry::sample_surface({&mesh}, 3000, rng);
  for (const auto& p : points) out.centre += p;
  out.centre /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - out.centre) * (p - out.centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  o3d::geometry::PointCloud cloud;
  cloud.points_ = points;
  const o3d::geometry::KDTreeFlann tree(cloud);
  const auto maps_onto_itself = [&](const Eigen::Matrix3d& rotation) {
    double sum = 0;
    std::vector<int> index(1);
    std::vector<double> distance_sq(1);
    for (const auto& p : points) {
      tree.SearchKNN(Eigen::Vector3d(out.centre + rotation * (p - out.centre)), 1, index, distance_sq);
      sum += std::sqrt(distance_sq[0]);
    }
    return sum / static_cast<double>(points.size()) <= tolerance_m;
  };
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d axis = eigen.eigenvectors().col(a).normalized();
    std::vector<Eigen::Matrix3d> about;
    for (int step = 1; step < 24; ++step) {
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(step * std::numbers::pi / 12, axis).toRotationMatrix();
      if (maps_onto_itself(turn)) about.push_back(turn);
    }
    if (about.size() == 23 && !out.axis) {
      out.axis = axis;
    } else {
      out.rotations.insert(out.rotations.end(), about.begin(), about.end());
    }
  }
  return out;
}

PoseError pose_error(const Eigen::Isometry3d& estimated, const Eigen::Isometry3d& truth, const ObjectSymmetry& symmetry) {
  PoseError e;
  e.translation_m = (estimated * symmetry.centre - truth * symmetry.centre).norm();
  if (!symmetry.axis) {
    e.rotation_deg = rotation_error_deg(estimated.linear(), truth.linear(), symmetry.rotations);
    return e;
  }
  // A turn about the axis changes nothing: only where the axis points counts, up to the
  // discrete symmetries (a can turned end over end).
  const Eigen::Vector3d seen = estimated.linear() * *symmetry.axis;
  const auto angle = [&](const Eigen::Vector3d& axis) {
    return std::acos(std::clamp(seen.dot(truth.linear() * axis), -1.0, 1.0)) * 180.0 / std::numbers::pi;
  };
  e.rotation_deg = angle(*symmetry.axis);
  for (const auto& s : symmetry.rotations) e.rotation_deg = std::min(e.rotation_deg, angle(s * *symmetry.axis));
  return e;
}

}  // namespace opapack::cell
