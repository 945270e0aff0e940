#include "opapack/viz/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"

namespace opapack::viz {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 300, kLeft = 62, kRight = 16, kTop = 34, kBottom = 46, kTitle = 36;
// Colour-blind-safe palette (Okabe-Ito).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"};

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v) {
  char text[32];
  const double a = std::abs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3)) {
    std::snprintf(text, sizeof text, "%.2g", v);
  } else {
    std::snprintf(text, sizeof text, "%.4g", v);
  }
  return text;
}

std::string coordinate(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void settle() {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  }
};

}  // namespace

std::string svg_panels(const std::vector<Panel>& panels, int columns, const std::string& title) {
  if (columns < 1) throw_usage("plot: columns " + std::to_string(columns) + " must be at least 1");
  const int rows = static_cast<int>((panels.size() + static_cast<std::size_t>(columns) - 1) / static_cast<std::size_t>(columns));
  const double width = kPanelWidth * columns, height = kTitle + kPanelHeight * std::max(rows, 1);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + coordinate(width) + "\" height=\"" + coordinate(height) +
                    "\" viewBox=\"0 0 " + coordinate(width) + " " + coordinate(height) +
                    "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + coordinate(width / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(title) + "</text>\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    const double ox = kPanelWidth * static_cast<double>(p % static_cast<std::size_t>(columns));
    const double oy = kTitle + kPanelHeight * static_cast<double>(p / static_cast<std::size_t>(columns));
    const double x0 = ox + kLeft, x1 = ox + kPanelWidth - kRight, y0 = oy + kPanelHeight - kBottom, y1 = oy + kTop;
    Range rx, ry;
    for (const Series& s : panel.series) {
      if (s.x.size() != s.y.size()) throw_usage("plot: series '" + s.name + "' has " + std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) + " y values");
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        rx.add(s.x[i]);
        ry.add(s.y[i]);
      }
    }
    rx.settle();
    ry.settle();
    auto sx = [&](double v) { return x0 + (v - rx.lo) / (rx.hi - rx.lo) * (x1 - x0); };
    auto sy = [&](double v) { return y0 - (v - ry.lo) / (ry.hi - ry.lo) * (y0 - y1); };
    svg += "<g>\n<text x=\"" + coordinate((x0 + x1) / 2) + "\" y=\"" + coordinate(oy + 20) + "\" text-anchor=\"middle\" font-size=\"13\">" +
           escape(panel.title) + "</text>\n";
    svg += "<rect x=\"" + coordinate(x0) + "\" y=\"" + coordinate(y1) + "\" width=\"" + coordinate(x1 - x0) + "\" height=\"" +
           coordinate(y0 - y1) + "\" fill=\"none\" stroke=\"#888\"/>\n";
    for (int t = 0; t <= 4; ++t) {
      const double vx = rx.lo + (rx.hi - rx.lo) * t / 4.0, vy = ry.lo + (ry.hi - ry.lo) * t / 4.0;
      svg += "<line x1=\"" + coordinate(sx(vx)) + "\" y1=\"" + coordinate(y0) + "\" x2=\"" + coordinate(sx(vx)) + "\" y2=\"" +
             coordinate(y0 + 4) + "\" stroke=\"#888\"/><text x=\"" + coordinate(sx(vx)) + "\" y=\"" + coordinate(y0 + 16) +
             "\" text-anchor=\"middle\">" + number(vx) + "</text>\n";
      svg += "<line x1=\"" + coordinate(x0 - 4) + "\" y1=\"" + coordinate(sy(vy)) + "\" x2=\"" + coordinate(x1) + "\" y2=\"" +
             coordinate(sy(vy)) + "\" stroke=\"#eee\"/><text x=\"" + coordinate(x0 - 6) + "\" y=\"" + coordinate(sy(vy) + 4) +
             "\" text-anchor=\"end\">" + number(vy) + "</text>\n";
    }
    svg += "<text x=\"" + coordinate((x0 + x1) / 2) + "\" y=\"" + coordinate(y0 + 32) + "\" text-anchor=\"middle\">" +
           escape(panel.x_label) + "</text>\n";
    svg += "<text transform=\"translate(" + coordinate(ox + 14) + " " + coordinate((y0 + y1) / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + escape(panel.y_label) + "</text>\n";
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      const char* colour = kColours[s % (sizeof kColours / sizeof kColours[0])];
      std::string points;
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
        if (!points.empty()) points += ' ';
        points += coordinate(sx(series.x[i]));
        points += ',';
        points += coordinate(sy(series.y[i]));
      }
      svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"1.5\" points=\"" + points + "\"/>\n";
      const double ly = y1 + 14 + 14 * static_cast<double>(s);
      svg += "<line x1=\"" + coordinate(x0 + 8) + "\" y1=\"" + coordinate(ly - 4) + "\" x2=\"" + coordinate(x0 + 24) + "\" y2=\"" +
             coordinate(ly - 4) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"/><text x=\"" + coordinate(x0 + 28) + "\" y=\"" +
             coordinate(ly) + "\">" + escape(series.name) + "</text>\n";
    }
    svg += "</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::vector<Panel> training_panels(const std::vector<std::pair<std::string, std::filesystem::path>>& runs) {
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"return", "mean return (last 100 episodes)"},
      {"compactness", "compactness (last 100 episodes)"},
      {"avoidance_ok", "share of episodes with no avoidance penalty"},
      {"fragile_loaded", "fragile objects loaded per episode"}};
  std::vector<Panel> panels;
  for (const auto& [column, title] : metrics) panels.push_back({title, "environment steps", column, {}});
  for (const auto& [label, folder] : runs) {
    const CsvTable table = CsvTable::read_file((folder / "metrics.csv").string());
    table.require_columns({"env_steps", "return", "compactness", "avoidance_ok", "fragile_loaded"});
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      Series s{label, {}, {}};
      for (const CsvRow& row : table.rows()) {
        s.x.push_back(row.number("env_steps"));
        s.y.push_back(row.number(metrics[m].first));
      }
      panels[m].series.push_back(std::move(s));
    }
  }
  return panels;
}

}  // namespace opapack::viz
