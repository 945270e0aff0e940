#pragma once
/// @file
/// Volume and centre of mass of solids, in metres and the mesh's frame, for uniform density.

#include <vector>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

enum class MassMethod {
  kSurface,        ///< exact, from a closed consistently oriented surface (divergence theorem)
  kVoxelisedParts, ///< robust fallback: a voxelised solid of the union of the convex parts
};
const char* to_string(MassMethod method);

struct MassProperties {
  double volume_m3 = 0;
  Eigen::Vector3d center_of_mass_m = Eigen::Vector3d::Zero();
  MassMethod method = MassMethod::kSurface;
};

/// Exact properties of a closed, outward-oriented surface. The result is meaningless for open
/// meshes; callers check MeshReport::watertight() first.
MassProperties surface_mass_properties(const TriangleMesh& mesh);

/// Voxelises the union of convex solids (each given by its convex hull mesh) on a grid of
/// `voxels_along_longest` cells along the union's longest side, counting voxel centres inside
/// any part. Overlaps count once. Deterministic.
MassProperties voxelised_mass_properties(const std::vector<TriangleMesh>& convex_parts, int voxels_along_longest = 64);

}  // namespace opapack::geometry
