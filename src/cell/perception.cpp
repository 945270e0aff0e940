#include "opapack/cell/perception.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "opapack/core/error.hpp"

namespace opapack::cell {

bool RegionScan::incomplete(double nominal_fill) const {
  return static_cast<double>(returns) < kRescanFraction * nominal_fill * static_cast<double>(pixels);
}

namespace {

void check_shape(const DepthImage& image, const PinholeIntrinsics& k, const char* camera) {
  if (image.width != k.width || image.height != k.height || image.depth_m.size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height)) {
    throw_usage(fmt::format("{} image is {} x {} with {} values, not the camera's {} x {}", camera, image.width, image.height,
                            image.depth_m.size(), k.width, k.height));
  }
}

// The ray through pixel (u, v)'s centre, world frame, scaled so that its camera-frame z is 1:
// a return at depth z is then at origin + z * ray.
Eigen::Vector3d pixel_ray(const PinholeIntrinsics& k, const Eigen::Isometry3d& world_from_camera, int u, int v) {
  return world_from_camera.linear() * Eigen::Vector3d((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0);
}

}  // namespace

std::vector<RegionScan> scan_regions(const DepthImage& image, const CellLayout& layout, double table_clearance_m) {
  const PinholeIntrinsics& k = layout.buffer_intrinsics;
  check_shape(image, k, "buffer camera");
  const Eigen::Isometry3d& camera = layout.buffer_camera;
  const Eigen::Vector3d origin = camera.translation();
  std::vector<RegionScan> scans(layout.regions.size());
  for (std::size_t r = 0; r < scans.size(); ++r) scans[r].region = static_cast<int>(r);
  const auto region_of = [&](double x, double y) {
    for (std::size_t r = 0; r < layout.regions.size(); ++r) {
      if (layout.regions[r].contains(x, y)) return static_cast<int>(r);
    }
    return -1;
  };
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray = pixel_ray(k, camera, u, v);
      if (ray.z() >= 0) continue;  // looks away from the table
      const Eigen::Vector3d on_table = origin + (-origin.z() / ray.z()) * ray;
      const float depth = image.at(u, v);
      const int counted = region_of(on_table.x(), on_table.y());
      if (counted >= 0) {
        ++scans[static_cast<std::size_t>(counted)].pixels;
        if (depth > 0) ++scans[static_cast<std::size_t>(counted)].returns;
      }
      if (depth <= 0) continue;
      const Eigen::Vector3d point = origin + static_cast<double>(depth) * ray;
      if (point.z() <= table_clearance_m) continue;
      // The object's points by where they are, which for a tall object's top differs from where
      // its pixel's ray meets the table.
      const int holder = region_of(point.x(), point.y());
      if (holder >= 0) scans[static_cast<std::size_t>(holder)].object_points.push_back(point);
    }
  }
  return scans;
}

