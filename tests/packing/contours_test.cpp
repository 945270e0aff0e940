// The contour functions against their reference, OpenCV: the border follower against
// findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE), the same borders, each the same cells in the
// same order, and the simplification against approxPolyDP(closed), the same vertices in the same
// order, on random grids (blobs, rings with islands, single cells, one-cell-wide lines).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "opapack/core/rng.hpp"
#include "opapack/packing/contours.hpp"

namespace opapack::packing {
namespace {

using Border = std::vector<BorderPoint>;

std::vector<Border> traced(std::vector<std::int8_t> grid, int rows, int cols) {
  OuterBorders borders;
  trace_outer_borders(grid.data(), rows, cols, borders);
  std::vector<Border> out;
  for (std::size_t b = 0; b < borders.size(); ++b) out.emplace_back(borders.data(b), borders.data(b) + borders.length(b));
  return out;
}

std::vector<Border> opencv(const std::vector<std::int8_t>& grid, int rows, int cols) {
  cv::Mat image(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) image.at<unsigned char>(r, c) = static_cast<unsigned char>(grid[static_cast<std::size_t>(r * cols + c)]);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(image, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Border> out;
  for (const auto& contour : contours) {
    Border border;
    for (const cv::Point& p : contour) border.push_back({p.x, p.y});
    out.push_back(border);
  }
  return out;
}

// Borders as sets: OpenCV lists them in its tree's order, the tracer in scan order.
std::vector<Border> sorted(std::vector<Border> borders) {
  std::sort(borders.begin(), borders.end(), [](const Border& a, const Border& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](const BorderPoint& p, const BorderPoint& q) {
      return p.row != q.row ? p.row < q.row : p.col < q.col;
    });
  });
  return borders;
}

std::vector<std::int8_t> parse(const std::vector<std::string>& lines, int& rows, int& cols) {
  rows = static_cast<int>(lines.size()) + 2;
  cols = static_cast<int>(lines.front().size()) + 2;
  std::vector<std::int8_t> grid(static_cast<std::size_t>(rows * cols), 0);
  for (int r = 0; r < rows - 2; ++r) {
    for (int c = 0; c < cols - 2; ++c) grid[static_cast<std::size_t>((r + 1) * cols + c + 1)] = lines[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '#' ? 1 : 0;
  }
  return grid;
}

TEST(OuterBorders, ASquareIsTracedFromItsFirstCellAlongItsBoundary) {
  int rows = 0, cols = 0;
  const auto grid = parse({"...", ".##", ".##"}, rows, cols);
  const auto borders = traced(grid, rows, cols);
  ASSERT_EQ(borders.size(), 1u);
  // (column, row) with the frame: cells (2,2) (3,2) (2,3) (3,3), counter-clockwise on screen.
  EXPECT_EQ(borders[0], (Border{{2, 2}, {2, 3}, {3, 3}, {3, 2}}));
  EXPECT_EQ(borders, opencv(grid, rows, cols));
}

TEST(OuterBorders, AnIslandInARingIsReportedAsOpenCVReportsIt) {
  for (const auto& lines : std::vector<std::vector<std::string>>{
           {"#######", "#.....#", "#..#..#", "#.....#", "#######"},
           {"#########", "##.....##", "##..#..##", "##.....##", "#########"},
           {"#", "."},
           {"#.#.#", ".#.#.", "#.#.#"}}) {
    int rows = 0, cols = 0;
    const auto grid = parse(lines, rows, cols);
    EXPECT_EQ(sorted(traced(grid, rows, cols)), sorted(opencv(grid, rows, cols)));
  }
}

std::vector<std::int8_t> random_grid(Rng& rng, int& rows, int& cols) {
  rows = 3 + static_cast<int>(rng.uniform_index(30));
  cols = 3 + static_cast<int>(rng.uniform_index(30));
  std::vector<std::int8_t> grid(static_cast<std::size_t>(rows * cols), 0);
  // Random rectangles set and cleared: blobs, holes, islands in holes, thin walls.
  const int shapes = 1 + static_cast<int>(rng.uniform_index(12));
  for (int s = 0; s < shapes; ++s) {
    const int r0 = 1 + static_cast<int>(rng.uniform_index(static_cast<std::size_t>(rows - 2)));
    const int c0 = 1 + static_cast<int>(rng.uniform_index(static_cast<std::size_t>(cols - 2)));
    const int r1 = std::min(rows - 1, r0 + 1 + static_cast<int>(rng.uniform_index(10)));
    const int c1 = std::min(cols - 1, c0 + 1 + static_cast<int>(rng.uniform_index(10)));
    const std::int8_t value = rng.uniform_index(3) == 0 ? 0 : 1;
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) grid[static_cast<std::size_t>(r * cols + c)] = value;
    }
  }
  // And some speckle, for single cells and diagonal contacts.
  const std::size_t speckle = rng.uniform_index(static_cast<std::size_t>(rows * cols / 4 + 1));
  for (std::size_t k = 0; k < speckle; ++k) {
    const int r = 1 + static_cast<int>(rng.uniform_index(static_cast<std::size_t>(rows - 2)));
    const int c = 1 + static_cast<int>(rng.uniform_index(static_cast<std::size_t>(cols - 2)));
    grid[static_cast<std::size_t>(r * cols + c)] ^= 1;
  }
  return grid;
}

RC_GTEST_PROP(OuterBorders, AreOpenCVsOnRandomGrids, (std::uint64_t seed)) {
  Rng rng(seed);
  int rows = 0, cols = 0;
  const auto grid = random_grid(rng, rows, cols);
  RC_ASSERT(sorted(traced(grid, rows, cols)) == sorted(opencv(grid, rows, cols)));
}

TEST(SimplifyClosedBorder, ASquaresBorderKeepsItsFourCorners) {
  const Border square{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}, {2, 1}, {2, 0}, {1, 0}};
  Border out;
  std::vector<std::array<std::size_t, 2>> stack;
  simplify_closed_border(square.data(), square.size(), 1.0, out, stack);
  std::vector<cv::Point> curve, expected;
  for (const auto& p : square) curve.emplace_back(p.col, p.row);
  cv::approxPolyDP(curve, expected, 1.0, true);
  ASSERT_EQ(out.size(), expected.size());
  EXPECT_EQ(out.size(), 4u);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k], (BorderPoint{expected[k].x, expected[k].y}));
}

// On the borders the candidate generator simplifies, at its tolerance and others.
RC_GTEST_PROP(SimplifyClosedBorder, IsOpenCVsApproxPolyDPOnTracedBorders, (std::uint64_t seed)) {
  Rng rng(seed);
  int rows = 0, cols = 0;
  const auto grid = random_grid(rng, rows, cols);
  const double tolerance = std::array{1.0, 0.5, 1.5, 3.0}[rng.uniform_index(4)];
  Border out;
  std::vector<std::array<std::size_t, 2>> stack;
  for (const Border& border : traced(grid, rows, cols)) {
    if (border.size() < 3) continue;
    simplify_closed_border(border.data(), border.size(), tolerance, out, stack);
    std::vector<cv::Point> curve, expected;
    for (const auto& p : border) curve.emplace_back(p.col, p.row);
    cv::approxPolyDP(curve, expected, tolerance, true);
    Border reference;
    for (const auto& p : expected) reference.push_back({p.x, p.y});
    RC_ASSERT(out == reference);
  }
}

}  // namespace
}  // namespace opapack::packing
