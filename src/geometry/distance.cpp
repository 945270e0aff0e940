#include "opapack/geometry/distance.hpp"

#include <algorithm>

#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/shape/convex.h>

namespace opapack::geometry {

struct ConvexShape::Impl {
  std::shared_ptr<fcl::Convexd> shape;
};

ConvexShape::ConvexShape(const ConvexHull& hull) : impl_(std::make_unique<Impl>()) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (const auto& v : hull.mesh.vertices) vertices->push_back(v);
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& facet : hull.facets) {
    faces->push_back(static_cast<int>(facet.polygon.size()));
    faces->insert(faces->end(), facet.polygon.begin(), facet.polygon.end());
  }
  impl_->shape = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.facets.size()), faces);
  impl_->shape->computeLocalAABB();
  bounds_ = hull.mesh.bounds();
  vertices_ = hull.mesh.vertices;
}

ConvexShape::~ConvexShape() = default;
ConvexShape::ConvexShape(ConvexShape&&) noexcept = default;
ConvexShape& ConvexShape::operator=(ConvexShape&&) noexcept = default;

double convex_distance(const ConvexShape& a, const Eigen::Isometry3d& pose_a, const ConvexShape& b,
                       const Eigen::Isometry3d& pose_b) {
  fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
  ta.linear() = pose_a.linear();
  ta.translation() = pose_a.translation();
  tb.linear() = pose_b.linear();
  tb.translation() = pose_b.translation();
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.enable_nearest_points = false;
  // FCL's GJK can stop early with a distance above the true one, and where it does depends on
  // the order of the pair (a glue bottle 6.2 mm from a tomato came out at 13.8 mm the other
  // way, with vertices 6.6 mm apart). Both orders, and the smaller, so distance(a, b) ==
  // distance(b, a) and the metric and hard safety agree whatever order they ask in.
  fcl::DistanceResultd ab, ba;
  fcl::distance(a.impl().shape.get(), ta, b.impl().shape.get(), tb, request, ab);
  if (ab.min_distance <= 0) return 0;
  fcl::distance(b.impl().shape.get(), tb, a.impl().shape.get(), ta, request, ba);
  return std::max(0.0, std::min(ab.min_distance, ba.min_distance));
}

}  // namespace opapack::geometry