std::vector<float> box_heightmap(const DepthImage& image, const CellLayout& layout, const std::vector<float>& previous) {
  const PinholeIntrinsics& k = layout.box_intrinsics;
  check_shape(image, k, "box camera");
  const int nx = layout.box.nx(), ny = layout.box.ny();
  if (previous.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)) {
    throw_usage(fmt::format("box heightmap belief has {} cells, not {} x {}", previous.size(), nx, ny));
  }
  const Eigen::Isometry3d& camera = layout.box_camera;
  const Eigen::Vector3d origin = camera.translation();
  std::vector<std::vector<float>> seen(previous.size());
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float depth = image.at(u, v);
      if (depth <= 0) continue;
      const Eigen::Vector3d in_box = origin + static_cast<double>(depth) * pixel_ray(k, camera, u, v) - layout.box_origin;
      const auto i = static_cast<int>(std::floor(in_box.x() / layout.box.cell_m));
      const auto j = static_cast<int>(std::floor(in_box.y() / layout.box.cell_m));
      if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
      seen[static_cast<std::size_t>(i) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j)].push_back(
          static_cast<float>(std::clamp(in_box.z(), 0.0, layout.box.height_m)));
    }
  }
  std::vector<float> heights = previous;
  for (std::size_t c = 0; c < seen.size(); ++c) {
    auto& values = seen[c];
    if (values.empty()) continue;
    // The 95th percentile rather than the highest return: the highest of a cell's hundred noisy
    // returns sits a few noise widths above the surface.
    const auto rank = static_cast<std::ptrdiff_t>(std::floor(0.95 * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    heights[c] = values[static_cast<std::size_t>(rank)];
  }
  return heights;
}

std::vector<PickPoint> pick_points(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre, std::size_t count,
                                   double search_radius_m, double lip_radius_m, double spacing_m) {
  // A hash grid of lip-sized cells, so that a patch gathers its neighbours from 9 cells.
  const double cell = lip_radius_m;
  const auto key = [&](std::int64_t i, std::int64_t j) { return (i << 32) ^ (j & 0xffffffff); };
  const auto cell_of = [&](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t p = 0; p < points.size(); ++p) grid[key(cell_of(points[p].x()), cell_of(points[p].y()))].push_back(p);
  const auto near = [&](const Eigen::Vector3d& at, double radius, const auto& visit) {
    const std::int64_t i0 = cell_of(at.x()), j0 = cell_of(at.y());
    for (std::int64_t i = i0 - 1; i <= i0 + 1; ++i) {
      for (std::int64_t j = j0 - 1; j <= j0 + 1; ++j) {
        const auto found = grid.find(key(i, j));
        if (found == grid.end()) continue;
        for (const std::size_t q : found->second) {
          if (std::hypot(points[q].x() - at.x(), points[q].y() - at.y()) <= radius) visit(points[q]);
        }
      }
    }
  };

  struct Scored {
    PickPoint pick;
    double score = 0;
  };
  std::vector<Scored> scored;
  // Patch centres on a grid of a third of the lip radius: enough to find the flattest spot.
  std::unordered_set<std::int64_t> tried;
  const double step = lip_radius_m / 3;
  constexpr int kLipSamples = 12;
  constexpr double kLipGap = 0.0015, kLipOffPlane = 0.002;
  const double kMinNormalZ = std::cos(std::numbers::pi / 6);
  for (const auto& p : points) {
    if (std::hypot(p.x() - centre.x(), p.y() - centre.y()) > search_radius_m) continue;
    if (!tried.insert(key(static_cast<std::int64_t>(std::floor(p.x() / step)), static_cast<std::int64_t>(std::floor(p.y() / step)))).second) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> patch;
    near(p, lip_radius_m, [&](const Eigen::Vector3d& q) { patch.push_back(q); });
    if (patch.size() < 10) continue;
    for (const auto& q : patch) mean += q;
    mean /= static_cast<double>(patch.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto& q : patch) covariance += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    const double total = eigen.eigenvalues().sum();
    if (total <= 0) continue;
    Scored s;
    s.pick.point = p;
    s.pick.normal = eigen.eigenvectors().col(0).normalized();
    if (s.pick.normal.z() < 0) s.pick.normal = -s.pick.normal;  // towards the camera above
    s.pick.curvature = eigen.eigenvalues()(0) / total;
    // The arm picks from above: a steep side seen at a slant is not a place for the cup.
    if (s.pick.normal.z() < kMinNormalZ) continue;
    // The lip must rest on the scan all round: a patch at the object's edge would leak.
    const Eigen::Vector3d u = (Eigen::Vector3d::UnitX() - s.pick.normal.x() * s.pick.normal).normalized();
    const Eigen::Vector3d v = s.pick.normal.cross(u);
    bool lip_on_surface = true;
    for (int k = 0; k < kLipSamples && lip_on_surface; ++k) {
      const double angle = 2 * std::numbers::pi * k / kLipSamples;
      const Eigen::Vector3d lip = p + lip_radius_m * (std::cos(angle) * u + std::sin(angle) * v);
      bool supported = false;
      near(lip, kLipGap, [&](const Eigen::Vector3d& q) { supported = supported || std::abs((q - p).dot(s.pick.normal)) <= kLipOffPlane; });
      lip_on_surface = supported;
    }
    if (!lip_on_surface) continue;
    // Curvature first; a little for the distance from the centre (a pick far off the centre of
    // mass swings the object), and for a tilted normal (a steep approach).
    const double distance = std::hypot(p.x() - centre.x(), p.y() - centre.y()) / search_radius_m;
    s.score = s.pick.curvature + 0.01 * distance + 0.1 * (1.0 - s.pick.normal.z());
    scored.push_back(s);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.score < b.score; });
  std::vector<PickPoint> out;
  for (const auto& s : scored) {
    if (out.size() >= count) break;
    const bool spaced = std::all_of(out.begin(), out.end(), [&](const PickPoint& o) { return (o.point - s.pick.point).norm() >= spacing_m; });
    if (spaced) out.push_back(s.pick);
  }
  return out;
}

}  // namespace opapack::cell
