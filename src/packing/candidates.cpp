#include "opapack/packing/candidates.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "opapack/packing/offsets.hpp"

namespace opapack::packing {
namespace {

// Convex vertices of a closed polygon (integer points). Collinear vertices are not convex.
void convex_vertices(const std::vector<cv::Point>& polygon, std::vector<cv::Point>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) {
    out.insert(out.end(), polygon.begin(), polygon.end());
    return;
  }
  long twice_area = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const cv::Point& a = polygon[k];
    const cv::Point& b = polygon[(k + 1) % n];
    twice_area += static_cast<long>(a.x) * b.y - static_cast<long>(b.x) * a.y;
  }
  const long orientation = twice_area >= 0 ? 1 : -1;
  for (std::size_t k = 0; k < n; ++k) {
    const cv::Point& prev = polygon[(k + n - 1) % n];
    const cv::Point& cur = polygon[k];
    const cv::Point& next = polygon[(k + 1) % n];
    const long cross = static_cast<long>(cur.x - prev.x) * (next.y - cur.y) - static_cast<long>(cur.y - prev.y) * (next.x - cur.x);
    if (cross * orientation > 0) out.push_back(cur);
  }
}

}  // namespace

void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         std::vector<Placement>& out, const CandidateOptions& options) {
  const ObjectModel& om = model.object(object);
  std::vector<float> z(state.heightmap().size(), 0.0f);
  const auto evaluate = [&](std::size_t o) {
    evaluate_offsets(state.heightmap(), state.ny(), om.footprints[o], offset_range(state.nx(), state.ny(), om.orientations[o].maps),
                     z.data(), nullptr);
    return static_cast<const float*>(z.data());
  };
  generate_candidates(model, state, object, evaluate, out, options);
}

void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         const std::function<const float*(std::size_t)>& z_of, std::vector<Placement>& out,
                         const CandidateOptions& options) {
  out.clear();
  const int nx = state.nx(), ny = state.ny();
  const double step = model.config().z_step();
  std::vector<int> level(state.heightmap().size());
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Point> simplified, vertices;
  std::vector<CellRect> boxes(64);
  cv::Mat mask(nx + 2, ny + 2, CV_8UC1);
  const ObjectModel& om = model.object(object);
  for (std::size_t o = 0; o < om.orientations.size(); ++o) {
    const auto& maps = om.orientations[o].maps;
    const CellRect range = offset_range(nx, ny, maps);
    if (range.empty()) continue;
    const float* z = z_of(o);
    const float limit = z_limit(model.config().height_m, maps);
    // Quantise, and keep each level's bounding box so its contours are traced on that window only.
    std::fill(boxes.begin(), boxes.end(), CellRect{nx, ny, 0, 0});
    int top_level = -1;
    for (int x = range.x0; x < range.x1; ++x) {
      for (int y = range.y0; y < range.y1; ++y) {
        const std::size_t k = static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y);
        level[k] = z[k] > limit ? -1 : static_cast<int>(std::floor(static_cast<double>(z[k]) / step + 1e-6));
        if (level[k] < 0) continue;
        if (static_cast<std::size_t>(level[k]) >= boxes.size()) boxes.resize(static_cast<std::size_t>(level[k]) + 1, CellRect{nx, ny, 0, 0});
        CellRect& b = boxes[static_cast<std::size_t>(level[k])];
        b = {std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x + 1), std::max(b.y1, y + 1)};
        top_level = std::max(top_level, level[k]);
      }
    }
    for (int lv = 0; lv <= top_level; ++lv) {
      const CellRect& b = boxes[static_cast<std::size_t>(lv)];
      if (b.empty()) continue;
      // The window with a 1-cell zero border, so contours touching its edge close properly;
      // mask cell (x + 1, y + 1) holds offset (x, y).
      cv::Mat window = mask(cv::Rect(b.y0, b.x0, b.y1 - b.y0 + 2, b.x1 - b.x0 + 2));
      window.setTo(0);
      for (int x = b.x0; x < b.x1; ++x) {
        for (int y = b.y0; y < b.y1; ++y) {
          if (level[static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)] == lv) {
            mask.at<unsigned char>(x + 1, y + 1) = 1;
          }
        }
      }
      contours.clear();
      cv::findContours(window, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, cv::Point(b.y0, b.x0));
      for (const auto& contour : contours) {
        simplified.clear();
        vertices.clear();
        if (contour.size() >= 3) {
          cv::approxPolyDP(contour, simplified, options.simplify_cells, true);
        } else {
          simplified = contour;
        }
        convex_vertices(simplified, vertices);
        for (const cv::Point& p : vertices) {
          // OpenCV points are (column, row) = (y + 1, x + 1) here.
          const int x = p.y - 1, y = p.x - 1;
          const float zc = z[static_cast<std::size_t>(x) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(y)];
          out.push_back({object, static_cast<int>(o), x, y, zc});
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Placement& a, const Placement& b) {
    if (a.z_m != b.z_m) return a.z_m < b.z_m;
    if (a.orientation != b.orientation) return a.orientation < b.orientation;
    return a.x != b.x ? a.x < b.x : a.y < b.y;
  });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.size() > options.max_candidates) out.resize(options.max_candidates);
}

}  // namespace opapack::packing
