#pragma once
/// @file
/// The property heightmaps the learned policy observes, from the final scene (the settled one
/// in physics mode): H_G, the highest point of packed fragile objects per cell, and H_D^b, the
/// highest point of packed objects that a candidate object b must avoid. Both are nx x ny,
/// row-major over x (index x * ny + y), in metres, 0 where no such object is.

#include <optional>
#include <vector>

#include "opapack/packing/metrics.hpp"

namespace opapack::packing {

/// Raises `map` (nx x ny, index x * ny + y) to the footprint's top times `scale` over its
/// covered cells inside the grid.
void raise_to_top(const GridFootprint& footprint, int nx, int ny, float scale, float* map);

/// H_G: per cell, the highest top of a packed fragile object.
std::vector<float> fragility_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                       const std::vector<GridFootprint>& footprints);

/// H_D^b: per cell, the highest top of a packed object that catalog object `candidate` must
/// avoid by the model's rules.
std::vector<float> avoidance_heightmap(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                       const std::vector<GridFootprint>& footprints, std::size_t candidate);

}  // namespace opapack::packing
