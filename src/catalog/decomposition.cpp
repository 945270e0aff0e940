#include "opapack/catalog/decomposition.hpp"

#include <hacdHACD.h>

#include <algorithm>
#include <mutex>

#include "opapack/core/error.hpp"

namespace opapack::catalog {

namespace {
constexpr double kScale = 1000.0;
}  // namespace

DecompositionResult decompose(const geometry::TriangleMesh& full_mesh, const std::string& source, int max_parts) {
  DecompositionResult result;
  // HACD's cost grows faster than the triangle count: a scan is simplified to the budget first.
  const geometry::TriangleMesh mesh = geometry::simplified(full_mesh, kDecompositionFaceBudget);
  if (mesh.faces.size() < full_mesh.faces.size()) {
    result.notes.push_back("decomposed a copy simplified from " + std::to_string(full_mesh.faces.size()) + " to " +
                           std::to_string(mesh.faces.size()) + " faces");
  }
  std::vector<HACD::Vec3<HACD::Real>> points;
  std::vector<HACD::Vec3<long>> triangles;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces) triangles.emplace_back(f[0], f[1], f[2]);
  // HACD merges clusters until the concavity limit; if that leaves more than max_parts,
  // a second pass merges down to exactly max_parts.
  auto run = [&](std::size_t min_clusters, double concavity) {
    HACD::HACD hacd;
    hacd.SetPoints(points.data());
    hacd.SetNPoints(points.size());
    hacd.SetTriangles(triangles.data());
    hacd.SetNTriangles(triangles.size());
    hacd.SetScaleFactor(kScale);
    hacd.SetCompacityWeight(0.1);
    hacd.SetVolumeWeight(0.0);
    hacd.SetNClusters(min_clusters);
    hacd.SetNVerticesPerCH(64);
    hacd.SetConcavity(concavity);
    // Face sample points let HACD see concavity on coarse meshes, whose vertices alone miss it.
    hacd.SetAddExtraDistPoints(true);
    hacd.SetAddNeighboursDistPoints(false);
    hacd.SetAddFacesPoints(true);
    std::vector<geometry::TriangleMesh> parts;
    bool computed = false;
    {
      // HACD keeps a process-wide cancel flag that Compute() writes: one decomposition at a time.
      static std::mutex hacd_mutex;
      const std::lock_guard<std::mutex> lock(hacd_mutex);
      computed = hacd.Compute();
    }
    if (!computed) return parts;
    for (std::size_t c = 0; c < hacd.GetNClusters(); ++c) {
      std::vector<HACD::Vec3<HACD::Real>> ch_points(hacd.GetNPointsCH(c));
      std::vector<HACD::Vec3<long>> ch_triangles(hacd.GetNTrianglesCH(c));
      if (!hacd.GetCH(c, ch_points.data(), ch_triangles.data())) continue;
      std::vector<Eigen::Vector3d> cloud;
      for (const auto& p : ch_points) cloud.emplace_back(p.X(), p.Y(), p.Z());
      try {
        parts.push_back(geometry::convex_hull(cloud, source).mesh);
      } catch (const Error&) {
        // A flat cluster carries no volume; the other parts still cover the object.
      }
    }
    return parts;
  };
  const auto limit = static_cast<std::size_t>(max_parts);
  // HACD normalises the mesh to kScale units; the concavity limit is 2% of the object's size.
  result.parts = run(1, 0.02 * kScale);
  if (result.parts.size() > limit) result.parts = run(limit, 1e30);
  if (!result.parts.empty() && result.parts.size() <= limit) {
    result.method = Decomposition::kHacd;
    return result;
  }
  result.notes.push_back("HACD produced no usable parts; using the single convex hull");
  result.parts.clear();
  result.parts.push_back(geometry::convex_hull(full_mesh.vertices, source).mesh);
  result.method = Decomposition::kSingleHull;
  return result;
}

}  // namespace opapack::catalog
