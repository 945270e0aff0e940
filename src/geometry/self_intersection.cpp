#include "opapack/geometry/self_intersection.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace opapack::geometry {
namespace {

// Whether segment pq passes through triangle abc: its ends lie more than `tolerance` on either
// side of the triangle's plane, and it meets the plane inside the triangle with every
// barycentric coordinate above 1e-6. Pieces that touch face to face or along an edge, up to
// rounding, do not count.
bool segment_crosses_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, const Eigen::Vector3d& c, double tolerance) {
  const Eigen::Vector3d normal = (b - a).cross(c - a);
  const double twice_area = normal.norm();
  if (twice_area == 0) return false;
  const double dp = normal.dot(p - a) / twice_area, dq = normal.dot(q - a) / twice_area;
  if (!((dp > tolerance && dq < -tolerance) || (dp < -tolerance && dq > tolerance))) return false;
  const Eigen::Vector3d x = p + dp / (dp - dq) * (q - p);
  const Eigen::Vector3d unit = normal / twice_area;
  const double u = (c - b).cross(x - b).dot(unit) / twice_area;
  const double v = (a - c).cross(x - c).dot(unit) / twice_area;
  const double w = 1 - u - v;
  constexpr double kInside = 1e-6;
  return u > kInside && v > kInside && w > kInside;
}

bool triangles_cross(const TriangleMesh& m, const std::array<int, 3>& f, const std::array<int, 3>& g, double tolerance) {
  const auto v = [&m](int i) -> const Eigen::Vector3d& { return m.vertices[static_cast<std::size_t>(i)]; };
  for (int e = 0; e < 3; ++e) {
    if (segment_crosses_triangle(v(f[static_cast<std::size_t>(e)]), v(f[static_cast<std::size_t>((e + 1) % 3)]), v(g[0]), v(g[1]), v(g[2]), tolerance) ||
        segment_crosses_triangle(v(g[static_cast<std::size_t>(e)]), v(g[static_cast<std::size_t>((e + 1) % 3)]), v(f[0]), v(f[1]), v(f[2]), tolerance)) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::size_t count_self_intersections(const TriangleMesh& mesh) {
  const std::size_t n = mesh.faces.size();
  if (n < 2) return 0;
  std::vector<Aabb> boxes(n);
  double mean_extent = 0;
  for (std::size_t f = 0; f < n; ++f) {
    for (int k : mesh.faces[f]) boxes[f].extend(mesh.vertices[static_cast<std::size_t>(k)]);
    mean_extent += boxes[f].extents().maxCoeff();
  }
  mean_extent /= static_cast<double>(n);
  const Aabb all = mesh.bounds();
  // Cells about twice the mean triangle size keep buckets small.
  const double cell = std::max(2 * mean_extent, all.extents().maxCoeff() / 256 + 1e-12);
  auto key = [](long i, long j, long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
  std::unordered_map<long, std::vector<std::size_t>> grid;
  for (std::size_t f = 0; f < n; ++f) {
    const Eigen::Vector3d lo = ((boxes[f].min - all.min) / cell).array().floor();
    const Eigen::Vector3d hi = ((boxes[f].max - all.min) / cell).array().floor();
    for (long i = static_cast<long>(lo.x()); i <= static_cast<long>(hi.x()); ++i) {
      for (long j = static_cast<long>(lo.y()); j <= static_cast<long>(hi.y()); ++j) {
        for (long k = static_cast<long>(lo.z()); k <= static_cast<long>(hi.z()); ++k) grid[key(i, j, k)].push_back(f);
      }
    }
  }
  const double tolerance = 1e-9 * std::max(all.extents().maxCoeff(), 1e-9);  // 1 nm on a 1 m object
  std::vector<std::pair<std::size_t, std::size_t>> crossing;
  for (const auto& [cell_key, faces] : grid) {
    for (std::size_t a = 0; a < faces.size(); ++a) {
      for (std::size_t b = a + 1; b < faces.size(); ++b) {
        const std::size_t f = std::min(faces[a], faces[b]), g = std::max(faces[a], faces[b]);
        const auto& ff = mesh.faces[f];
        const auto& gg = mesh.faces[g];
        bool shares = false;
        for (int x : ff) shares = shares || x == gg[0] || x == gg[1] || x == gg[2];
        if (shares) continue;
        if ((boxes[f].max.array() < boxes[g].min.array()).any() || (boxes[g].max.array() < boxes[f].min.array()).any()) continue;
        if (triangles_cross(mesh, ff, gg, tolerance)) crossing.emplace_back(f, g);
      }
    }
  }
  // A pair spanning several cells is found once per shared cell.
  std::sort(crossing.begin(), crossing.end());
  return static_cast<std::size_t>(std::unique(crossing.begin(), crossing.end()) - crossing.begin());
}

}  // namespace opapack::geometry
