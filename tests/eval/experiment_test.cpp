// Experiments: the table formats (golden files), resumption after an interrupted run, and
// refusing a folder that holds another configuration or a method whose model is missing.
#include <gtest/gtest.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/eval/experiment.hpp"
#include "test_support.hpp"

namespace opapack::eval {
namespace {

MethodSummary summary(double compactness, double avoidance, double pressure, double packed, double ms) {
  MethodSummary s;
  s.compactness = compactness;
  s.avoidance_accuracy = avoidance;
  s.pressure_fragile_kg = pressure;
  s.objects_packed = packed;
  s.decision_ms = ms;
  return s;
}

void expect_golden(const std::string& text, const std::string& name) {
  const std::string golden = std::string(OPAPACK_TEST_DATA) + "/golden/" + name;
  if (std::getenv("OPAPACK_UPDATE_GOLDEN") != nullptr) write_text_file_atomic(golden, text);
  EXPECT_EQ(text, test::read_file(golden)) << "set OPAPACK_UPDATE_GOLDEN=1 to rewrite " << golden;
}

TEST(Experiment, TablesMatchTheirGoldenFiles) {
  ExperimentResult r;
  r.spec = find_experiment("table2");
  r.spec.methods = {"hm", "opa"};
  r.spec.subsets = {"kitchen"};
  r.config.name = "table2";
  r.config.sequences = 200;
  r.config.seed = 2026;
  r.cells = {{"kitchen", "hm", "", summary(0.35, 0.25, 0.42, 26.25, 0.71)},
             {"kitchen", "opa", "", summary(0.509, 1.0, 0.06, 24.75, 1.3)},
             {"average", "hm", "", summary(0.35, 0.25, 0.42, 26.25, 0.71)},
             {"average", "opa", "", summary(0.509, 1.0, 0.06, 24.75, 1.3)}};
  expect_golden(experiment_markdown(r), "experiment_table2.md");
  expect_golden(experiment_csv(r), "experiment_table2.csv");
  const auto j = experiment_json(r);
  EXPECT_EQ(j.at("format"), "opapack-experiment");
  ASSERT_EQ(j.at("rows").size(), 4u);
  EXPECT_EQ(j.at("rows")[3].at("paper").at("avoidance_accuracy").get<double>(), 0.95);  // the paper's OPA-Pack average
  EXPECT_EQ(j.at("rows")[1].at("paper").at("avoidance_accuracy").get<double>(), 0.97);  // the paper's OPA-Pack on kitchen
  EXPECT_TRUE(j.at("rows")[0].contains("settle_ms"));  // table2 runs in physics
  EXPECT_TRUE(j.contains("commit"));
  EXPECT_TRUE(j.at("machine").contains("host"));
  EXPECT_THROW(find_experiment("table9"), Error);
}

// Two boxes per subset, in a 10 cm box: episodes of a few placements.
catalog::Catalog tiny_catalog() {
  catalog::Catalog c;
  for (const char* subset : {"kitchen", "hardware_stationery", "daily_necessities"}) {
    properties::Properties fragile;
    fragile.fragile = true;
    fragile.density_level = 2;
    c.add(test::box_object(std::string(subset) + "_a", {0.04, 0.03, 0.03}, fragile, subset));
    c.add(test::box_object(std::string(subset) + "_b", {0.03, 0.03, 0.05}, {}, subset));
  }
  return c;
}

ExperimentConfig tiny_config(const std::filesystem::path& out) {
  ExperimentConfig c;
  c.name = "table2";
  c.sequences = 6;
  c.seed = 9;
  c.out = out;
  c.run.sequence_length = 12;
  c.run.container.width_m = c.run.container.length_m = c.run.container.height_m = 0.10;
  c.progress = false;
  c.workers = 2;
  c.methods = {"dbl", "hm"};  // the learned models are trained for the 32 cm box
  return c;
}

TEST(Experiment, AnInterruptedRunResumesToTheSameTable) {
  const catalog::Catalog catalog = tiny_catalog();
  test::TempDir dir;
  const auto fresh = run_experiment(catalog, tiny_config(dir / "fresh"));
  ASSERT_EQ(fresh.cells.size(), 4u * 2u);  // 3 subsets + average, 2 methods
  EXPECT_EQ(fresh.resumed_sequences, 0u);

  // An interrupted run: keep only some of the records (and a line cut short by the kill).
  const auto partial = dir / "partial";
  std::filesystem::create_directories(partial / "sequences");
  std::filesystem::copy_file(dir / "fresh" / "experiment.json", partial / "experiment.json");
  std::size_t kept = 0;
  for (const char* subset : {"kitchen", "hardware_stationery", "daily_necessities"}) {
    const std::string all = test::read_file(dir / "fresh" / "sequences" / (std::string(subset) + ".jsonl"));
    std::string some;
    std::size_t at = 0, line = 0;
    for (std::size_t next = all.find('\n'); next != std::string::npos; at = next + 1, next = all.find('\n', at), ++line) {
      if (line % 3 != 0) continue;
      some += all.substr(at, next - at + 1);
      ++kept;
    }
    some += "{\"method\": \"hm\", \"ind";
    test::write_file(partial / "sequences" / (std::string(subset) + ".jsonl"), some);
  }
  const auto resumed = run_experiment(catalog, tiny_config(partial));
  EXPECT_EQ(resumed.resumed_sequences, kept);
  ASSERT_EQ(resumed.cells.size(), fresh.cells.size());
  for (std::size_t i = 0; i < fresh.cells.size(); ++i) {
    const auto& a = fresh.cells[i].summary;
    const auto& b = resumed.cells[i].summary;
    EXPECT_EQ(fresh.cells[i].method, resumed.cells[i].method);
    EXPECT_DOUBLE_EQ(a.compactness, b.compactness) << fresh.cells[i].subset << " " << fresh.cells[i].method;
    EXPECT_DOUBLE_EQ(a.avoidance_accuracy, b.avoidance_accuracy);
    EXPECT_DOUBLE_EQ(a.pressure_fragile_kg, b.pressure_fragile_kg);
    EXPECT_DOUBLE_EQ(a.objects_packed, b.objects_packed);
  }
  // Now complete: a third run reads everything back and runs nothing.
  EXPECT_EQ(run_experiment(catalog, tiny_config(partial)).resumed_sequences, 3u * 2u * 6u);

  write_experiment(resumed);
  for (const char* ext : {".md", ".csv", ".json", ".svg", ".png"}) {
    EXPECT_TRUE(std::filesystem::exists(partial / (std::string("table2") + ext))) << ext;
  }
  EXPECT_GT(std::filesystem::file_size(partial / "table2.png"), 1000u);

  auto other = tiny_config(partial);
  other.seed = 10;
  try {
    run_experiment(catalog, other);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("seed = 9, not 10"), std::string::npos) << e.what();
  }
}

TEST(Experiment, RobustnessMeasuresEverySubsetInEveryPhysicsVariant) {
  const catalog::Catalog catalog = tiny_catalog();
  test::TempDir dir;
  auto config = tiny_config(dir / "robust");
  config.name = "robustness";
  config.sequences = 2;
  config.methods = {"dbl"};
  const auto r = run_experiment(catalog, config);
  const auto& variants = find_experiment("robustness").variants;
  ASSERT_EQ(variants.size(), 4u);
  EXPECT_EQ(variants[1].parameters.friction, 0.3);
  EXPECT_EQ(variants[3].parameters.restitution, 0.2);
  ASSERT_EQ(r.cells.size(), 4u * 4u);  // (3 subsets + average) per variant
  for (std::size_t v = 0; v < variants.size(); ++v) {
    EXPECT_EQ(r.cells[4 * v].variant, variants[v].label);
    EXPECT_EQ(r.cells[4 * v + 3].subset, "average");
    EXPECT_TRUE(std::filesystem::exists(dir / "robust" / "sequences" / variants[v].label / "kitchen.jsonl")) << variants[v].label;
  }
  const std::string md = experiment_markdown(r);
  EXPECT_NE(md.find("| physics | subset | method |"), std::string::npos) << md.substr(0, 400);
  EXPECT_NE(md.find("| friction_0.9 | average | dbl |"), std::string::npos);
  EXPECT_EQ(experiment_csv(r).rfind("variant,subset,method,", 0), 0u);
  // Resumed with the same settings, every record is read back.
  EXPECT_EQ(run_experiment(catalog, config).resumed_sequences, 4u * 3u * 2u);
}

TEST(Experiment, AMissingModelFailsBeforeTheRunFolderExists) {
  test::TempDir dir;
  auto config = tiny_config(dir / "run");
  config.methods = {"hm", "opa"};
  config.run.models_dir = dir / "no-models";
  EXPECT_THROW(run_experiment(tiny_catalog(), config), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

}  // namespace
}  // namespace opapack::eval
