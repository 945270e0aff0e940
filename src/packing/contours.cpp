#include "opapack/packing/contours.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "opapack/core/error.hpp"
#include "wide_loops.hpp"

namespace opapack::packing {
namespace {

// Cell marks: a traced border cell becomes kBorder, or kRightBorder when its right neighbour
// (direction 0) is outside the component. Unvisited component cells stay 1.
constexpr std::int8_t kBorder = 2;
constexpr std::int8_t kRightBorder = static_cast<std::int8_t>(kBorder | 0x80);

// Chain directions 0..7 counter-clockwise from "right" on screen (row up is -1), as OpenCV's.
constexpr std::array<int, 8> kColStep{1, 1, 0, -1, -1, -1, 0, 1};
constexpr std::array<int, 8> kRowStep{0, -1, -1, -1, 0, 1, 1, 1};

// Follows one outer border from `start`, marking it, and appends its cells.
void follow(std::int8_t* grid, int cols, int start, BorderPoint point, std::vector<BorderPoint>& out) {
  std::array<int, 16> delta{};  // index offset of each direction, twice so a search can run past 7
  for (int s = 0; s < 16; ++s) delta[static_cast<std::size_t>(s)] = kRowStep[static_cast<std::size_t>(s & 7)] * cols + kColStep[static_cast<std::size_t>(s & 7)];
  // The first neighbour clockwise from the left (which is outside: the scan entered here).
  int s = 4, first = start;
  do {
    s = (s - 1) & 7;
    first = start + delta[static_cast<std::size_t>(s)];
  } while (grid[first] == 0 && s != 4);
  if (s == 4) {  // a single cell
    grid[start] = kRightBorder;
    out.push_back(point);
    return;
  }
  int current = start, next = start;
  for (;;) {
    // Counter-clockwise from the cell we came from, to the next cell of the component.
    const int from = s;
    while (s < 15) {
      next = current + delta[static_cast<std::size_t>(++s)];
      if (grid[next] != 0) break;
    }
    s &= 7;
    if (static_cast<unsigned>(s - 1) < static_cast<unsigned>(from)) {
      grid[current] = kRightBorder;  // the search passed direction 0: nothing to the right
    } else if (grid[current] == 1) {
      grid[current] = kBorder;
    }
    out.push_back(point);
    point.col += kColStep[static_cast<std::size_t>(s)];
    point.row += kRowStep[static_cast<std::size_t>(s)];
    if (next == start && current == first) return;
    current = next;
    s = (s + 4) & 7;
  }
}

// The first column in [col, end) whose cell differs from `value`, or `end`: eight cells at a
// time, because most of a row is a run of one mark (the scan acts only where marks change).
int skip_run(const std::int8_t* line, int col, int end, std::int8_t value) {
  const std::uint64_t pattern = 0x0101010101010101ULL * static_cast<std::uint8_t>(value);
  for (; col + 8 <= end; col += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, line + col, sizeof word);
    if (const std::uint64_t differs = word ^ pattern; differs != 0) {
      return col + (std::endian::native == std::endian::little ? std::countr_zero(differs) : std::countl_zero(differs)) / 8;
    }
  }
  while (col < end && line[col] == value) ++col;
  return col;
}

}  // namespace

void trace_outer_borders(std::int8_t* grid, int rows, int cols, OuterBorders& out) {
  out.points.clear();
  out.begin.assign(1, 0);
  for (int row = 1; row < rows - 1; ++row) {
    std::int8_t* line = grid + static_cast<std::ptrdiff_t>(row) * cols;
    int previous = 0;
    int last_border = 0;  // column of the last border cell met on this row (0: the frame)
    for (int col = skip_run(line, 1, cols - 1, 0); col < cols - 1; col = skip_run(line, col + 1, cols - 1, static_cast<std::int8_t>(previous))) {
      const int cell = line[col];
      if (previous == 0 && cell == 1) {
        // An outer border starts here. It is outside every other component unless the last
        // border met on the row is a left side (positive mark): then this lies in a hole.
        if (line[last_border] <= 0) {
          follow(grid, cols, row * cols + col, {col, row}, out.points);
          out.begin.push_back(out.points.size());
          last_border = col;
          previous = line[col];
          continue;
        }
      } else if (cell == 0 && previous >= 1) {
        // A hole's border starts left of here; external tracing skips holes.
        if ((previous & -2) != 0) last_border = col - 1;
      }
      previous = cell;
      if ((cell & -2) != 0) last_border = col;
    }
  }
}

