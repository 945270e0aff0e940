#pragma once
/// @file
/// Convex decomposition of imported meshes without parts.

#include <cstddef>
#include <string>
#include <vector>

#include "opapack/catalog/object.hpp"

namespace opapack::catalog {

struct DecompositionResult {
  std::vector<geometry::TriangleMesh> parts;  ///< each a convex hull, mesh frame
  Decomposition method = Decomposition::kSingleHull;
  std::vector<std::string> notes;  ///< what was done besides plain HACD (simplification, the fallback), one line each
};

/// The most faces HACD is given: a mesh with more is decomposed as a simplified copy
/// (geometry::simplified, within a few millimetres of it for a packed object). HACD's time grows
/// faster than its input; 1,500 faces take a few seconds on one core.
inline constexpr std::size_t kDecompositionFaceBudget = 1500;

/// Decomposes a mesh with Bullet's HACD (at most `max_parts` parts, each replaced by its convex
/// hull), on a copy simplified to kDecompositionFaceBudget faces when it has more. Falls back to
/// the mesh's single hull when HACD fails or yields nothing usable. Thread-safe: HACD itself runs
/// one mesh at a time (its cancel flag is a process-wide global).
DecompositionResult decompose(const geometry::TriangleMesh& mesh, const std::string& source, int max_parts = 16);

}  // namespace opapack::catalog
