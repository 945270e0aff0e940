#include "opapack/geometry/raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "opapack/core/error.hpp"

namespace opapack::geometry {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace
namespace {

constexpr double kBorder = 1e-9;

// Sutherland-Hodgman clip of a 3-D polygon against coordinate[axis] >= bound (sign +1) or
// <= bound (sign -1). Works on polygons with no projected area (vertical faces).
int clip(const std::array<Eigen::Vector3d, 8>& in, int count, int axis, double bound, double sign,
         std::array<Eigen::Vector3d, 8>& out) {
  int written = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d& a = in[static_cast<std::size_t>(k)];
    const Eigen::Vector3d& b = in[static_cast<std::size_t>((k + 1) % count)];
    const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da >= 0) out[static_cast<std::size_t>(written++)] = a;
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out[static_cast<std::size_t>(written++)] = a + t * (b - a);
    }
  }
  return written;
}

}  // namespace

int HeightMaps::footprint_cells() const {
  return static_cast<int>(std::count_if(bottom.begin(), bottom.end(), [](float b) { return b < kNoBottom; }));
}

bool HeightMaps::same_as(const HeightMaps& other, float tolerance_m) const {
  if (nx != other.nx || ny != other.ny || std::abs(height_m - other.height_m) > tolerance_m) return false;
  for (std::size_t k = 0; k < bottom.size(); ++k) {
    if (std::abs(bottom[k] - other.bottom[k]) > tolerance_m || std::abs(top[k] - other.top[k]) > tolerance_m) return false;
  }
  return true;
}

HeightMaps rasterize(const std::vector<const TriangleMesh*>& surfaces, double cell_m) {
  if (!(cell_m > 0)) throw_internal("rasterize: cell size must be positive");
  Aabb box;
  for (const auto* mesh : surfaces) box.extend(mesh->bounds());
  HeightMaps maps;
  maps.cell_m = cell_m;
  if (box.empty()) return maps;
  const Eigen::Vector3d extent = box.max;  // the box starts at the origin by contract
  maps.nx = std::max(1, static_cast<int>(std::ceil(extent.x() / cell_m - 1e-7)));
  maps.ny = std::max(1, static_cast<int>(std::ceil(extent.y() / cell_m - 1e-7)));
  maps.height_m = std::nextafter(static_cast<float>(extent.z()), std::numeric_limits<float>::infinity());
  maps.bottom.assign(static_cast<std::size_t>(maps.nx * maps.ny), kNoBottom);
  maps.top.assign(maps.bottom.size(), kNoTop);
  std::vector<double> lo(maps.bottom.size(), kInf), hi(maps.bottom.size(), -kInf);

  std::array<Eigen::Vector3d, 8> a{}, b{};
  for (const auto* mesh : surfaces) {
    for (const auto& face : mesh->faces) {
      const Eigen::Vector3d& p0 = mesh->vertices[static_cast<std::size_t>(face[0])];
      const Eigen::Vector3d& p1 = mesh->vertices[static_cast<std::size_t>(face[1])];
      const Eigen::Vector3d& p2 = mesh->vertices[static_cast<std::size_t>(face[2])];
      const Eigen::Vector3d fmin = p0.cwiseMin(p1).cwiseMin(p2), fmax = p0.cwiseMax(p1).cwiseMax(p2);
      const int i0 = std::clamp(static_cast<int>(std::floor((fmin.x() + kBorder) / cell_m)), 0, maps.nx - 1);
      const int i1 = std::clamp(static_cast<int>(std::floor((fmax.x() - kBorder) / cell_m)), 0, maps.nx - 1);
      const int j0 = std::clamp(static_cast<int>(std::floor((fmin.y() + kBorder) / cell_m)), 0, maps.ny - 1);
      const int j1 = std::clamp(static_cast<int>(std::floor((fmax.y() - kBorder) / cell_m)), 0, maps.ny - 1);
      for (int i = i0; i <= i1; ++i) {
        // The first and last cells take the whole border so nothing at the box edge is lost.
        const double x0 = i == 0 ? -kInf : i * cell_m + kBorder;
        const double x1 = i == maps.nx - 1 ? kInf : (i + 1) * cell_m - kBorder;
        for (int j = j0; j <= j1; ++j) {
          const double y0 = j == 0 ? -kInf : j * cell_m + kBorder;
          const double y1 = j == maps.ny - 1 ? kInf : (j + 1) * cell_m - kBorder;
          a[0] = p0, a[1] = p1, a[2] = p2;
          int n = clip(a, 3, 0, x0, 1, b);
          if (n) n = clip(b, n, 0, x1, -1, a);
          if (n) n = clip(a, n, 1, y0, 1, b);
          if (n) n = clip(b, n, 1, y1, -1, a);
          if (n == 0) continue;
          const std::size_t cell = maps.index(i, j);
          for (int k = 0; k < n; ++k) {
            lo[cell] = std::min(lo[cell], a[static_cast<std::size_t>(k)].z());
            hi[cell] = std::max(hi[cell], a[static_cast<std::size_t>(k)].z());
          }
        }
      }
    }
  }
  // Round outward to float, so the stored maps still cover the surface.
  for (std::size_t cell = 0; cell < lo.size(); ++cell) {
    if (lo[cell] > hi[cell]) continue;
    maps.bottom[cell] = std::nextafter(static_cast<float>(lo[cell]), -std::numeric_limits<float>::infinity());
    maps.top[cell] = std::nextafter(static_cast<float>(hi[cell]), std::numeric_limits<float>::infinity());
    maps.bottom[cell] = std::max(maps.bottom[cell], 0.0f);
    maps.top[cell] = std::min(maps.top[cell], maps.height_m);
  }
  return maps;
}

GridMaps rasterize_on_grid(const std::vector<const TriangleMesh*>& surfaces, double cell_m) {
  Aabb box;
  for (const auto* mesh : surfaces) box.extend(mesh->bounds());
  GridMaps out;
  if (box.empty()) return out;
  out.x = static_cast<int>(std::floor(box.min.x() / cell_m + 1e-9));
  out.y = static_cast<int>(std::floor(box.min.y() / cell_m + 1e-9));
  out.z = static_cast<float>(box.min.z());
  const Eigen::Isometry3d shift(Eigen::Translation3d(-out.x * cell_m, -out.y * cell_m, -box.min.z()));
  std::vector<TriangleMesh> moved;
  moved.reserve(surfaces.size());
  for (const auto* mesh : surfaces) moved.push_back(mesh->transformed(shift));
  std::vector<const TriangleMesh*> pointers;
  for (const auto& mesh : moved) pointers.push_back(&mesh);
  out.maps = rasterize(pointers, cell_m);
  return out;
}

}  // namespace opapack::geometry
