#pragma once
/// @file
/// 3-D convex hulls (qhull), with coplanar faces merged into polygonal facets.

#include <vector>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

struct HullFacet {
  Eigen::Vector3d normal;     ///< unit, pointing out of the hull
  double offset = 0;          ///< plane: normal . x = offset
  std::vector<int> polygon;   ///< hull vertex indices, counter-clockwise seen from outside
};

struct ConvexHull {
  TriangleMesh mesh;               ///< the hull surface, triangulated, outward oriented
  std::vector<HullFacet> facets;   ///< polygonal facets over mesh.vertices
  double volume_m3() const;
};

/// The convex hull of a point set.
/// @throws Error(kInput) "<source>: ..." when the points are fewer than 4 or span no volume
/// (flat or collinear), naming the source.
ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points, const std::string& source);

}  // namespace opapack::geometry
