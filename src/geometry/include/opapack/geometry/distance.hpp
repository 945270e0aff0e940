#pragma once
/// @file
/// Distances between convex solids (FCL's GJK, as MoveIt uses), for the close-pair metric.

#include <memory>

#include "opapack/geometry/hull.hpp"

namespace opapack::geometry {

/// A convex solid prepared once for repeated distance queries. Immutable, shareable across threads.
class ConvexShape {
 public:
  /// @param hull a convex hull (vertices in metres, the shape's own frame).
  explicit ConvexShape(const ConvexHull& hull);
  ~ConvexShape();
  ConvexShape(ConvexShape&&) noexcept;
  ConvexShape& operator=(ConvexShape&&) noexcept;

  const Aabb& bounds() const { return bounds_; }
  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_; }

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
  Aabb bounds_;
  std::vector<Eigen::Vector3d> vertices_;
};

/// Separation between two convex solids at the given poses (shape frame -> world), metres;
/// 0 when they touch or overlap. Symmetric: the smaller of FCL's GJK in both orders.
double convex_distance(const ConvexShape& a, const Eigen::Isometry3d& pose_a, const ConvexShape& b,
                       const Eigen::Isometry3d& pose_b);

}  // namespace opapack::geometry
