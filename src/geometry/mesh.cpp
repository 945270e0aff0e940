#include "opapack/geometry/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace opapack::geometry {

Aabb TriangleMesh::bounds() const {
  Aabb box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3d face_cross(const TriangleMesh& mesh, std::size_t face) {
  const auto& f = mesh.faces[face];
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
  const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(f[1])];
  const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(f[2])];
  return (b - a).cross(c - a);
}

double TriangleMesh::area() const {
  double total = 0;
  for (std::size_t i = 0; i < faces.size(); ++i) total += 0.5 * face_cross(*this, i).norm();
  return total;
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3d& transform) const {
  TriangleMesh out;
  out.faces = faces;
  out.vertices.reserve(vertices.size());
  for (const auto& v : vertices) out.vertices.push_back(transform * v);
  return out;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& f : other.faces) faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

void TriangleMesh::weld(double tolerance_m) {
  // Snap to a grid of the tolerance, then merge vertices that share a grid key.
  std::map<std::tuple<long long, long long, long long>, int> index_of;
  std::vector<int> remap(vertices.size());
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(vertices.size());
  const double scale = 1.0 / std::max(tolerance_m, 1e-15);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto& v = vertices[i];
    const auto key = std::make_tuple(std::llround(v.x() * scale), std::llround(v.y() * scale),
                                     std::llround(v.z() * scale));
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(kept.size()));
    if (inserted) kept.push_back(v);
    remap[i] = it->second;
  }
  std::vector<std::array<int, 3>> kept_faces;
  kept_faces.reserve(faces.size());
  for (const auto& f : faces) {
    const std::array<int, 3> g{remap[static_cast<std::size_t>(f[0])], remap[static_cast<std::size_t>(f[1])],
                               remap[static_cast<std::size_t>(f[2])]};
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) kept_faces.push_back(g);
  }
  vertices = std::move(kept);
  faces = std::move(kept_faces);
}

TriangleMesh simplified(const TriangleMesh& mesh, std::size_t max_faces) {
  if (mesh.faces.size() <= max_faces) return mesh;
  const Aabb box = mesh.bounds();
  const double longest = box.extents().maxCoeff();
  if (!(longest > 0)) return mesh;
  for (double cell = longest / 200.0;; cell *= 1.25) {
    std::map<std::tuple<long long, long long, long long>, int> group_of;
    std::vector<int> remap(mesh.vertices.size());
    std::vector<Eigen::Vector3d> sums;
    std::vector<int> counts;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3d q = (mesh.vertices[i] - box.min) / cell;
      const auto key = std::make_tuple(std::llround(std::floor(q.x())), std::llround(std::floor(q.y())), std::llround(std::floor(q.z())));
      const auto [it, inserted] = group_of.emplace(key, static_cast<int>(sums.size()));
      if (inserted) {
        sums.push_back(Eigen::Vector3d::Zero());
        counts.push_back(0);
      }
      sums[static_cast<std::size_t>(it->second)] += mesh.vertices[i];
      ++counts[static_cast<std::size_t>(it->second)];
      remap[i] = it->second;
    }
    TriangleMesh out;
    for (std::size_t g = 0; g < sums.size(); ++g) out.vertices.push_back(sums[g] / counts[g]);
    std::set<std::array<int, 3>> seen;
    for (const auto& f : mesh.faces) {
      const std::array<int, 3> g{remap[static_cast<std::size_t>(f[0])], remap[static_cast<std::size_t>(f[1])], remap[static_cast<std::size_t>(f[2])]};
      if (g[0] == g[1] || g[1] == g[2] || g[0] == g[2]) continue;
      std::array<int, 3> key = g;
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) out.faces.push_back(g);
    }
    if (out.faces.size() <= max_faces || out.faces.size() < 4) return out;
  }
}

}  // namespace opapack::geometry
