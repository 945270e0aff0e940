#include "opapack/packing/property_maps.hpp"

#include <algorithm>
#include <functional>

namespace opapack::packing {
namespace {

std::vector<float> max_top_of(const PackingModel& model, const std::vector<PlacedObject>& placed,
                              const std::vector<GridFootprint>& footprints, const std::function<bool(std::size_t)>& keep) {
  const int nx = model.config().nx(), ny = model.config().ny();
  std::vector<float> map(model.config().cells(), 0.0f);
  for (std::size_t k = 0; k < placed.size(); ++k) {
    if (!placed[k].inside || !keep(placed[k].placement.object)) continue;
    raise_to_top(footprints[k], nx, ny, 1.0f, map.data());
  }
  return map;
}

}  // namespace

void raise_to_top(const GridFootprint& f, int nx, int ny, float scale, float* map) {
  for (int i = 0; i < f.nx; ++i) {
    const int x = f.x + i;
    if (x < 0 || x >= nx) continue;
    for (int j = 0; j < f.ny; ++j) {
      const int y = f.y + j;
      if (y < 0 || y >= ny || !f.maps->covers(i, j)) continue;
      float& cell = map[static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)];
      cell = std::max(cell, f.top(i, j) * scale);
    }
  }
}

std::vector<float> fragility_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                       const std::vector<GridFootprint>& footprints) {
  return max_top_of(model, placed, footprints,
                    [&model](std::size_t object) { return model.object(object).object->properties.fragile; });
}

std::vector<float> avoidance_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                       const std::vector<GridFootprint>& footprints, std::size_t candidate) {
  return max_top_of(model, placed, footprints, [&](std::size_t object) { return model.must_avoid(candidate, object); });
}

}  // namespace opapack::packing
