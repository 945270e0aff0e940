#include <gtest/gtest.h>

#include <algorithm>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/error.hpp"
#include "opapack/eval/catalog_stats.hpp"
#include "opapack/eval/training_plots.hpp"
#include "opapack/properties/properties.hpp"
#include "test_support.hpp"

namespace opapack::eval {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(CatalogStats, SharesAreConsistentAndTheSameOnEveryCall) {
  const auto& cat = catalog::builtin_catalog();
  const auto stats = catalog_stats(cat);
  EXPECT_EQ(stats.at("objects").get<std::size_t>(), cat.size());
  std::size_t objects = 0;
  for (const auto& [name, s] : stats.at("subsets").items()) {
    objects += s.at("objects").get<std::size_t>();
    const double any = s.at("sequences_with_avoidance_pair").get<double>();
    EXPECT_GE(any, 0.0);
    EXPECT_LE(any, 1.0);
    // A sequence with a pair of some rule has an avoidance pair; one with any pair has one of some rule.
    double widest_rule = 0;
    for (const auto& [rule, share] : s.at("sequences_with_pair_by_rule").items()) widest_rule = std::max(widest_rule, share.get<double>());
    EXPECT_LE(widest_rule, any) << name;
    EXPECT_EQ(s.at("sequences_with_pair_by_rule").size(), properties::avoidance_rules().size());
    // Fragile share per object times 100 objects is the expected fragile count per sequence, within sampling noise.
    const double fragile_rate = s.at("property_rates").at("fragile").get<double>();
    EXPECT_NEAR(s.at("fragile_per_sequence").get<double>(), 100 * fragile_rate, 3.0) << name;
  }
  EXPECT_EQ(objects, cat.size());  // every object is in one subset
  EXPECT_EQ(catalog_stats(cat).dump(), stats.dump());
}

TEST(TrainingPlots, TrainFoldersBecomeOneSvgOfFourPanels) {
  test::TempDir opa, irbpp;
  const std::string header =
      "elapsed_s,env_steps,learn_steps,episodes,epsilon,return,compactness,avoidance_ok,fragile_loaded,loss,q_mean,"
      "env_steps_per_s,learn_steps_per_s\n";
  const std::string rows = "1,100,0,3,1,0.5,0.3,0.1,2,0,0,10,0\n2,200,5,6,0.9,0.7,0.35,0.2,1.5,0.1,0.2,10,1\n";
  test::write_file(opa / "metrics.csv", header + rows);
  test::write_file(irbpp / "metrics.csv", header + rows);
  test::write_file(irbpp / "train.json", R"({"method": "irbpp", "reward": {"theta": 10, "lambda": 0, "beta": 0}})");
  const std::string svg = training_curves_svg({{"opa", opa.path()}, {"irbpp", irbpp.path()}}, "Training curves");
  EXPECT_NE(svg.find("Training curves"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 7u);  // two runs in four panels, irbpp's fragile loads left out
  test::write_file(opa / "metrics.csv", "elapsed_s,env_steps\n1,100\n");
  try {
    training_curves_svg({{"opa", opa.path()}}, "t");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("metrics.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace opapack::eval
