#pragma once
/// @file
/// Planar-stable resting poses: the hull facets an object can rest on with its centre of mass
/// projecting strictly inside the facet, ranked by quasi-static probability.

#include <vector>

#include "opapack/geometry/hull.hpp"

namespace opapack::geometry {

struct StablePose {
  /// Rotation from the object frame to a resting frame: the facet's outward normal maps to -z,
  /// and the footprint's minimum-area bounding rectangle is aligned with x and y.
  Eigen::Matrix3d rotation;
  /// Quasi-static probability: the solid angle of the facet seen from the centre of mass over
  /// 4 pi (the share of random drops from a quasi-static start that land on it). In (0, 1].
  double probability = 0;
  int facet = -1;  ///< index into ConvexHull::facets
};

/// At most `max_poses` stable poses, most probable first. A facet counts as stable when the
/// projected centre of mass lies inside it by more than `margin_fraction` of the hull's
/// largest extent (the "strictly inside" of the definition, robust to rounding). Stable
/// facets whose normals chain within `merge_angle_rad` (default 25 degrees) are one pose: the
/// strips of a faceted cylinder's side are one "lying" pose, not 24.
/// Returns an empty list only for a centre of mass outside the hull.
std::vector<StablePose> stable_poses(const ConvexHull& hull, const Eigen::Vector3d& center_of_mass,
                                     int max_poses = 4, double margin_fraction = 1e-3,
                                     double merge_angle_rad = 25.0 * 3.14159265358979323846 / 180.0);

/// Angle (radians) that turns the minimum-area bounding rectangle of 2-D points to the axes.
double min_area_rectangle_angle(const std::vector<Eigen::Vector2d>& points);

}  // namespace opapack::geometry
