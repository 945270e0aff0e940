#pragma once
/// @file
/// Depth sensing for the robot cell: a pinhole depth camera, its images and the point clouds
/// they give, in the world frame.
///
/// Frames: the world frame has z up (metres). A camera frame is OpenCV's: x to the right of the
/// image, y down the image, z along the optical axis. `world_from_camera` maps camera-frame
/// points into the world. Pixel (u, v) is column u, row v; its centre is at (u + 0.5, v + 0.5)
/// in the image plane, where the principal point (cx, cy) is also given.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/geometry/mesh.hpp"

namespace opapack::cell {

/// A pinhole model. Focal lengths and the principal point are in pixels.
struct PinholeIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 600.0;
  double fy = 600.0;
  double cx = 320.0;
  double cy = 240.0;
  /// @throws Error(kUsage) naming the field when a size is not in 1..8192 or a value is not
  /// positive and finite.
  void validate() const;
};

/// A depth image: `depth_m[v * width + u]` is the z of the surface seen through pixel (u, v) in
/// the camera frame (metres), 0 where the camera has no return (nothing seen, a dropped pixel,
/// an occluded one). Shape: width x height, row-major.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)]; }
  /// Pixels with a return.
  std::size_t valid_pixels() const;
};

/// A rectangle of pixels, [u0, u1) x [v0, v1).
struct PixelRect {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
};

/// What makes a simulated image imperfect, as a real sensor's is.
struct DepthNoise {
  double sigma_m = 0.0005;   ///< Gaussian noise on each return's depth (m)
  double dropout = 0.01;     ///< probability that a pixel gives no return
  /// Pixels that give no return, standing in for the arm reflecting the projector.
  std::optional<PixelRect> occluded;
  /// @throws Error(kUsage) naming the field when sigma_m is negative or not finite, or dropout
  /// is outside [0, 1].
  void validate() const;
};

/// A mesh at a pose in the world, as the renderer sees it. The mesh is referenced, not copied:
/// it must outlive the PosedMesh. The pose is always given or the identity (Eigen's `{}` would
/// leave a pose uninitialised).
struct PosedMesh {
  explicit PosedMesh(const geometry::TriangleMesh& mesh_in, const Eigen::Isometry3d& world_from_mesh_in = Eigen::Isometry3d::Identity())
      : mesh(&mesh_in), world_from_mesh(world_from_mesh_in) {}
  const geometry::TriangleMesh* mesh;
  Eigen::Isometry3d world_from_mesh;
};

/// The exact depth image of `scene` seen by a camera at `world_from_camera`: a z-buffer over every
/// triangle (both sides), sampled at pixel centres, with depth interpolated perspective-correctly.
/// Surfaces closer than `near_m` are not seen. Deterministic.
/// @throws Error(kUsage) from intrinsics.validate(), or when near_m is not positive.
DepthImage render_depth(const std::vector<PosedMesh>& scene, const PinholeIntrinsics& intrinsics,
                        const Eigen::Isometry3d& world_from_camera, double near_m = 0.05);

/// `image` with `noise` applied, drawn from a generator seeded with `seed`.
DepthImage with_noise(const DepthImage& image, const DepthNoise& noise, std::uint64_t seed);

/// The points of `image` in the world frame (metres), one per pixel with a return, row by row.
/// @throws Error(kUsage) when the image's shape is not the intrinsics'.
std::vector<Eigen::Vector3d> world_points(const DepthImage& image, const PinholeIntrinsics& intrinsics,
                                          const Eigen::Isometry3d& world_from_camera);

/// Where the world point `world` (in front of the camera) appears in the image: (u, v) in pixels,
/// the image plane's coordinates (a pixel's centre is at its index + 0.5).
Eigen::Vector2d pixel_of(const Eigen::Vector3d& world, const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& world_from_camera);

/// A camera `height_m` above the world point `target`, looking straight down, with the image's
/// rows along world -y (so the image shows the scene as a plan view with x to the right).
Eigen::Isometry3d top_down_camera(const Eigen::Vector3d& target, double height_m);

/// The sensing interface of the cell: a real camera or the simulated one. capture() returns
/// what the sensor sees now.
class DepthCamera {
 public:
  virtual ~DepthCamera() = default;
  virtual const PinholeIntrinsics& intrinsics() const = 0;
  virtual const Eigen::Isometry3d& world_from_camera() const = 0;
  virtual DepthImage capture() = 0;
};

}  // namespace opapack::cell
