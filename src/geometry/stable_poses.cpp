#include "opapack/geometry/stable_poses.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace opapack::geometry {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace
namespace {

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom and Strackee, 1983).
double triangle_solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return std::abs(2.0 * std::atan2(numerator, denominator));
}

std::vector<Eigen::Vector2d> hull_2d(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(),
            [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); });
  if (points.size() < 3) return points;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> chain(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower hull
    while (k >= 2 && cross(chain[k - 2], chain[k - 1], p) <= 0) --k;
    chain[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(chain[k - 2], chain[k - 1], points[i]) <= 0) --k;
    chain[k++] = points[i];
  }
  chain.resize(k - 1);
  return chain;
}

}  // namespace

double min_area_rectangle_angle(const std::vector<Eigen::Vector2d>& points) {
  const auto hull = hull_2d(points);
  if (hull.size() < 3) return 0.0;
  double best_area = std::numeric_limits<double>::infinity(), best_angle = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() <= 0) continue;
    // Rotating by -theta lays this edge along x; the rectangle is then axis-aligned.
    const double theta = std::atan2(edge.y(), edge.x());
    const double c = std::cos(-theta), s = std::sin(-theta);
    double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    for (const auto& p : hull) {
      const double x = c * p.x() - s * p.y(), y = s * p.x() + c * p.y();
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    // Prefer the smallest area, then the smallest rotation, so results are stable under rounding.
    double angle = std::remainder(-theta, std::numbers::pi / 2);
    const double area = (x1 - x0) * (y1 - y0);
    if (area < best_area * (1 - 1e-9) || (area <= best_area * (1 + 1e-9) && std::abs(angle) < std::abs(best_angle))) {
      best_area = std::min(area, best_area);
      best_angle = angle;
    }
  }
  return best_angle;
}

std::vector<StablePose> stable_poses(const ConvexHull& hull, const Eigen::Vector3d& center_of_mass, int max_poses,
                                     double margin_fraction, double merge_angle_rad) {
  const double margin = margin_fraction * hull.mesh.bounds().extents().maxCoeff();
  std::vector<StablePose> poses;
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const HullFacet& facet = hull.facets[f];
    const double height = facet.offset - facet.normal.dot(center_of_mass);
    if (height <= 0) continue;  // centre of mass not inside the hull
    const Eigen::Vector3d projected = center_of_mass + height * facet.normal;
    bool inside = true;
    double solid_angle = 0;
    const std::size_t n = facet.polygon.size();
    for (std::size_t k = 0; k < n && inside; ++k) {
      const Eigen::Vector3d& a = hull.mesh.vertices[static_cast<std::size_t>(facet.polygon[k])];
      const Eigen::Vector3d& b = hull.mesh.vertices[static_cast<std::size_t>(facet.polygon[(k + 1) % n])];
      // Inward edge normal within the facet plane (polygon is CCW around the outward normal).
      const Eigen::Vector3d inward = facet.normal.cross(b - a).normalized();
      if (inward.dot(projected - a) <= margin) inside = false;
      solid_angle += triangle_solid_angle(projected - center_of_mass, a - center_of_mass, b - center_of_mass);
    }
    if (!inside) continue;
    StablePose pose;
    pose.facet = static_cast<int>(f);
    pose.probability = solid_angle / (4 * std::numbers::pi);
    const Eigen::Matrix3d rest = Eigen::Quaterniond::FromTwoVectors(facet.normal, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector2d> footprint;
    footprint.reserve(hull.mesh.vertices.size());
    for (const auto& v : hull.mesh.vertices) footprint.push_back((rest * v).head<2>());
    const double yaw = min_area_rectangle_angle(footprint);
    pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * rest;
    poses.push_back(pose);
  }
  // Stable facets whose normals are within merge_angle of each other (the strips of a
  // faceted cylinder, the facets of a scan's flat side) are one resting pose: single linkage,
  // represented by the cluster's most probable facet, with the cluster's summed probability.
  std::vector<int> cluster(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) cluster[i] = static_cast<int>(i);
  std::function<int(int)> root = [&](int i) { return cluster[static_cast<std::size_t>(i)] == i ? i : cluster[static_cast<std::size_t>(i)] = root(cluster[static_cast<std::size_t>(i)]); };
  const double cos_merge = std::cos(merge_angle_rad);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      const Eigen::Vector3d& ni = hull.facets[static_cast<std::size_t>(poses[i].facet)].normal;
      const Eigen::Vector3d& nj = hull.facets[static_cast<std::size_t>(poses[j].facet)].normal;
      if (ni.dot(nj) >= cos_merge) cluster[static_cast<std::size_t>(root(static_cast<int>(i)))] = root(static_cast<int>(j));
    }
  }
  std::vector<StablePose> merged;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (root(static_cast<int>(i)) != static_cast<int>(i)) continue;
    StablePose best = poses[i];
    double total = 0;
    for (std::size_t j = 0; j < poses.size(); ++j) {
      if (root(static_cast<int>(j)) != static_cast<int>(i)) continue;
      total += poses[j].probability;
      if (poses[j].probability > best.probability) best = poses[j];
    }
    best.probability = total;
    merged.push_back(best);
  }
  poses = std::move(merged);
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StablePose& a, const StablePose& b) { return a.probability > b.probability; });
  if (poses.size() > static_cast<std::size_t>(max_poses)) poses.resize(static_cast<std::size_t>(max_poses));
  return poses;
}

}  // namespace opapack::geometry
