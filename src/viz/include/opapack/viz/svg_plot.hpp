#pragma once
/// @file
/// Line charts as standalone SVG documents (no fonts or scripts to fetch), for training curves
/// and experiment plots.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace opapack::viz {

struct Series {
  std::string name;
  std::vector<double> x, y;  ///< same length; non-finite points are skipped, and a series with none is not drawn
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

/// The panels in a grid of `columns`, each with axes, 5 ticks per axis and a legend, under
/// `title`. Text is XML-escaped.
/// @throws Error(kUsage) when columns < 1 or a series' x and y differ in length.
std::string svg_panels(const std::vector<Panel>& panels, int columns, const std::string& title);

struct BarSeries {
  std::string name;
  std::vector<double> values;  ///< one per group; NaN: no bar
};

struct BarPanel {
  std::string title, y_label;
  std::vector<std::string> groups;  ///< categories along x (methods, say)
  std::vector<BarSeries> series;    ///< bars side by side within each group
};

/// Grouped bar charts in a grid of `columns`, bars from zero, with y ticks and a legend; each
/// bar carries its value as a tooltip.
/// @throws Error(kUsage) when columns < 1 or a series has not one value per group.
std::string svg_bar_panels(const std::vector<BarPanel>& panels, int columns, const std::string& title);

/// Rasterises an SVG document (librsvg and cairo) to a PNG file, atomically, at `scale` times
/// its size in pixels.
/// @throws Error(kUsage) for a scale outside (0, 8]; Error(kOutput) naming the file when it
/// cannot be written; Error(kInternal) when the SVG does not parse.
void write_svg_as_png(const std::string& svg, const std::filesystem::path& path, double scale = 2.0);

/// One training run's curves, one value per logged row (learning/training_log.hpp reads them).
struct TrainingRun {
  std::string label;
  std::vector<double> env_steps, episode_return, compactness, avoidance_ok, fragile_loaded;  ///< same length
  /// False for a run trained without the fragility term (lambda 0), which logs zeros that are
  /// not measurements: its fragile_loaded series is left empty.
  bool logs_fragile_loads = true;
};

/// Training curves against environment steps, one series per run: return, compactness,
/// avoidance ok and fragile objects loaded per episode (four panels, in that order).
std::vector<Panel> training_panels(const std::vector<TrainingRun>& runs);

}  // namespace opapack::viz
