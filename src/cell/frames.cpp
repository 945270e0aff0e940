#include "opapack/cell/frames.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::cell {

namespace {

cv::Mat depth_mm(const DepthImage& image) {
  cv::Mat out(image.height, image.width, CV_16UC1);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(std::lround(1000.0 * static_cast<double>(image.at(u, v))), 0L, 65535L));
    }
  }
  return out;
}

// Near is bright: the depth range of the image's returns mapped onto a colour map; no return is black.
cv::Mat coloured(const DepthImage& image) {
  float low = 1e9f, high = 0;
  for (const float z : image.depth_m) {
    if (z > 0) low = std::min(low, z), high = std::max(high, z);
  }
  cv::Mat grey(image.height, image.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float z = image.at(u, v);
      if (z > 0) grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(255.0f - 230.0f * (z - low) / std::max(high - low, 1e-6f));
    }
  }
  cv::Mat out;
  cv::applyColorMap(grey, out, cv::COLORMAP_VIRIDIS);
  out.setTo(cv::Scalar(0, 0, 0), grey == 0);
  return out;
}

cv::Point2d project(const Eigen::Vector3d& world, const PinholeIntrinsics& k, const Eigen::Isometry3d& world_from_camera) {
  const Eigen::Vector2d p = pixel_of(world, k, world_from_camera);
  return {p.x(), p.y()};
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  write_file_atomic(path, [&](const std::filesystem::path& temporary) {
    if (!cv::imwrite(temporary.string(), image)) throw_output(path.string(), "cannot write PNG");
  });
}

}  // namespace

void write_step_frames(const std::filesystem::path& dir, const std::string& stem, const StepFrames& frames, const CellLayout& layout) {
  write_png(dir / (stem + "_buffer_depth.png"), depth_mm(frames.buffer));
  cv::Mat view = coloured(frames.buffer);
  const auto& k = layout.buffer_intrinsics;
  for (std::size_t r = 0; r < layout.regions.size() && r < frames.region_state.size(); ++r) {
    const TableRect& rect = layout.regions[r];
    const cv::Point2d a = project({rect.x0, rect.y0, 0}, k, layout.buffer_camera), b = project({rect.x1, rect.y1, 0}, k, layout.buffer_camera);
    const cv::Scalar colour = frames.region_state[r] == 1 ? cv::Scalar(80, 220, 80) : frames.region_state[r] == 2 ? cv::Scalar(60, 60, 230) : cv::Scalar(150, 150, 150);
    cv::rectangle(view, a, b, colour, 3);
    if (r < frames.region_label.size() && !frames.region_label[r].empty()) {
      cv::putText(view, frames.region_label[r], cv::Point2d(std::min(a.x, b.x) + 8, std::min(a.y, b.y) + 30), cv::FONT_HERSHEY_SIMPLEX, 0.8, colour, 2);
    }
  }
  for (const auto& p : frames.estimated_model) cv::circle(view, project(p, k, layout.buffer_camera), 1, cv::Scalar(255, 0, 255), cv::FILLED);
  if (frames.pick_point) {
    const cv::Point2d centre = project(*frames.pick_point, k, layout.buffer_camera);
    const double radius = k.fx * frames.lip_radius_m / (layout.buffer_camera.translation().z() - frames.pick_point->z());
    cv::circle(view, centre, static_cast<int>(std::max(3.0, radius)), cv::Scalar(255, 255, 0), 3);
  }
  cv::Mat box_view(view.rows, view.rows * layout.box_intrinsics.width / layout.box_intrinsics.height, CV_8UC3, cv::Scalar(0, 0, 0));
  if (frames.box.width > 0) {
    write_png(dir / (stem + "_box_depth.png"), depth_mm(frames.box));
    cv::Mat box = coloured(frames.box);
    for (const auto& p : frames.planned_model) cv::circle(box, project(p, layout.box_intrinsics, layout.box_camera), 1, cv::Scalar(255, 0, 255), cv::FILLED);
    cv::resize(box, box_view, box_view.size(), 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat both;
  cv::hconcat(view, box_view, both);
  write_png(dir / (stem + ".png"), both);
}

}  // namespace opapack::cell
