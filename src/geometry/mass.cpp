#include "opapack/geometry/mass.hpp"

#include <algorithm>
#include <cmath>

namespace opapack::geometry {

const char* to_string(MassMethod method) {
  switch (method) {
    case MassMethod::kSurface: return "surface";
    case MassMethod::kVoxelisedParts: return "voxelised_parts";
  }
  return "unknown";
}

MassProperties surface_mass_properties(const TriangleMesh& mesh) {
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  // Signed tetrahedra against a reference point near the mesh keep the sums well conditioned.
  const Eigen::Vector3d origin = mesh.vertices.empty() ? Eigen::Vector3d::Zero() : mesh.vertices.front();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(f[0])] - origin;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(f[1])] - origin;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(f[2])] - origin;
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  MassProperties out;
  out.volume_m3 = volume;
  out.center_of_mass_m = volume != 0 ? Eigen::Vector3d(origin + moment / volume) : origin;
  out.method = MassMethod::kSurface;
  return out;
}

MassProperties voxelised_mass_properties(const std::vector<TriangleMesh>& convex_parts, int voxels_along_longest) {
  // Each convex part as half-spaces n.x <= d, one per face.
  struct HalfSpace {
    Eigen::Vector3d normal;
    double offset;
  };
  std::vector<std::vector<HalfSpace>> parts;
  std::vector<Aabb> boxes;
  Aabb all;
  for (const auto& part : convex_parts) {
    std::vector<HalfSpace> planes;
    for (std::size_t f = 0; f < part.faces.size(); ++f) {
      const Eigen::Vector3d cross = face_cross(part, f);
      const double norm = cross.norm();
      if (norm <= 0) continue;
      const Eigen::Vector3d n = cross / norm;
      planes.push_back({n, n.dot(part.vertices[static_cast<std::size_t>(part.faces[f][0])])});
    }
    parts.push_back(std::move(planes));
    boxes.push_back(part.bounds());
    all.extend(boxes.back());
  }
  MassProperties out;
  out.method = MassMethod::kVoxelisedParts;
  if (all.empty()) return out;
  const double voxel = all.extents().maxCoeff() / std::max(voxels_along_longest, 1);
  if (voxel <= 0) return out;
  const Eigen::Vector3i counts = (all.extents() / voxel).array().ceil().cast<int>().cwiseMax(1);
  long inside = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < counts.x(); ++i) {
    for (int j = 0; j < counts.y(); ++j) {
      for (int k = 0; k < counts.z(); ++k) {
        const Eigen::Vector3d p = all.min + voxel * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        for (std::size_t q = 0; q < parts.size(); ++q) {
          if ((p.array() < boxes[q].min.array()).any() || (p.array() > boxes[q].max.array()).any()) continue;
          const bool in = std::all_of(parts[q].begin(), parts[q].end(),
                                      [&](const HalfSpace& h) { return h.normal.dot(p) <= h.offset; });
          if (in) {
            ++inside;
            sum += p;
            break;
          }
        }
      }
    }
  }
  out.volume_m3 = static_cast<double>(inside) * voxel * voxel * voxel;
  out.center_of_mass_m = inside > 0 ? Eigen::Vector3d(sum / static_cast<double>(inside)) : all.min + 0.5 * all.extents();
  return out;
}

}  // namespace opapack::geometry
