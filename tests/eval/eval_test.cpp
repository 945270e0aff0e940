#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "loopback_job.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/eval/evaluation.hpp"
#include "test_support.hpp"

namespace opapack::eval {
namespace {

using nlohmann::json;

const catalog::Catalog& builtin() {
  static const catalog::Catalog catalog = catalog::builtin_catalog();
  return catalog;
}

EvalConfig small_config() {
  EvalConfig c;
  c.run.subset = "kitchen";
  c.run.sequence_length = 20;
  c.run.seed = 7;
  c.methods = {"dbl", "hm"};
  c.sequences = 3;
  c.workers = 1;
  c.progress = false;
  return c;
}

// Drops what depends on the machine, the build or the clock.
json stable_part(json report) {
  for (const char* key : {"commit", "opapack_version", "machine"}) report.erase(key);
  for (auto& [name, method] : report["methods"].items()) {
    method.erase("decision_ms");
    method.erase("settle_ms");
    for (auto& row : method["sequences"]) {
      row.erase("decision_ms");
      row.erase("settle_ms");
    }
  }
  return report;
}

void expect_same_json(const json& a, const json& b, const std::string& path) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-6 * (1 + std::abs(a.get<double>()))) << path;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path << ": " << a.dump().substr(0, 200);
    for (const auto& [key, value] : a.items()) {
      ASSERT_TRUE(b.contains(key)) << path << "." << key;
      expect_same_json(value, b[key], path + "." + key);
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i) expect_same_json(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

TEST(Report, MatchesTheGoldenFile) {
  const json report = stable_part(report_json(run_evaluation(builtin(), small_config())));
  const std::string golden = std::string(OPAPACK_TEST_DATA) + "/golden/eval_report.json";
  if (std::getenv("OPAPACK_UPDATE_GOLDEN") != nullptr) write_json_file(golden, report);
  expect_same_json(report, read_json_file(golden), "report");
}

TEST(Report, HasTheFieldsBenchmarksRead) {
  const json report = report_json(run_evaluation(builtin(), small_config()));
  for (const char* method : {"dbl", "hm"}) {
    const json& m = report["methods"][method];
    for (const char* field : {"compactness", "avoidance_accuracy", "pressure_fragile_kg", "objects_packed", "decision_ms"}) {
      EXPECT_TRUE(m[field].is_number()) << method << "." << field;
    }
    EXPECT_EQ(m["sequences"].size(), 3u);
  }
  EXPECT_EQ(report["seed"], 7);
  EXPECT_TRUE(report["commit"].is_string());
  EXPECT_EQ(report["config"]["container"]["width_m"], 0.32);
}

TEST(Evaluation, ResultsDoNotDependOnTheWorkerCount) {
  EvalConfig one = small_config(), two = small_config();
  two.workers = 2;
  expect_same_json(stable_part(report_json(run_evaluation(builtin(), one))),
                   stable_part(report_json(run_evaluation(builtin(), two))), "report");
}

// Without physics every close avoidance pair was made by one placement that broke it, so a
// sequence fails avoidance exactly when the audit found an unsafe placement; auditing changes
// no decision.
TEST(Evaluation, AvoidanceAuditAccountsForEveryFailedSequence) {
  EvalConfig plain = small_config(), audited = small_config();
  plain.sequences = audited.sequences = 6;
  audited.audit_avoidance = true;
  const auto a = run_evaluation(builtin(), plain), b = run_evaluation(builtin(), audited);
  int failed = 0;
  for (std::size_t m = 0; m < a.methods.size(); ++m) {
    EXPECT_TRUE(std::isnan(a.methods[m].unsafe_forced));
    for (std::size_t i = 0; i < a.methods[m].per_sequence.size(); ++i) {
      const auto& without = a.methods[m].per_sequence[i];
      const auto& with = b.methods[m].per_sequence[i];
      EXPECT_EQ(without.compactness, with.compactness);
      EXPECT_EQ(without.close_avoidance_pairs, with.close_avoidance_pairs);
      EXPECT_EQ(without.unsafe_avoidable, -1);
      ASSERT_GE(with.unsafe_avoidable, 0);
      EXPECT_EQ(with.avoidance_ok, with.unsafe_avoidable + with.unsafe_forced == 0) << m << " " << i;
      failed += with.avoidance_ok ? 0 : 1;
      const auto back = metrics_from_json(metrics_json(with), "test");
      EXPECT_EQ(back.unsafe_avoidable, with.unsafe_avoidable);
      EXPECT_EQ(back.unsafe_forced, with.unsafe_forced);
    }
    EXPECT_LE(b.methods[m].failed_forced_only, 1 - b.methods[m].avoidance_accuracy + 1e-12);
  }
  EXPECT_GT(failed, 0);  // the check above saw both outcomes
  EXPECT_NE(format_table(b).find("unsafe forced"), std::string::npos);
}

TEST(Pack, SameSeedSamePlacements) {
  RunConfig config;
  config.subset = "all";
  config.seed = 7;
  const json a = pack_json(builtin(), run_pack(builtin(), config, "hm"));
  const json b = pack_json(builtin(), run_pack(builtin(), config, "hm"));
  EXPECT_EQ(a["placements"], b["placements"]);
  EXPECT_GT(a["placements"].size(), 10u);
  config.seed = 8;
  const json c = pack_json(builtin(), run_pack(builtin(), config, "hm"));
  EXPECT_NE(a["sequence"], c["sequence"]);
}

TEST(Evaluation, RejectsBadConfigurations) {
  EvalConfig c = small_config();
  c.methods = {"hm", "magic"};
  EXPECT_THROW(run_evaluation(builtin(), c), Error);
  c = small_config();
  c.run.container.width_m = 0.02;
  c.run.container.length_m = 0.02;
  c.run.container.height_m = 0.02;
  try {
    run_evaluation(builtin(), c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is too small for every object of subset 'kitchen'"), std::string::npos) << e.what();
  }
  c = small_config();
  c.run.physics = "mujoco";
  EXPECT_THROW(run_evaluation(builtin(), c), Error);
}

// An evaluation that two ranks of a job on loopback share.
EvalConfig shared_config() {
  EvalConfig c = small_config();
  c.methods = {"firstfit", "hm"};
  c.sequences = 7;  // not a multiple of the world
  return c;
}

TEST(DistributedEvaluation, TwoRanksGiveTheReportOfOneProcessAndRankZerosHooksSeeEveryEpisode) {
  const catalog::Catalog& catalog = builtin();
  const EvalConfig config = shared_config();
  const EvalReport alone = run_evaluation(catalog, config);

  // Rank 0 already knows (hm, sequence 2) from an earlier run: no rank runs it again.
  const packing::SequenceMetrics known = alone.methods[1].per_sequence[2];
  std::set<std::pair<std::size_t, std::size_t>> finished;
  std::mutex finished_mutex;
  EvalHooks hooks;
  hooks.known = [&](std::size_t m, std::size_t i) -> std::optional<packing::SequenceMetrics> {
    if (m == 1 && i == 2) return known;
    return std::nullopt;
  };
  hooks.finished = [&](std::size_t m, std::size_t i, const packing::SequenceMetrics&) {
    std::lock_guard lock(finished_mutex);
    EXPECT_TRUE(finished.emplace(m, i).second) << "finished twice: " << m << ", " << i;
  };

  std::vector<EvalReport> reports(2);
  test::run_loopback_job(2, 60, [&](std::size_t rank, Communicator& job) {
    EvalConfig shared = config;
    shared.communicator = &job;
    // Only rank 0's hooks may be called: rank 1's would fail the test.
    EvalHooks rank_one;
    rank_one.known = [](std::size_t, std::size_t) -> std::optional<packing::SequenceMetrics> {
      ADD_FAILURE() << "rank 1's known hook was called";
      return std::nullopt;
    };
    rank_one.finished = [](std::size_t, std::size_t, const packing::SequenceMetrics&) { ADD_FAILURE() << "rank 1's finished hook was called"; };
    reports[rank] = run_evaluation(catalog, shared, rank == 0 ? hooks : rank_one);
  });
  const json expected = stable_part(report_json(alone));
  EXPECT_EQ(stable_part(report_json(reports[0])), expected);
  EXPECT_EQ(stable_part(report_json(reports[1])), expected);
  EXPECT_EQ(finished.size(), config.methods.size() * config.sequences - 1);
  EXPECT_EQ(finished.count({1, 2}), 0U);
}

}  // namespace
}  // namespace opapack::eval
