#include "opapack/geometry/sampling.hpp"

#include <algorithm>
#include <cmath>

namespace opapack::geometry {

std::vector<Eigen::Vector3d> sample_surface(const std::vector<const TriangleMesh*>& meshes, std::size_t count, Rng& rng) {
  struct Triangle {
    const Eigen::Vector3d *a, *b, *c;
  };
  std::vector<Triangle> triangles;
  std::vector<double> cumulative;
  double total = 0;
  for (const auto* mesh : meshes) {
    for (std::size_t f = 0; f < mesh->faces.size(); ++f) {
      const double area = 0.5 * face_cross(*mesh, f).norm();
      if (area <= 0) continue;
      const auto& face = mesh->faces[f];
      triangles.push_back({&mesh->vertices[static_cast<std::size_t>(face[0])], &mesh->vertices[static_cast<std::size_t>(face[1])],
                           &mesh->vertices[static_cast<std::size_t>(face[2])]});
      total += area;
      cumulative.push_back(total);
    }
  }
  std::vector<Eigen::Vector3d> points;
  if (triangles.empty()) return points;
  points.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double pick = rng.uniform01() * total;
    const auto index = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const Triangle& t = triangles[std::min(index, triangles.size() - 1)];
    double u = rng.uniform01(), v = rng.uniform01();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    points.push_back(*t.a + u * (*t.b - *t.a) + v * (*t.c - *t.a));
  }
  return points;
}

}  // namespace opapack::geometry
