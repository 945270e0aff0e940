#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "opapack/cell/camera.hpp"
#include "opapack/cell/pose_estimation.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "test_support.hpp"

namespace opapack::cell {
namespace {

Eigen::Isometry3d at(const Eigen::Vector3d& translation, double yaw_rad = 0, double tilt_rad = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX())).toRotationMatrix();
  t.translation() = translation;
  return t;
}

TEST(DepthCamera, ABoxSeenFromAboveHasItsTopAtTheAnalyticDepth) {
  // A 10 x 6 x 4 cm box on the floor, centred under a camera 1 m above the floor.
  const geometry::TriangleMesh box = test::box_mesh({0.10, 0.06, 0.04}, {-0.05, -0.03, 0.0});
  const PinholeIntrinsics k;
  const Eigen::Isometry3d camera = top_down_camera(Eigen::Vector3d::Zero(), 1.0);
  const DepthImage image = render_depth({PosedMesh(box)}, k, camera);
  ASSERT_EQ(image.width, k.width);
  ASSERT_EQ(image.depth_m.size(), static_cast<std::size_t>(k.width * k.height));
  EXPECT_FLOAT_EQ(image.at(320, 240), 0.96f);
  EXPECT_EQ(image.at(0, 0), 0.0f);  // no floor in the scene: no return
  // The top face spans 10 cm x 6 cm at 0.96 m: fx * 0.10 / 0.96 = 62.5 by 37.5 pixels.
  const std::size_t seen = image.valid_pixels();
  EXPECT_NEAR(static_cast<double>(seen), 62.5 * 37.5, 2 * (62.5 + 37.5));
  // Back-projected, every point lies on the box's top face.
  for (const Eigen::Vector3d& p : world_points(image, k, camera)) {
    EXPECT_NEAR(p.z(), 0.04, 1e-5);
    EXPECT_LE(std::abs(p.x()), 0.05 + 1e-3);
    EXPECT_LE(std::abs(p.y()), 0.03 + 1e-3);
  }
  // Image rows run along world -y: a box moved to +y appears higher up the image.
  const DepthImage moved = render_depth({PosedMesh(box, at({0, 0.2, 0}))}, k, camera);
  EXPECT_GT(moved.at(320, 240 - static_cast<int>(600 * 0.2 / 0.96)), 0.0f);
  EXPECT_EQ(moved.at(320, 240), 0.0f);
}

TEST(DepthCamera, PixelOfProjectsAWorldPointThroughThePinhole) {
  const PinholeIntrinsics k;
  const Eigen::Isometry3d camera = top_down_camera(Eigen::Vector3d::Zero(), 1.0);
  EXPECT_TRUE(pixel_of({0, 0, 0}, k, camera).isApprox(Eigen::Vector2d(320, 240)));
  // 10 cm along world x at 1 m: 60 pixels right; along world y: up the image.
  EXPECT_TRUE(pixel_of({0.1, 0, 0}, k, camera).isApprox(Eigen::Vector2d(380, 240)));
  EXPECT_TRUE(pixel_of({0, 0.1, 0.5}, k, camera).isApprox(Eigen::Vector2d(320, 120)));
}

TEST(DepthCamera, TheNearerSurfaceWins) {
  const geometry::TriangleMesh low = test::box_mesh({0.2, 0.2, 0.02}, {-0.1, -0.1, 0.0});
  const geometry::TriangleMesh high = test::box_mesh({0.04, 0.04, 0.04}, {-0.02, -0.02, 0.02});
  const PinholeIntrinsics k;
  const Eigen::Isometry3d camera = top_down_camera(Eigen::Vector3d::Zero(), 1.0);
  for (const auto& scene : {std::vector<PosedMesh>{PosedMesh(low), PosedMesh(high)}, std::vector<PosedMesh>{PosedMesh(high), PosedMesh(low)}}) {
    const DepthImage image = render_depth(scene, k, camera);
    EXPECT_FLOAT_EQ(image.at(320, 240), 0.94f);
    EXPECT_FLOAT_EQ(image.at(320 + 50, 240), 0.98f);
  }
}

