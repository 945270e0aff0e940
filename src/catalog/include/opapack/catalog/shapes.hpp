#pragma once
/// @file
/// Parametric convex pieces for building objects as unions of convex solids. Every piece is the
/// convex hull of its sample points, so it is convex and closed by construction. Sizes in metres.

#include <vector>

#include "opapack/geometry/mesh.hpp"

namespace opapack::catalog::shapes {

using geometry::TriangleMesh;

/// Box with its minimum corner at `origin`.
TriangleMesh box(double sx, double sy, double sz, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());
/// Frustum along z from z0 to z0 + height, radii r_bottom and r_top, centred on (cx, cy).
TriangleMesh frustum(double r_bottom, double r_top, double height, double z0 = 0, int segments = 24,
                     double cx = 0, double cy = 0);
/// Cylinder along z: frustum with equal radii.
TriangleMesh cylinder(double radius, double height, double z0 = 0, int segments = 24);
/// Ellipsoid centred at `centre` with semi-axes (rx, ry, rz).
TriangleMesh ellipsoid(double rx, double ry, double rz, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(),
                       int rings = 8, int segments = 16);
/// A lathe solid from a profile of (radius, z) pairs with increasing z: one frustum per profile
/// segment of positive height, so the pieces stack without overlapping; equal z values make a
/// step in radius.
std::vector<TriangleMesh> lathe(const std::vector<std::pair<double, double>>& profile, int segments = 24);

}  // namespace opapack::catalog::shapes
