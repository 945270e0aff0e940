#include "opapack/catalog/shapes.hpp"

#include <cmath>
#include <numbers>

#include "opapack/geometry/hull.hpp"

namespace opapack::catalog::shapes {
namespace {

TriangleMesh hull_of(const std::vector<Eigen::Vector3d>& points) { return geometry::convex_hull(points, "builtin shape").mesh; }

}  // namespace

TriangleMesh box(double sx, double sy, double sz, const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) points.push_back(origin + Eigen::Vector3d(i & 1 ? sx : 0, i & 2 ? sy : 0, i & 4 ? sz : 0));
  return hull_of(points);
}

TriangleMesh frustum(double r_bottom, double r_top, double height, double z0, int segments, double cx, double cy) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < segments; ++k) {
    const double a = 2 * std::numbers::pi * k / segments;
    points.emplace_back(cx + r_bottom * std::cos(a), cy + r_bottom * std::sin(a), z0);
    points.emplace_back(cx + r_top * std::cos(a), cy + r_top * std::sin(a), z0 + height);
  }
  return hull_of(points);
}

TriangleMesh cylinder(double radius, double height, double z0, int segments) {
  return frustum(radius, radius, height, z0, segments);
}

TriangleMesh ellipsoid(double rx, double ry, double rz, const Eigen::Vector3d& centre, int rings, int segments) {
  std::vector<Eigen::Vector3d> points{centre + Eigen::Vector3d(0, 0, -rz), centre + Eigen::Vector3d(0, 0, rz)};
  for (int r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      points.push_back(centre + Eigen::Vector3d(rx * std::sin(polar) * std::cos(a), ry * std::sin(polar) * std::sin(a),
                                                -rz * std::cos(polar)));
    }
  }
  return hull_of(points);
}

std::vector<TriangleMesh> lathe(const std::vector<std::pair<double, double>>& profile, int segments) {
  std::vector<TriangleMesh> pieces;
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    const auto [r0, z0] = profile[k];
    const auto [r1, z1] = profile[k + 1];
    if (z1 - z0 <= 1e-9) continue;  // a step in radius: the neighbouring frusta already bound it
    pieces.push_back(frustum(r0, r1, z1 - z0, z0, segments));
  }
  return pieces;
}

}  // namespace opapack::catalog::shapes