TEST(DepthCamera, NoiseIsSeededDropsPixelsAndBlanksTheOccludedRegion) {
  const geometry::TriangleMesh floor = test::box_mesh({2.0, 2.0, 0.01}, {-1.0, -1.0, -0.01});
  const PinholeIntrinsics k;
  const DepthImage clean = render_depth({PosedMesh(floor)}, k, top_down_camera(Eigen::Vector3d::Zero(), 1.0));
  ASSERT_EQ(clean.valid_pixels(), clean.depth_m.size());
  DepthNoise noise;
  noise.sigma_m = 0.001;
  noise.dropout = 0.05;
  noise.occluded = PixelRect{0, 0, 100, 100};
  const DepthImage a = with_noise(clean, noise, 7), b = with_noise(clean, noise, 7), c = with_noise(clean, noise, 8);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_NE(a.depth_m, c.depth_m);
  const double total = static_cast<double>(clean.depth_m.size());
  const double expected_valid = (total - 100 * 100) * 0.95;
  EXPECT_NEAR(static_cast<double>(a.valid_pixels()), expected_valid, 0.01 * total);
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 100; ++u) ASSERT_EQ(a.at(u, v), 0.0f);
  }
  double sum = 0, sum_sq = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.depth_m.size(); ++i) {
    if (a.depth_m[i] <= 0) continue;
    const double e = a.depth_m[i] - clean.depth_m[i];
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  EXPECT_NEAR(sum / static_cast<double>(n), 0.0, 1e-4);
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(n)), 0.001, 1e-4);
  noise.dropout = 1.5;
  EXPECT_THROW(with_noise(clean, noise, 1), Error);
}

TEST(DepthCamera, BadIntrinsicsAndShapesAreUsageErrors) {
  PinholeIntrinsics k;
  k.fx = 0;
  EXPECT_THROW(render_depth({}, k, Eigen::Isometry3d::Identity()), Error);
  const PinholeIntrinsics good;
  DepthImage wrong{10, 10, std::vector<float>(100, 1.0f)};
  EXPECT_THROW(world_points(wrong, good, Eigen::Isometry3d::Identity()), Error);
}

// The paper's pose estimation on a real scan, without noise: the scan is what a top-down camera
// sees of the YCB power drill lying at a known pose.
TEST(PoseEstimation, RecoversAKnownPoseOfAYcbScan) {
  const auto ycb = test::ycb_dir();
  if (ycb.empty()) GTEST_SKIP() << "YCB meshes not found";
  for (const char* name : {"035_power_drill", "006_mustard_bottle", "021_bleach_cleanser"}) {
    const geometry::TriangleMesh mesh = geometry::load_mesh(ycb / name / "mesh.obj");
    // Lying on its side, turned about the vertical, 60 cm below the camera.
    const Eigen::Isometry3d truth = at({0.03, -0.02, 0.05}, 0.7, std::numbers::pi / 2);
    const PinholeIntrinsics k;
    const Eigen::Isometry3d camera = top_down_camera(Eigen::Vector3d::Zero(), 0.6);
    const DepthImage image = render_depth({PosedMesh(mesh, truth)}, k, camera);
    const auto scan = world_points(image, k, camera);
    ASSERT_GT(scan.size(), 1000u) << name;
    const PoseEstimate estimate = estimate_pose(scan, {&mesh});
    ASSERT_TRUE(estimate.found) << name;
    const double translation_mm = 1000 * (estimate.world_from_model.translation() - truth.translation()).norm();
    const double rotation_deg = rotation_error_deg(estimate.world_from_model.linear(), truth.linear());
    EXPECT_LE(translation_mm, 2.0) << name;
    EXPECT_LE(rotation_deg, 2.0) << name;
    EXPECT_GT(estimate.fitness, 0.9) << name;
    // The same inputs and seed give the same estimate.
    const PoseEstimate again = estimate_pose(scan, {&mesh});
    EXPECT_TRUE(again.world_from_model.isApprox(estimate.world_from_model, 0.0)) << name;
  }
}

TEST(PoseEstimation, RotationErrorIsSymmetryAware) {
  const Eigen::Matrix3d truth = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d half_turn = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(rotation_error_deg(truth * half_turn, truth), 180.0, 1e-6);
  EXPECT_NEAR(rotation_error_deg(truth * half_turn, truth, {half_turn}), 0.0, 1e-6);
  const Eigen::Matrix3d ten = Eigen::AngleAxisd(10 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(rotation_error_deg(truth * ten, truth), 10.0, 1e-6);
}

}  // namespace
}  // namespace opapack::cell
