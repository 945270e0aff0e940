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
  fcl::DistanceResultd result;
  fcl::distance(a.impl().shape.get(), ta, b.impl().shape.get(), tb, request, result);
  return std::max(0.0, result.min_distance);
}

}  // namespace opapack::geometry
