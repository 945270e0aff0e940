#pragma once
/// @file
/// Convex decomposition of imported meshes without parts.

#include <vector>

#include "opapack/catalog/object.hpp"

namespace opapack::catalog {

struct DecompositionResult {
  std::vector<geometry::TriangleMesh> parts;  ///< each a convex hull, mesh frame
  Decomposition method = Decomposition::kSingleHull;
  std::string note;  ///< why the fallback was used, when it was
};

/// Decomposes a mesh with Bullet's HACD (at most `max_parts` parts, each replaced by its convex
/// hull). Falls back to the mesh's single hull when HACD fails or yields nothing usable.
DecompositionResult decompose(const geometry::TriangleMesh& mesh, const std::string& source, int max_parts = 16);

}  // namespace opapack::catalog
