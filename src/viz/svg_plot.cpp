#include "opapack/viz/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <fmt/format.h>

#include "opapack/core/error.hpp"

namespace opapack::viz {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 300, kLeft = 62, kRight = 16, kTop = 34, kBottom = 46, kTitle = 36;
// Room right of the last panel column: the last x tick label is centred on the panel's edge.
constexpr double kFigurePad = 24;
constexpr double kLabelCharWidth = 6.5;  // of the 12 px sans-serif labels, about 0.55 em
// Colour-blind-safe palette (Okabe-Ito).
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"};
const char* series_colour(std::size_t index) { return kColours[index % (sizeof kColours / sizeof kColours[0])]; }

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
  const double a = std::abs(v);
  if (a >= 1e4 && a < 1e12 && v == std::round(v)) {  // step counts: 200,000 reads better than 2e+05
    const std::string digits = fmt::format("{:.0f}", a);
    std::string grouped = v < 0 ? "-" : "";
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i > 0 && (digits.size() - i) % 3 == 0) grouped += ',';
      grouped += digits[i];
    }
    return grouped;
  }
  if (a != 0 && (a >= 1e5 || a < 1e-3)) return fmt::format("{:.2g}", v);
  return fmt::format("{:.4g}", v);
}

std::string coordinate(double v) { return fmt::format("{:.1f}", v); }

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double step = 0.25;  // between ticks
  /// Widens the range to whole ticks of a round step (1, 2, 2.5 or 5 x 10^k), four to eight of
  /// them, so the axis reads 0, 0.25, 0.5 rather than 0, 0.2335, 0.467.
  void settle() {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
    const double raw = (hi - lo) / 4.0;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    step = decade;
    for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      step = m * decade;
      if (step >= raw * (1 - 1e-9)) break;
    }
    // Guard against lo or hi sitting a rounding error past a tick.
    lo = std::floor(lo / step + 1e-9) * step;
    hi = std::ceil(hi / step - 1e-9) * step;
  }
  int ticks() const { return static_cast<int>(std::lround((hi - lo) / step)); }
};

struct PanelBox {
  double ox, oy;          // the panel's corner
  double x0, x1, y0, y1;  // the plot area: x0..x1 left to right, y0 (bottom) .. y1 (top)
};

// The panel's title, frame, y ticks with grid lines, and axis labels.
void draw_frame(std::string& svg, const PanelBox& b, const std::string& title, const std::string& x_label,
                const std::string& y_label, const Range& ry) {
  const auto sy = [&](double v) { return b.y0 - (v - ry.lo) / (ry.hi - ry.lo) * (b.y0 - b.y1); };
  svg += "<text x=\"" + coordinate((b.x0 + b.x1) / 2) + "\" y=\"" + coordinate(b.oy + 20) + "\" text-anchor=\"middle\" font-size=\"13\">" +
         escape(title) + "</text>\n";
  svg += "<rect x=\"" + coordinate(b.x0) + "\" y=\"" + coordinate(b.y1) + "\" width=\"" + coordinate(b.x1 - b.x0) + "\" height=\"" +
         coordinate(b.y0 - b.y1) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (int t = 0; t <= ry.ticks(); ++t) {
    const double vy = ry.lo + ry.step * t;
    svg += "<line x1=\"" + coordinate(b.x0 - 4) + "\" y1=\"" + coordinate(sy(vy)) + "\" x2=\"" + coordinate(b.x1) + "\" y2=\"" +
           coordinate(sy(vy)) + "\" stroke=\"#eee\"/><text x=\"" + coordinate(b.x0 - 6) + "\" y=\"" + coordinate(sy(vy) + 4) +
           "\" text-anchor=\"end\">" + number(vy) + "</text>\n";
  }
  svg += "<text x=\"" + coordinate((b.x0 + b.x1) / 2) + "\" y=\"" + coordinate(b.y0 + 32) + "\" text-anchor=\"middle\">" +
         escape(x_label) + "</text>\n";
  svg += "<text transform=\"translate(" + coordinate(b.ox + 14) + " " + coordinate((b.y0 + b.y1) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape(y_label) + "</text>\n";
}

struct LegendEntry {
  const char* colour;
  std::string name;
};

// Drawn after the data, on a light backdrop, so curves running through the corner do not hide it.
void draw_legend(std::string& svg, const PanelBox& b, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  std::size_t longest = 0;
  for (const auto& e : entries) longest = std::max(longest, e.name.size());
  svg += "<rect x=\"" + coordinate(b.x0 + 4) + "\" y=\"" + coordinate(b.y1 + 3) + "\" width=\"" +
         coordinate(30 + 6.5 * static_cast<double>(longest)) + "\" height=\"" + coordinate(14 * static_cast<double>(entries.size()) + 4) +
         "\" fill=\"white\" fill-opacity=\"0.8\"/>\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double ly = b.y1 + 14 + 14 * static_cast<double>(i);
    svg += "<line x1=\"" + coordinate(b.x0 + 8) + "\" y1=\"" + coordinate(ly - 4) + "\" x2=\"" + coordinate(b.x0 + 24) + "\" y2=\"" +
           coordinate(ly - 4) + "\" stroke=\"" + entries[i].colour + "\" stroke-width=\"6\"/><text x=\"" + coordinate(b.x0 + 28) +
           "\" y=\"" + coordinate(ly) + "\">" + escape(entries[i].name) + "</text>\n";
  }
}

