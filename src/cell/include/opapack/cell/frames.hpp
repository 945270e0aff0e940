#pragma once
/// @file
/// A step's pictures (`cell run --frames DIR`): what the cameras saw, as 16-bit depth PNGs in
/// millimetres (0: no return), and one annotated PNG: the buffer camera's view with each region
/// (green: an object, grey: empty, red: scanned again), the identified ids, the estimated pose
/// (the model's vertices, magenta) and the pick point (cyan, the lip's size); beside it the box
/// camera's view after the placement, with the planned pose (magenta).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/cell/camera.hpp"
#include "opapack/cell/layout.hpp"

namespace opapack::cell {

struct StepFrames {
  DepthImage buffer;  ///< the buffer scan the step planned on
  DepthImage box;     ///< the box after the placement (empty when nothing was placed)
  std::vector<int> region_state;          ///< per region: 0 empty, 1 an object, 2 incomplete scan
  std::vector<std::string> region_label;  ///< per region: the identified id, or empty
  std::vector<Eigen::Vector3d> estimated_model;  ///< world points of the picked object's model at its estimated pose
  std::optional<Eigen::Vector3d> pick_point;     ///< world frame
  double lip_radius_m = 0;
  std::vector<Eigen::Vector3d> planned_model;    ///< world points of the model at its planned pose in the box
};

/// Writes `<stem>_buffer_depth.png`, `<stem>_box_depth.png` (when there is a box image) and
/// `<stem>.png` into `dir`, which must exist.
/// @throws Error(kOutput) naming the file when one cannot be written.
void write_step_frames(const std::filesystem::path& dir, const std::string& stem, const StepFrames& frames, const CellLayout& layout);

}  // namespace opapack::cell
