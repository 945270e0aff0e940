#include "opapack/cell/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"

namespace opapack::cell {

void PinholeIntrinsics::validate() const {
  for (const auto& [name, size] : {std::pair{"width", width}, std::pair{"height", height}}) {
    if (size < 1 || size > 8192) throw_usage(fmt::format("camera {} {} px is outside 1..8192", name, size));
  }
  for (const auto& [name, value] : {std::pair{"fx", fx}, std::pair{"fy", fy}, std::pair{"cx", cx}, std::pair{"cy", cy}}) {
    if (!std::isfinite(value) || value <= 0) throw_usage(fmt::format("camera {} {} px must be positive", name, value));
  }
}

void DepthNoise::validate() const {
  if (!std::isfinite(sigma_m) || sigma_m < 0) throw_usage(fmt::format("depth noise sigma {} m must be at least 0", sigma_m));
  if (!(dropout >= 0 && dropout <= 1)) throw_usage(fmt::format("depth dropout {} is outside [0, 1]", dropout));
}

std::size_t DepthImage::valid_pixels() const {
  return static_cast<std::size_t>(std::count_if(depth_m.begin(), depth_m.end(), [](float z) { return z > 0; }));
}

namespace {

// Rasterises one triangle given in the camera frame into the z-buffer. Pixel centres inside the
// projected triangle (either winding) take the perspective-correct depth: 1/z is linear in the
// image plane. Triangles that reach behind the near plane are skipped whole, which for a camera
// above a table never happens.
void rasterise(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const PinholeIntrinsics& k,
               double near_m, std::vector<float>& zbuffer) {
  if (a.z() < near_m || b.z() < near_m || c.z() < near_m) return;
  const auto project = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy); };
  const Eigen::Vector2d pa = project(a), pb = project(b), pc = project(c);
  const double area = (pb - pa).x() * (pc - pa).y() - (pb - pa).y() * (pc - pa).x();
  if (std::abs(area) < 1e-12) return;
  const int u_min = std::max(0, static_cast<int>(std::floor(std::min({pa.x(), pb.x(), pc.x()}) - 0.5)));
  const int u_max = std::min(k.width - 1, static_cast<int>(std::ceil(std::max({pa.x(), pb.x(), pc.x()}) - 0.5)));
  const int v_min = std::max(0, static_cast<int>(std::floor(std::min({pa.y(), pb.y(), pc.y()}) - 0.5)));
  const int v_max = std::min(k.height - 1, static_cast<int>(std::ceil(std::max({pa.y(), pb.y(), pc.y()}) - 0.5)));
  const double inv_za = 1.0 / a.z(), inv_zb = 1.0 / b.z(), inv_zc = 1.0 / c.z();
  for (int v = v_min; v <= v_max; ++v) {
    for (int u = u_min; u <= u_max; ++u) {
      const Eigen::Vector2d p(u + 0.5, v + 0.5);
      // Barycentric weights of p, signed by the triangle's winding so that inside means all >= 0.
      const double wa = ((pb - p).x() * (pc - p).y() - (pb - p).y() * (pc - p).x()) / area;
      const double wb = ((pc - p).x() * (pa - p).y() - (pc - p).y() * (pa - p).x()) / area;
      const double wc = 1.0 - wa - wb;
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const auto z = static_cast<float>(1.0 / (wa * inv_za + wb * inv_zb + wc * inv_zc));
      float& depth = zbuffer[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(u)];
      if (depth == 0 || z < depth) depth = z;
    }
  }
}

}  // namespace

DepthImage render_depth(const std::vector<PosedMesh>& scene, const PinholeIntrinsics& intrinsics,
                        const Eigen::Isometry3d& world_from_camera, double near_m) {
  intrinsics.validate();
  if (!std::isfinite(near_m) || near_m <= 0) throw_usage(fmt::format("near plane {} m must be positive", near_m));
  DepthImage image{intrinsics.width, intrinsics.height,
                   std::vector<float>(static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height), 0.0f)};
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  std::vector<Eigen::Vector3d> in_camera;
  for (const PosedMesh& posed : scene) {
    const Eigen::Isometry3d camera_from_mesh = camera_from_world * posed.world_from_mesh;
    in_camera.resize(posed.mesh->vertices.size());
    for (std::size_t i = 0; i < in_camera.size(); ++i) in_camera[i] = camera_from_mesh * posed.mesh->vertices[i];
    for (const auto& f : posed.mesh->faces) {
      rasterise(in_camera[static_cast<std::size_t>(f[0])], in_camera[static_cast<std::size_t>(f[1])], in_camera[static_cast<std::size_t>(f[2])],
                intrinsics, near_m, image.depth_m);
    }
  }
  return image;
}

DepthImage with_noise(const DepthImage& image, const DepthNoise& noise, std::uint64_t seed) {
  noise.validate();
  DepthImage out = image;
  Rng rng(seed);
  for (int v = 0; v < out.height; ++v) {
    for (int u = 0; u < out.width; ++u) {
      float& z = out.depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(u)];
      // Every pixel draws the same numbers whether or not it has a return, so that the noise of
      // one pixel does not depend on what the others see.
      const double gaussian = rng.normal(0.0, noise.sigma_m);
      const bool dropped = rng.uniform01() < noise.dropout;
      const bool occluded = noise.occluded && u >= noise.occluded->u0 && u < noise.occluded->u1 && v >= noise.occluded->v0 &&
                            v < noise.occluded->v1;
      if (z <= 0) continue;
      z = dropped || occluded ? 0.0f : std::max(1e-4f, z + static_cast<float>(gaussian));
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> world_points(const DepthImage& image, const PinholeIntrinsics& intrinsics,
                                          const Eigen::Isometry3d& world_from_camera) {
  if (image.width != intrinsics.width || image.height != intrinsics.height ||
      image.depth_m.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw_usage(fmt::format("depth image {} x {} does not match the camera's {} x {}", image.width, image.height, intrinsics.width,
                            intrinsics.height));
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(image.valid_pixels());
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double z = image.at(u, v);
      if (z <= 0) continue;
      const Eigen::Vector3d in_camera((u + 0.5 - intrinsics.cx) * z / intrinsics.fx, (v + 0.5 - intrinsics.cy) * z / intrinsics.fy, z);
      points.push_back(world_from_camera * in_camera);
    }
  }
  return points;
}

Eigen::Vector2d pixel_of(const Eigen::Vector3d& world, const PinholeIntrinsics& k, const Eigen::Isometry3d& world_from_camera) {
  const Eigen::Vector3d p = world_from_camera.inverse() * world;
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

Eigen::Isometry3d top_down_camera(const Eigen::Vector3d& target, double height_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Camera x along world x, camera y (down the image) along world -y, optical axis along world -z.
  t.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  t.translation() = target + Eigen::Vector3d(0, 0, height_m);
  return t;
}

}  // namespace opapack::cell
