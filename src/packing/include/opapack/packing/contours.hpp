#pragma once
/// @file
/// The contours of the candidate generator's level sets, as OpenCV 4.6 gives them, point for
/// point, without its image copies and allocations per call: the candidate generator traces and
/// simplifies hundreds of small level sets per step, and OpenCV's own work per call cost more
/// than the tracing. Property tests compare both functions with OpenCV on random grids.
///  - trace_outer_borders: the border following of Suzuki and Abe (1985), as
///    findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE).
///  - simplify_closed_border: Douglas-Peucker on a closed curve, as approxPolyDP(closed = true).

#include <array>
#include <cstdint>
#include <vector>

namespace opapack::packing {

/// A grid cell as OpenCV names a pixel: column, then row. The layout of cv::Point.
struct BorderPoint {
  int col = 0, row = 0;
  bool operator==(const BorderPoint&) const = default;
};

/// The outer borders found by trace_outer_borders(): border b is points[begin[b], begin[b + 1]).
struct OuterBorders {
  std::vector<BorderPoint> points;
  std::vector<std::size_t> begin;  ///< one more entry than borders
  std::size_t size() const { return begin.empty() ? 0 : begin.size() - 1; }
  const BorderPoint* data(std::size_t border) const { return points.data() + begin[border]; }
  std::size_t length(std::size_t border) const { return begin[border + 1] - begin[border]; }
};

/// Traces the outer border of every component of `grid` (rows x cols, row-major, cells 0 or 1)
/// that OpenCV's RETR_EXTERNAL reports, in its scan order, each from its first cell in raster
/// order and in OpenCV's direction. Which components inside another's hole are reported follows
/// OpenCV's rule too (the last border cell met on the row decides).
/// Rows 0 and rows - 1 and columns 0 and cols - 1 must be 0: a frame around the cells. `grid` is
/// overwritten with border marks. Allocates only when `out` must grow.
void trace_outer_borders(std::int8_t* grid, int rows, int cols, OuterBorders& out);

/// The vertices that approxPolyDP(closed = true) keeps of the closed curve `curve[0, count)`:
/// Douglas-Peucker with tolerance `tolerance` (cells), split first between two far-apart points
/// found from curve[0], then vertices on nearly straight runs dropped. `out` is overwritten.
/// Allocates only when `out` or `stack` must grow.
void simplify_closed_border(const BorderPoint* curve, std::size_t count, double tolerance, std::vector<BorderPoint>& out,
                            std::vector<std::array<std::size_t, 2>>& stack);

}  // namespace opapack::packing