OPAPACK_WIDE_LOOPS void simplify_closed_border(const BorderPoint* curve, std::size_t count, double tolerance, std::vector<BorderPoint>& out,
                            std::vector<std::array<std::size_t, 2>>& stack) {
  out.clear();
  if (count == 0) return;
  const double eps2 = tolerance * tolerance;
  // Integer distances (exact, as the doubles they replace were) over the curve's indices in
  // order, which wrap past count - 1 in at most one place: two straight loops instead.
  // 1. Two far-apart points: the farthest from curve[0], then the farthest from that, twice.
  // The first farthest in the order start + 1 .. count - 1, 0 .. start - 1 is found as the
  // largest distance over all (a loop without branches, which vectorises), then its first
  // occurrence in that order. Coordinates are grid cells, so the squared distances fit an int.
  std::size_t start = 0, farthest = 0;
  bool within = false;
  for (int iteration = 0; iteration < 3; ++iteration) {
    start = (start + farthest) % count;
    const BorderPoint s = curve[start];
    const auto distance = [s](const BorderPoint& p) {
      const int dc = p.col - s.col, dr = p.row - s.row;
      return dc * dc + dr * dr;
    };
    int max_dist = 0;
    for (std::size_t k = 0; k < count; ++k) max_dist = std::max(max_dist, distance(curve[k]));
    if (max_dist > 0) {  // else no point is farther than 0 and `farthest` stays
      std::size_t k = start + 1;
      while (k < count && distance(curve[k]) != max_dist) ++k;
      if (k < count) {
        farthest = k - start;
      } else {
        for (k = 0; distance(curve[k]) != max_dist; ++k) {
        }
        farthest = k + count - start;
      }
    }
    within = static_cast<double>(max_dist) <= eps2;
  }
  // 2. Split the curve there and refine each part, last pushed first.
  stack.clear();
  if (within) {
    out.push_back(curve[start]);
  } else {
    const std::size_t far = (farthest + start) % count;
    stack.push_back({far, start});
    stack.push_back({start, far});
  }
  while (!stack.empty()) {
    auto [first, last] = stack.back();
    stack.pop_back();
    const BorderPoint s = curve[first], e = curve[last];
    if ((first + 1 == count ? 0 : first + 1) != last) {
      const long dc = e.col - s.col, dr = e.row - s.row;
      if (dc == 0 && dr == 0) throw_internal("contour simplification: a part of the curve starts and ends at one point");
      long max_dist = 0;
      std::size_t split = 0;
      const auto farthest_in = [&](std::size_t from, std::size_t to) {
        for (std::size_t k = from; k < to; ++k) {
          const long dist = std::labs((curve[k].row - s.row) * dc - (curve[k].col - s.col) * dr);
          if (dist > max_dist) {
            max_dist = dist;
            split = k;
          }
        }
      };
      if (first < last) {
        farthest_in(first + 1, last);
      } else {
        farthest_in(first + 1, count);
        farthest_in(0, last);
      }
      if (static_cast<double>(max_dist) * static_cast<double>(max_dist) > eps2 * static_cast<double>(dc * dc + dr * dr)) {
        stack.push_back({split, last});
        stack.push_back({first, split});
        continue;
      }
    }
    out.push_back(s);
  }
  // 3. Drop vertices on nearly straight, diagonal runs, going round once from the last vertex.
  const std::size_t n = out.size();
  std::size_t kept = n;
  std::size_t read = 0, write = 0;
  const auto next = [n](std::size_t k) { return k + 1 == n ? 0 : k + 1; };
  BorderPoint s = out[n - 1];
  BorderPoint p = out[read];
  read = next(read);
  for (std::size_t i = 0; i < n && kept > 2; ++i) {
    const BorderPoint e = out[read];
    read = next(read);
    const double dx = e.col - s.col, dy = e.row - s.row;
    const double dist = std::fabs((p.col - s.col) * dy - (p.row - s.row) * dx);
    const int inner = (p.col - s.col) * (e.col - p.col) + (p.row - s.row) * (e.row - p.row);
    if (dist * dist <= 0.5 * eps2 * (dx * dx + dy * dy) && dx != 0 && dy != 0 && inner >= 0) {
      --kept;
      out[write] = s = e;
      write = next(write);
      p = out[read];
      read = next(read);
      ++i;
      continue;
    }
    out[write] = s = p;
    write = next(write);
    p = e;
  }
  out.resize(kept);
}

}  // namespace opapack::packing
