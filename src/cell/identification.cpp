#include "opapack/cell/identification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/cell/perception.hpp"

namespace opapack::cell {

namespace {

constexpr double kGrid = 0.002;  // the table-plane grid the descriptor is measured on (m)

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const auto rank = static_cast<std::ptrdiff_t>(std::floor(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  return values[static_cast<std::size_t>(rank)];
}

}  // namespace

ShapeDescriptor describe(const std::vector<Eigen::Vector3d>& object_points, double table_z) {
  ShapeDescriptor d;
  d.points = object_points.size();
  if (object_points.empty()) return d;
  // The highest point per grid cell: the surface the camera sees, independent of how many
  // pixels fall on a cell (which depends on the distance to the camera).
  std::unordered_map<std::int64_t, double> top;
  for (const auto& p : object_points) {
    const auto i = static_cast<std::int64_t>(std::floor(p.x() / kGrid));
    const auto j = static_cast<std::int64_t>(std::floor(p.y() / kGrid));
    const std::int64_t cell = (i << 32) ^ (j & 0xffffffff);
    const double h = p.z() - table_z;
    auto [it, inserted] = top.emplace(cell, h);
    if (!inserted) it->second = std::max(it->second, h);
  }
  std::vector<double> heights;
  heights.reserve(top.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> cells;
  cells.reserve(top.size());
  for (const auto& [cell, h] : top) {
    const auto i = static_cast<double>(static_cast<std::int32_t>(cell >> 32));
    const auto j = static_cast<double>(static_cast<std::int32_t>(cell & 0xffffffff));
    cells.emplace_back((i + 0.5) * kGrid, (j + 0.5) * kGrid);
    mean += cells.back();
    heights.push_back(h);
  }
  mean /= static_cast<double>(cells.size());
  d.area_m2 = static_cast<double>(cells.size()) * kGrid * kGrid;
  for (const double h : heights) d.volume_m3 += std::max(h, 0.0) * kGrid * kGrid;
  d.height_m = percentile(heights, 0.98);
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const auto& c : cells) covariance += (c - mean) * (c - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d major = eigen.eigenvectors().col(1), minor = eigen.eigenvectors().col(0);
  std::vector<double> along, across;
  for (const auto& c : cells) {
    along.push_back((c - mean).dot(major));
    across.push_back((c - mean).dot(minor));
  }
  d.length_m = percentile(along, 0.99) - percentile(along, 0.01) + kGrid;
  d.width_m = percentile(across, 0.99) - percentile(across, 0.01) + kGrid;
  if (d.height_m > 0) {
    for (const double h : heights) {
      const auto bin = static_cast<std::size_t>(std::clamp(h / d.height_m * 8.0, 0.0, 7.999));
      d.height_histogram[bin] += 1.0 / static_cast<double>(heights.size());
    }
  }
  return d;
}

double descriptor_distance(const ShapeDescriptor& a, const ShapeDescriptor& b) {
  // Sizes as logarithmic ratios, each floored at what the 2 mm grid and the sensor resolve, so
  // that a flat object's few millimetres of height do not dominate.
  const auto ratio = [](double x, double y, double floor) { return std::abs(std::log((x + floor) / (y + floor))); };
  double d = 2.0 * ratio(a.height_m, b.height_m, 0.004) + 1.5 * ratio(a.length_m, b.length_m, 0.004) +
             1.5 * ratio(a.width_m, b.width_m, 0.004) + ratio(a.area_m2, b.area_m2, 1e-5) + ratio(a.volume_m3, b.volume_m3, 2e-7);
  double histogram = 0;
  for (std::size_t k = 0; k < a.height_histogram.size(); ++k) histogram += std::abs(a.height_histogram[k] - b.height_histogram[k]);
  return d + 0.5 * histogram;
}

Eigen::Isometry3d resting_pose(const catalog::CatalogObject& object, std::size_t pose, double yaw_rad, const Eigen::Vector2d& centre) {
  if (pose >= object.poses.size()) throw_internal(fmt::format("object '{}' has no stable pose {}", object.id, pose));
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * object.poses[pose].rotation;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const auto& v : object.mesh.vertices) {
    const Eigen::Vector3d p = rotation * v;
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = Eigen::Vector3d(centre.x() - (low.x() + high.x()) / 2, centre.y() - (low.y() + high.y()) / 2, -low.z());
  return t;
}

TemplateIdentifier::TemplateIdentifier(const catalog::Catalog& catalog, const std::vector<std::size_t>& candidates, const CellLayout& layout,
                                       const TemplateConfig& config) {
  if (candidates.empty()) throw_usage("identification needs at least one candidate object");
  if (config.poses < 1 || config.yaws < 1) throw_usage(fmt::format("template poses {} and yaws {} must be at least 1", config.poses, config.yaws));
  for (const std::size_t c : candidates) {
    if (c >= catalog.size()) throw_usage(fmt::format("identification candidate {} is not in the catalog of {} objects", c, catalog.size()));
  }
  struct Job {
    std::size_t catalog_index, pose;
    double yaw;
  };
  std::vector<Job> jobs;
  for (const std::size_t c : candidates) {
    const auto poses = std::min<std::size_t>(static_cast<std::size_t>(config.poses), catalog.objects()[c].poses.size());
    for (std::size_t p = 0; p < poses; ++p) {
      for (int y = 0; y < config.yaws; ++y) jobs.push_back({c, p, std::numbers::pi / 2 * y / config.yaws});
    }
  }
  templates_.resize(jobs.size());
  const Eigen::Vector2d centre = layout.regions.front().centre();
  parallel_for(jobs.size(), config.workers, [&](std::size_t j, std::size_t) {
    const auto& object = catalog.objects()[jobs[j].catalog_index];
    const DepthImage image = render_depth({PosedMesh(object.mesh, resting_pose(object, jobs[j].pose, jobs[j].yaw, centre))},
                                          layout.buffer_intrinsics, layout.buffer_camera);
    // Only the object is in the scene, so every return of the first region is the object's.
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : world_points(image, layout.buffer_intrinsics, layout.buffer_camera)) {
      if (p.z() > 0.004) points.push_back(p);
    }
    templates_[j] = {jobs[j].catalog_index, describe(points)};
  });
}

Identification TemplateIdentifier::identify(const std::vector<Eigen::Vector3d>& object_points) const {
  if (object_points.empty()) throw_usage("identification of an empty scan");
  const ShapeDescriptor seen = describe(object_points);
  // The best template per object, then the best two objects.
  std::unordered_map<std::size_t, std::pair<double, std::size_t>> best;
  for (const auto& t : templates_) {
    const double d = descriptor_distance(seen, t.descriptor);
    auto [it, inserted] = best.emplace(t.catalog_index, std::pair{d, t.descriptor.points});
    if (!inserted && d < it->second.first) it->second = {d, t.descriptor.points};
  }
  Identification out;
  out.distance = out.runner_up_distance = std::numeric_limits<double>::infinity();
  for (const auto& [index, value] : best) {
    const auto [d, points] = value;
    // Ties go to the lower catalog index, so the answer does not depend on the map's order.
    if (d < out.distance || (d == out.distance && index < out.catalog_index)) {
      out.runner_up = out.catalog_index;
      out.runner_up_distance = out.distance;
      out.catalog_index = index;
      out.distance = d;
      out.expected_points = points;
    } else if (d < out.runner_up_distance || (d == out.runner_up_distance && index < out.runner_up)) {
      out.runner_up = index;
      out.runner_up_distance = d;
    }
  }
  return out;
}

}  // namespace opapack::cell
