#pragma once
/// @file
/// Mesh validation. Fatal problems throw with a one-line message naming the source and what is
/// wrong; problems that real scans often have (open boundaries, non-manifold edges, degenerate
/// slivers) are reported as warnings and leave the mesh usable through a robust fallback.

#include <string>
#include <vector>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

/// Size limits a mesh must respect: anything outside is taken as a unit or export mistake.
struct SizeLimits {
  double min_extent_m = 0.001;  ///< the largest bounding-box side must be at least 1 mm
  double max_extent_m = 2.0;    ///< and at most 2 m (a packing object, not a room scan)
};

struct MeshReport {
  std::size_t open_edges = 0;          ///< edges used by exactly one face
  std::size_t nonmanifold_edges = 0;   ///< edges used by more than two faces
  std::size_t inconsistent_edges = 0;  ///< edges whose two faces traverse them the same way
  std::size_t degenerate_faces = 0;    ///< faces with (near) zero area
  std::size_t self_intersections = 0;  ///< pairs of triangles that cross each other
  double signed_volume_m3 = 0;         ///< divergence-theorem volume; negative means inverted
  /// Closed, 2-manifold and consistently oriented with positive volume: volume and centre of
  /// mass can be trusted from the surface itself.
  bool watertight() const {
    return open_edges == 0 && nonmanifold_edges == 0 && inconsistent_edges == 0 && self_intersections == 0 &&
           signed_volume_m3 > 0;
  }
  std::vector<std::string> warnings;   ///< one line each, naming the source
};

/// @throws Error(kInput) "<source>: vertex <i> has a non-finite coordinate (<x>, <y>, <z>)".
/// Loaders may renumber vertices, so the coordinates are what locates it in the file.
void check_finite(const TriangleMesh& mesh, const std::string& source);

/// Validates a mesh read from `source`, including a search for crossing triangles.
/// @throws Error(kInput) when it has no faces, a face index out of range, a NaN or infinite
/// vertex, only degenerate faces, or a size outside `limits` (the message gives the extent).
MeshReport validate_mesh(const TriangleMesh& mesh, const std::string& source, const SizeLimits& limits = {});

}  // namespace opapack::geometry
