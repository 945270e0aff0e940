// SVG line charts: structure, scaling of points into the panel, escaping, training curves.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <vector>

#include "opapack/core/error.hpp"
#include "opapack/viz/svg_plot.hpp"
#include "test_support.hpp"

namespace opapack::viz {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(SvgPlot, OnePolylinePerSeriesWithPointsInsideThePanel) {
  Panel a{"first <panel>", "steps", "value", {{"run & one", {0, 1, 2}, {0, 10, 5}}, {"two", {0, 2}, {3, 3}}}};
  Panel b{"second", "x", "y", {{"three", {5, 6}, {1, std::nan("")}}}};
  const std::string svg = svg_panels({a, b}, 2, "Curves");
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 3);
  EXPECT_NE(svg.find("first &lt;panel&gt;"), std::string::npos);
  EXPECT_NE(svg.find("run &amp; one"), std::string::npos);
  // The first series spans the first panel: x 62..404, y 290..70 (left, right, bottom, top margins).
  EXPECT_NE(svg.find("points=\"62.0,290.0 233.0,70.0 404.0,180.0\""), std::string::npos) << svg;
  // A non-finite point is skipped, not drawn at NaN.
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgPlot, AxesTickAtRoundSteps) {
  // Bars up to 0.467: ticks every 0.2 up to 0.6 (with room for the legend), not quarters of 0.467.
  const std::string svg = svg_bar_panels({{"compactness", "compactness", {"a", "b"}, {{"ours", {0.2335, 0.467}}}}}, 1, "t");
  for (const char* tick : {">0</text>", ">0.2</text>", ">0.4</text>", ">0.6</text>"}) EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(svg.find(">0.8</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">0.2335</text>"), std::string::npos);
  // Steps of 2.5 x 10^k where 2 would give too many ticks: 0..10 reads 0, 2.5, ..., 10.
  const std::string lines = svg_panels({{"p", "x", "y", {{"s", {0, 10}, {0, 10}}}}}, 1, "t");
  EXPECT_NE(lines.find(">7.5</text>"), std::string::npos);
  // Step counts are written out with thousands separators.
  const std::string steps = svg_panels({{"p", "environment steps", "y", {{"s", {0, 400000}, {0, 1}}}}}, 1, "t");
  EXPECT_NE(steps.find(">200,000</text>"), std::string::npos);
  EXPECT_EQ(steps.find("e+05"), std::string::npos);
}

TEST(SvgPlot, BarsThatAreAllZeroGetAnAxisFromZeroUp) {
  const std::string svg = svg_bar_panels({{"fallen", "objects", {"a", "b"}, {{"s", {0.0, 0.0}}}}}, 1, "t");
  EXPECT_NE(svg.find(">1</text>"), std::string::npos) << svg;
  EXPECT_EQ(svg.find(">-0.5</text>"), std::string::npos) << svg;
  EXPECT_EQ(svg.find(">-"), std::string::npos) << svg;
}

TEST(SvgPlot, LongGroupNamesAlternateBetweenTwoLines) {
  const auto label_rows = [](const std::string& svg) {
    std::vector<std::string> ys;
    const std::regex label("<text x=\"[0-9.]+\" y=\"([0-9.]+)\" text-anchor=\"middle\">(m[0-9])</text>");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator(); ++it) ys.push_back((*it)[1]);
    return ys;
  };
  // Eight short names fit their slots: one line.
  std::vector<std::string> groups;
  for (int g = 0; g < 8; ++g) groups.push_back("m" + std::to_string(g));
  BarPanel panel{"p", "y", groups, {{"s", std::vector<double>(8, 1.0)}}};
  const auto short_rows = label_rows(svg_bar_panels({panel}, 1, "t"));
  ASSERT_EQ(short_rows.size(), 8u);
  EXPECT_EQ(std::set<std::string>(short_rows.begin(), short_rows.end()).size(), 1u);
  // The same eight, padded past their slot's width (8 slots of about 43 px), take two lines.
  for (auto& g : panel.groups) g = g + std::string(12, ' ');
  const std::string svg = svg_bar_panels({panel}, 1, "t");
  std::vector<std::string> rows;
  const std::regex label("<text x=\"[0-9.]+\" y=\"([0-9.]+)\" text-anchor=\"middle\">m[0-9] +</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator(); ++it) rows.push_back((*it)[1]);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_NE(rows[0], rows[1]);
  EXPECT_EQ(rows[0], rows[2]);
  EXPECT_EQ(rows[1], rows[3]);
}

TEST(SvgPlot, AOnePanelFigureIsWideEnoughForItsTitle) {
  const std::string title(80, 'x');
  const std::string svg = svg_bar_panels({{"p", "y", {"a"}, {{"s", {1.0}}}}}, 1, title);
  const std::smatch width = [&] {
    std::smatch m;
    std::regex_search(svg, m, std::regex("width=\"([0-9.]+)\""));
    return m;
  }();
  EXPECT_GE(std::stod(width[1].str()), 80 * 8.0) << svg.substr(0, 200);
}

TEST(SvgPlot, RejectsMismatchedSeries) {
  EXPECT_THROW(svg_panels({{"p", "x", "y", {{"s", {1, 2}, {1}}}}}, 1, "t"), Error);
  EXPECT_THROW(svg_panels({}, 0, "t"), Error);
}

TEST(SvgPlot, TrainingPanelsPlotEachRunsCurves) {
  const TrainingRun opa{"opa", {100, 200}, {0.5, 0.7}, {0.3, 0.35}, {0.1, 0.2}, {2, 1.5}, true};
  const auto panels = training_panels({opa});
  ASSERT_EQ(panels.size(), 4u);
  EXPECT_EQ(panels[1].series.at(0).y, (std::vector<double>{0.3, 0.35}));
  EXPECT_EQ(panels[0].series.at(0).x, (std::vector<double>{100, 200}));
  EXPECT_EQ(panels[3].series.at(0).y, (std::vector<double>{2, 1.5}));
  // A run trained without the fragility term logs no fragile loads: its zeros are not plotted,
  // but the empty series keeps the run's colour in line with the other panels.
  TrainingRun irbpp = opa;
  irbpp.label = "irbpp";
  irbpp.logs_fragile_loads = false;
  const auto both = training_panels({opa, irbpp});
  ASSERT_EQ(both[3].series.size(), 2u);
  EXPECT_TRUE(both[3].series[1].y.empty());
  EXPECT_EQ(both[3].series[1].name, "irbpp");
  EXPECT_EQ(count(svg_panels(training_panels({irbpp}), 2, "t"), "<polyline"), 3);  // nothing drawn for the empty one
}

}  // namespace
}  // namespace opapack::viz
