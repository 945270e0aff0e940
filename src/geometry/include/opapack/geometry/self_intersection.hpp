#pragma once
/// @file
/// Self-intersection detection for triangle meshes (scan artefacts: crossing triangles).

#include <cstddef>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

/// Number of pairs of triangles that share no vertex and cross each other (an edge of one passes
/// through the other). Triangles are bucketed on a uniform grid, so the cost is near linear in
/// the face count for well-spread meshes. Coplanar overlaps are not counted.
std::size_t count_self_intersections(const TriangleMesh& mesh);

}  // namespace opapack::geometry