// Room for the figure's title at 15 px sans-serif (about 0.6 em a character), so a one-panel
// figure does not clip a long title.
double title_width(const std::string& title) { return 9.0 * static_cast<double>(title.size()) + 40.0; }

double figure_width(int columns, const std::string& title) { return std::max(kPanelWidth * columns + kFigurePad, title_width(title)); }

std::string svg_header(double width, double height, const std::string& title) {
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + coordinate(width) + "\" height=\"" + coordinate(height) +
                    "\" viewBox=\"0 0 " + coordinate(width) + " " + coordinate(height) +
                    "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + coordinate(width / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(title) + "</text>\n";
  return svg;
}

}  // namespace

std::string svg_panels(const std::vector<Panel>& panels, int columns, const std::string& title) {
  if (columns < 1) throw_usage("plot: columns " + std::to_string(columns) + " must be at least 1");
  const int rows = static_cast<int>((panels.size() + static_cast<std::size_t>(columns) - 1) / static_cast<std::size_t>(columns));
  std::string svg = svg_header(figure_width(columns, title), kTitle + kPanelHeight * std::max(rows, 1), title);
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
    svg += "<g>\n";
    const PanelBox box{ox, oy, x0, x1, y0, y1};
    draw_frame(svg, box, panel.title, panel.x_label, panel.y_label, ry);
    for (int t = 0; t <= rx.ticks(); ++t) {
      const double vx = rx.lo + rx.step * t;
      svg += "<line x1=\"" + coordinate(sx(vx)) + "\" y1=\"" + coordinate(y0) + "\" x2=\"" + coordinate(sx(vx)) + "\" y2=\"" +
             coordinate(y0 + 4) + "\" stroke=\"#888\"/><text x=\"" + coordinate(sx(vx)) + "\" y=\"" + coordinate(y0 + 16) +
             "\" text-anchor=\"middle\">" + number(vx) + "</text>\n";
    }
    std::vector<LegendEntry> legend;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& series = panel.series[s];
      // Colours follow the series index, so a series stays one colour across panels even where it has no points.
      const char* colour = series_colour(s);
      std::string points;
      for (std::size_t i = 0; i < series.x.size(); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
        if (!points.empty()) points += ' ';
        points += coordinate(sx(series.x[i]));
        points += ',';
        points += coordinate(sy(series.y[i]));
      }
      if (points.empty()) continue;
      svg += "<polyline fill=\"none\" stroke=\"" + std::string(colour) + "\" stroke-width=\"1.5\" points=\"" + points + "\"/>\n";
      legend.push_back({colour, series.name});
    }
    draw_legend(svg, box, legend);
    svg += "</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::string svg_bar_panels(const std::vector<BarPanel>& panels, int columns, const std::string& title) {
  if (columns < 1) throw_usage("plot: columns " + std::to_string(columns) + " must be at least 1");
  const int rows = static_cast<int>((panels.size() + static_cast<std::size_t>(columns) - 1) / static_cast<std::size_t>(columns));
  std::string svg = svg_header(figure_width(columns, title), kTitle + kPanelHeight * std::max(rows, 1), title);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const BarPanel& panel = panels[p];
    for (const BarSeries& series : panel.series) {
      if (series.values.size() != panel.groups.size()) {
        throw_usage("plot: bars '" + series.name + "' have " + std::to_string(series.values.size()) + " values for " +
                    std::to_string(panel.groups.size()) + " groups");
      }
    }
    const double ox = kPanelWidth * static_cast<double>(p % static_cast<std::size_t>(columns));
    const double oy = kTitle + kPanelHeight * static_cast<double>(p / static_cast<std::size_t>(columns));
    const PanelBox box{ox, oy, ox + kLeft, ox + kPanelWidth - kRight, oy + kPanelHeight - kBottom, oy + kTop};
    Range ry;
    ry.add(0.0);  // bars start at zero
    for (const BarSeries& series : panel.series) {
      for (const double v : series.values) ry.add(v);
    }
    if (ry.hi - ry.lo < 1e-12) ry.hi = ry.lo + 1;  // all bars zero: an axis from 0 up, not around 0
    ry.hi += (ry.hi - ry.lo) * 0.08 * static_cast<double>(panel.series.size());  // room for the legend
    ry.settle();
    const auto sy = [&](double v) { return box.y0 - (v - ry.lo) / (ry.hi - ry.lo) * (box.y0 - box.y1); };
    svg += "<g>\n";
    draw_frame(svg, box, panel.title, "", panel.y_label, ry);
    const double group_width = (box.x1 - box.x0) / static_cast<double>(std::max<std::size_t>(panel.groups.size(), 1));
    const double bar_width = group_width * 0.8 / static_cast<double>(std::max<std::size_t>(panel.series.size(), 1));
    // Group names wider than their slot (12 px sans-serif, about 6.5 px a character) alternate
    // between two lines, so neighbours do not run into each other.
    std::size_t longest = 0;
    for (const auto& group : panel.groups) longest = std::max(longest, group.size());
    const bool staggered = kLabelCharWidth * static_cast<double>(longest) > group_width * 0.95;
    for (std::size_t g = 0; g < panel.groups.size(); ++g) {
      const double gx = box.x0 + group_width * static_cast<double>(g);
      const double label_y = box.y0 + 16 + (staggered && g % 2 == 1 ? 14 : 0);
      svg += "<text x=\"" + coordinate(gx + group_width / 2) + "\" y=\"" + coordinate(label_y) + "\" text-anchor=\"middle\">" +
             escape(panel.groups[g]) + "</text>\n";
      for (std::size_t b = 0; b < panel.series.size(); ++b) {
        const double v = panel.series[b].values[g];
        if (!std::isfinite(v)) continue;  // no value: no bar
        const double x = gx + group_width * 0.1 + bar_width * static_cast<double>(b);
        const double top = std::min(sy(v), sy(0.0)), bottom = std::max(sy(v), sy(0.0));
        svg += "<rect x=\"" + coordinate(x) + "\" y=\"" + coordinate(top) + "\" width=\"" + coordinate(bar_width * 0.92) + "\" height=\"" +
               coordinate(bottom - top) + "\" fill=\"" + series_colour(b) + "\"><title>" +
               escape(panel.series[b].name + " " + panel.groups[g] + ": " + number(v)) + "</title></rect>\n";
      }
    }
    std::vector<LegendEntry> legend;
    for (std::size_t b = 0; b < panel.series.size(); ++b) {
      legend.push_back({series_colour(b), panel.series[b].name});
    }
    draw_legend(svg, box, legend);
    svg += "</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

std::vector<Panel> training_panels(const std::vector<TrainingRun>& runs) {
  const std::vector<std::pair<std::string, std::string>> titles = {{"return", "mean return (last 100 episodes)"},
                                                                   {"compactness", "compactness (last 100 episodes)"},
                                                                   {"avoidance_ok", "share of episodes with no avoidance penalty"},
                                                                   {"fragile_loaded", "fragile objects loaded per episode"}};
  std::vector<Panel> panels;
  for (const auto& [column, title] : titles) panels.push_back({title, "environment steps", column, {}});
  for (const auto& run : runs) {
    panels[0].series.push_back({run.label, run.env_steps, run.episode_return});
    panels[1].series.push_back({run.label, run.env_steps, run.compactness});
    panels[2].series.push_back({run.label, run.env_steps, run.avoidance_ok});
    // An empty series keeps the run's colour in the other panels.
    panels[3].series.push_back(run.logs_fragile_loads ? Series{run.label, run.env_steps, run.fragile_loaded} : Series{run.label, {}, {}});
  }
  return panels;
}

}  // namespace opapack::viz
