#include "opapack/packing/offsets.hpp"

#include <algorithm>

namespace opapack::packing {

CellRect offset_range(int nx, int ny, const geometry::HeightMaps& maps) {
  return {0, 0, std::max(0, nx - maps.nx + 1), std::max(0, ny - maps.ny + 1)};
}

CellRect affected_offsets(int nx, int ny, const geometry::HeightMaps& maps, const CellRect& changed) {
  const CellRect all = offset_range(nx, ny, maps);
  return {std::max(all.x0, changed.x0 - maps.nx + 1), std::max(all.y0, changed.y0 - maps.ny + 1),
          std::min(all.x1, changed.x1), std::min(all.y1, changed.y1)};
}

void evaluate_offsets(const std::vector<float>& hc, int ny, double lid_m, const geometry::HeightMaps& maps,
                      const CellRect& offsets, float* z, float* increase) {
  // Compare in float against the lid less the object's height, with 10 um of slack for rounding.
  const float limit = static_cast<float>(lid_m + 1e-5) - maps.height_m;
  const int fx = maps.nx, fy = maps.ny;
  const float* bottom = maps.bottom.data();
  const float* top = maps.top.data();
  for (int x = offsets.x0; x < offsets.x1; ++x) {
    for (int y = offsets.y0; y < offsets.y1; ++y) {
      const float* base = hc.data() + static_cast<std::ptrdiff_t>(x) * ny + y;
      float height = 0.0f;
      for (int i = 0; i < fx; ++i) {
        const float* row = base + static_cast<std::ptrdiff_t>(i) * ny;
        const float* b = bottom + static_cast<std::ptrdiff_t>(i) * fy;
        for (int j = 0; j < fy; ++j) height = std::max(height, row[j] - b[j]);
      }
      const std::ptrdiff_t out = static_cast<std::ptrdiff_t>(x) * ny + y;
      if (height > limit) {
        z[out] = kInvalidZ;
        continue;
      }
      z[out] = height;
      if (increase != nullptr) {
        float sum = 0.0f;
        for (int i = 0; i < fx; ++i) {
          const float* row = base + static_cast<std::ptrdiff_t>(i) * ny;
          const float* t = top + static_cast<std::ptrdiff_t>(i) * fy;
          for (int j = 0; j < fy; ++j) sum += std::max(0.0f, height + t[j] - row[j]);
        }
        increase[out] = sum;
      }
    }
  }
}

}  // namespace opapack::packing
