#pragma once
/// @file
/// Conservative rasterisation of a solid into bottom and top heightmaps.
///
/// Grid: cell (i, j) covers x in [i c, (i+1) c] and y in [j c, (j+1) c], c = cell_m, in the
/// object's resting frame translated so that its bounding box starts at (0, 0, 0). Arrays are
/// row-major over x then y: value (i, j) is at index i * ny + j, shape nx x ny.

#include <limits>
#include <vector>

#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

/// Sentinels for cells outside the footprint. They keep the placement formulas branch-free:
/// Hc - kNoBottom never wins a max, z + kNoTop never raises a map.
inline constexpr float kNoBottom = 1e6f;
inline constexpr float kNoTop = -1e6f;

struct HeightMaps {
  int nx = 0, ny = 0;        ///< footprint size in cells
  double cell_m = 0;         ///< cell side, metres
  float height_m = 0;        ///< the object's height in this orientation, metres
  std::vector<float> bottom; ///< nx*ny, lowest surface point per cell above the object's lowest point (m), kNoBottom outside
  std::vector<float> top;    ///< nx*ny, highest surface point per cell (m), kNoTop outside
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j); }
  bool covers(int i, int j) const { return bottom[index(i, j)] < kNoBottom; }
  int footprint_cells() const;
  bool operator==(const HeightMaps& other) const = default;
  /// Same size and every value within `tolerance_m`.
  bool same_as(const HeightMaps& other, float tolerance_m = 1e-6f) const;
};

/// Rasterises surfaces (all triangles of all meshes) already placed in the resting frame with
/// their bounding box starting at the origin. A cell's bottom value is the minimum and its top
/// the maximum of z over every surface point inside the cell, so it covers every part of the
/// object in the cell (for a closed solid, the lowest and highest points of a cell's column are
/// on the surface). Exact: z is linear on a triangle, so the extremes over a triangle clipped to
/// a cell are at the clipped polygon's corners. Cell borders are shrunk by 1e-9 m so a face
/// lying exactly on a border does not claim the neighbour cell.
/// @throws Error(kInternal) when cell_m <= 0.
HeightMaps rasterize(const std::vector<const TriangleMesh*>& surfaces, double cell_m);

/// Maps of surfaces anywhere on a grid of `cell_m` cells anchored at the origin (a settled
/// object in the container frame): the same conservative rule, with the footprint's first cell
/// at (x, y) and the maps' zero at height z (the surfaces' lowest point).
struct GridMaps {
  int x = 0, y = 0;
  float z = 0;
  HeightMaps maps;
};
GridMaps rasterize_on_grid(const std::vector<const TriangleMesh*>& surfaces, double cell_m);

}  // namespace opapack::geometry
