#pragma once
/// @file
/// Candidate orientations of an object: its planar-stable poses, each turned by 8 yaws of 45
/// degrees, with conservative heightmaps, and orientations whose maps are identical merged.

#include <vector>

#include "opapack/geometry/raster.hpp"
#include "opapack/geometry/stable_poses.hpp"

namespace opapack::geometry {

inline constexpr int kYawsPerPose = 8;

struct Orientation {
  /// Object frame -> oriented frame: p' = rotation * p + translation puts the object resting
  /// on z = 0 with its bounding box starting at (0, 0, 0).
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  int pose = 0;             ///< index of the stable pose (0 = most probable)
  int yaw = 0;              ///< yaw step, 0..7, times 45 degrees
  double probability = 0;   ///< the stable pose's quasi-static probability
  HeightMaps maps;
  Eigen::Isometry3d transform() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotation;
    t.translation() = translation;
    return t;
  }
};

/// For each stable pose (most probable first) and yaw, rasterises `solid` (the surfaces that
/// bound the object: its closed mesh, or its convex parts) at `cell_m`, dropping any
/// orientation whose maps equal an earlier one's within 1e-6 m. A pose all of whose yaws are
/// such duplicates (a box's opposite face) is skipped; at most `max_poses` poses contribute.
std::vector<Orientation> build_orientations(const std::vector<StablePose>& poses,
                                            const std::vector<const TriangleMesh*>& solid, double cell_m,
                                            int max_poses = 4);

}  // namespace opapack::geometry
