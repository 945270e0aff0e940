#include "opapack/packing/offsets.hpp"

#include <algorithm>

namespace opapack::packing {

CellRect offset_range(int nx, int ny, const geometry::HeightMaps& maps) {
  return {0, 0, std::max(0, nx - maps.nx + 1), std::max(0, ny - maps.ny + 1)};
}

CellRect affected_offsets(int nx, int ny, const geometry::HeightMaps& maps, const CellRect& changed) {
  const CellRect all = offset_range(nx, ny, maps);
  return {std::max(all.x0, changed.x0 - maps.nx + 1), std::max(all.y0, changed.y0 - maps.ny + 1), std::min(all.x1, changed.x1),
          std::min(all.y1, changed.y1)};
}

float z_limit(double lid_m, const geometry::HeightMaps& maps) {
  return static_cast<float>(lid_m + 1e-5) - maps.height_m;
}

void evaluate_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                      float* z, float* covered_sum) {
  const int y0 = offsets.y0, count = offsets.y1 - offsets.y0;
  if (offsets.empty()) return;
  for (int x = offsets.x0; x < offsets.x1; ++x) {
    float* zrow = z + static_cast<std::ptrdiff_t>(x) * ny + y0;
    std::fill(zrow, zrow + count, 0.0f);
    float* srow = covered_sum ? covered_sum + static_cast<std::ptrdiff_t>(x) * ny + y0 : nullptr;
    if (srow) std::fill(srow, srow + count, 0.0f);
    for (const FootprintCell& c : footprint.cells) {
      const float* src = hc.data() + static_cast<std::ptrdiff_t>(x + c.i) * ny + y0 + c.j;
      const float b = c.bottom;
      for (int k = 0; k < count; ++k) zrow[k] = std::max(zrow[k], src[k] - b);
      if (srow) {
        for (int k = 0; k < count; ++k) srow[k] += src[k];
      }
    }
  }
}

void update_offsets(const std::vector<float>& hc, const std::vector<float>& old_hc, int ny, const FootprintCells& footprint,
                    const CellRect& offsets, const CellRect& changed, float* z, float* covered_sum) {
  for (const FootprintCell& c : footprint.cells) {
    // Offsets whose covered cell (i, j) falls inside the changed rectangle.
    const int x0 = std::max(offsets.x0, changed.x0 - c.i), x1 = std::min(offsets.x1, changed.x1 - c.i);
    const int y0 = std::max(offsets.y0, changed.y0 - c.j), y1 = std::min(offsets.y1, changed.y1 - c.j);
    if (x0 >= x1 || y0 >= y1) continue;
    const int count = y1 - y0;
    const float b = c.bottom;
    for (int x = x0; x < x1; ++x) {
      const std::ptrdiff_t cell = static_cast<std::ptrdiff_t>(x + c.i) * ny + y0 + c.j;
      const float* src = hc.data() + cell;
      float* zrow = z + static_cast<std::ptrdiff_t>(x) * ny + y0;
      for (int k = 0; k < count; ++k) zrow[k] = std::max(zrow[k], src[k] - b);
      if (covered_sum) {
        const float* old = old_hc.data() + cell;
        float* srow = covered_sum + static_cast<std::ptrdiff_t>(x) * ny + y0;
        for (int k = 0; k < count; ++k) srow[k] += src[k] - old[k];
      }
    }
  }
}

}  // namespace opapack::packing
