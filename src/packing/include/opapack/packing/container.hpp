#pragma once
/// @file
/// Container configuration. The container frame has its origin at the inner floor corner, x
/// along the width, y along the length, z up; all sizes in metres.

#include <cstddef>

#include <nlohmann/json.hpp>

namespace opapack::packing {

/// The most cells a container grid may have along x or along y.
inline constexpr int kMaxGridCells = 1024;
/// The most candidate level sets a container's height may hold (height / z step): the candidate
/// generator keeps a window and a corner list per level and orientation.
inline constexpr int kMaxLevels = 4096;

struct ContainerConfig {
  double width_m = 0.32;   ///< inner size along x
  double length_m = 0.32;  ///< inner size along y
  double height_m = 0.30;  ///< inner height along z
  double cell_m = 0.01;    ///< heightmap cell side
  /// Height step of the candidate level sets; 0 means one cell side.
  double z_step_m = 0.0;

  /// Cells along x and y: the sizes rounded to whole cells.
  int nx() const;
  int ny() const;
  std::size_t cells() const { return static_cast<std::size_t>(nx()) * static_cast<std::size_t>(ny()); }
  double z_step() const { return z_step_m > 0 ? z_step_m : cell_m; }
  double volume_m3() const { return width_m * length_m * height_m; }
  /// @throws Error(kUsage) naming the field and value when a size is not positive and finite,
  /// the cell is larger than the container, the grid exceeds kMaxGridCells a side, or the
  /// height holds more than kMaxLevels z steps.
  void validate() const;
};

/// {"width_m", "length_m", "height_m", "cell_m"}: how reports, models and checkpoints record a
/// container (z_step_m, a planning setting, is not part of it).
nlohmann::json to_json(const ContainerConfig& container);
/// The container that to_json wrote. @throws nlohmann::json::exception for a missing field or a
/// value that is not a number (callers name their file with json_input_errors).
ContainerConfig container_from_json(const nlohmann::json& j);

}  // namespace opapack::packing
