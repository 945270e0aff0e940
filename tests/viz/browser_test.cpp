// The viewer page in a real browser: headless Chromium (Debian `chromium`) with its software
// WebGL opens a page of a real packing, must report ready without errors, and its screenshot
// must show the packing. Skipped where Chromium is absent.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>

#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/packing/runner.hpp"
#include "opapack/viz/viewer.hpp"
#include "test_support.hpp"

namespace opapack::viz {
namespace {

std::string chromium() {
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (std::filesystem::exists(candidate)) return candidate;
  }
  return {};
}

std::string headless(const std::string& browser) {
  // SwiftShader gives WebGL without a GPU or display; no sandbox, as CI runs as root.
  return "'" + browser + "' --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader " +
         "--window-size=1000,700 --virtual-time-budget=5000 ";
}

TEST(Browser, ViewerPageRendersAPackingWithoutErrors) {
  if (!viewer_available()) GTEST_SKIP() << "built with -DOPAPACK_BUILD_VIEWER=OFF";
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "Chromium is not installed (scripts/install_deps.sh --browser installs it)";
  // Forty catalog objects packed by hm: meshes of every kind, close avoidance pairs likely.
  const catalog::Catalog catalog = catalog::builtin_catalog();
  std::vector<std::size_t> pool;
  for (std::size_t i = 0; i < catalog.size(); i += catalog.size() / 40) pool.push_back(i);
  const packing::PackingModel model(catalog, packing::ContainerConfig{}, pool, 1);
  Rng rng(7);
  auto policy = packing::make_heuristic("hm");
  packing::NoPhysics simulator;
  const auto episode = packing::run_episode(model, packing::make_sequence(pool, 40, rng), *policy, simulator);
  ASSERT_GT(episode.final_state.placed().size(), 5u);
  test::TempDir dir;
  write_viewer_html(viewer_scene(packed_scene(model, episode, {}), {{"objects_packed", episode.final_state.placed().size()}}, "hm", "browser test"),
                    dir / "view.html");
  const std::string url = "file://" + (dir / "view.html").string();

  const std::string dom_file = (dir / "dom.html").string();
  ASSERT_EQ(std::system((headless(browser) + "--dump-dom '" + url + "' > '" + dom_file + "' 2> /dev/null").c_str()), 0);
  const std::string dom = test::read_file(dom_file);
  const auto body = dom.find("<body");
  ASSERT_NE(body, std::string::npos) << dom.substr(0, 500);
  const std::string body_tag = dom.substr(body, dom.find('>', body) - body);
  EXPECT_NE(body_tag.find("data-ready=\"1\""), std::string::npos) << body_tag;
  EXPECT_EQ(body_tag.find("data-errors"), std::string::npos) << body_tag;
  EXPECT_NE(dom.find("browser test"), std::string::npos);  // the title reached the header

  const auto png = dir / "shot.png";
  ASSERT_EQ(std::system((headless(browser) + "--screenshot='" + png.string() + "' '" + url + "' > /dev/null 2>&1").c_str()), 0);
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  ASSERT_EQ(image.cols, 1000);
  // The 3D view (left of the side panel, below the header) must not be blank: a good share of
  // its pixels differ from the white background, in more than one colour.
  const cv::Mat view = image(cv::Rect(0, 60, 700, 600));
  cv::Mat grey, marked;
  cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, marked, 245, 255, cv::THRESH_BINARY_INV);
  EXPECT_GT(cv::countNonZero(marked), 700 * 600 / 20);
  cv::Scalar mean, deviation;
  cv::meanStdDev(view, mean, deviation);
  EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 30.0);
}

}  // namespace
}  // namespace opapack::viz
