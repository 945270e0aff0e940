#pragma once
/// @file
/// Placement height and heightmap increase over a range of footprint offsets of one
/// orientation: the inner loop shared by the heuristics and the candidate generator.
/// Output arrays are nx x ny (container grid), value for offset (x, y) at x * ny + y.

#include <limits>
#include <vector>

#include "opapack/geometry/raster.hpp"
#include "opapack/packing/state.hpp"

namespace opapack::packing {

/// Marks an offset whose placement would rise above the lid.
inline constexpr float kInvalidZ = std::numeric_limits<float>::infinity();

/// All offsets that keep the footprint inside the grid (empty when it does not fit at all).
CellRect offset_range(int nx, int ny, const geometry::HeightMaps& maps);
/// Offsets whose footprint overlaps the cells `changed`, within offset_range().
CellRect affected_offsets(int nx, int ny, const geometry::HeightMaps& maps, const CellRect& changed);

/// Fills z[x * ny + y] for offsets in `offsets` with the placement height, or kInvalidZ when
/// z + height exceeds `lid_m`. When `increase` is not null it also gets the hm score: the sum
/// over footprint cells of max(0, z + top - hc), metres. Allocates nothing.
void evaluate_offsets(const std::vector<float>& hc, int ny, double lid_m, const geometry::HeightMaps& maps,
                      const CellRect& offsets, float* z, float* increase);

}  // namespace opapack::packing
