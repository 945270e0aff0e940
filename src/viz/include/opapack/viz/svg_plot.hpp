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
  std::vector<double> x, y;  ///< same length; non-finite points are skipped
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

/// The panels in a grid of `columns`, each with axes, 5 ticks per axis and a legend, under
/// `title`. Text is XML-escaped.
/// @throws Error(kUsage) when columns < 1 or a series' x and y differ in length.
std::string svg_panels(const std::vector<Panel>& panels, int columns, const std::string& title);

/// Training curves of runs (label, folder with metrics.csv; docs/learning.md) against
/// environment steps: return, compactness, avoidance ok and fragile objects loaded per episode.
/// @throws Error(kInput) naming the file for a missing file or column.
std::vector<Panel> training_panels(const std::vector<std::pair<std::string, std::filesystem::path>>& runs);

}  // namespace opapack::viz
