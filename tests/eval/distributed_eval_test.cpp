#include <gtest/gtest.h>

#include <exception>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "opapack/eval/evaluation.hpp"
#include "opapack/learning/distributed.hpp"
#include "test_support.hpp"

namespace opapack::eval {
namespace {

using nlohmann::json;

// The report without what depends on the clock, the machine or the build.
json without_timings(json report) {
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

EvalConfig shared_config() {
  EvalConfig c;
  c.run.subset = "kitchen";
  c.run.sequence_length = 15;
  c.run.seed = 11;
  c.methods = {"firstfit", "hm"};
  c.sequences = 7;  // not a multiple of the world: shards of 4 and 3
  c.workers = 1;
  c.progress = false;
  return c;
}

TEST(DistributedEvaluation, TwoRanksGiveTheReportOfOneProcessAndRankZerosHooksSeeEveryEpisode) {
  static const catalog::Catalog catalog = catalog::builtin_catalog();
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

  DistConfig dist;
  dist.world = 2;
  dist.master_port = test::free_tcp_port();
  dist.peer_timeout_s = 60;
  std::vector<EvalReport> reports(2);
  std::vector<std::exception_ptr> errors(2);
  std::vector<std::thread> ranks;
  for (std::size_t r = 0; r < 2; ++r) {
    ranks.emplace_back([&, r] {
      try {
        DistConfig mine = dist;
        mine.rank = r;
        const auto job = learning::join_job(mine);
        EvalConfig shared = config;
        shared.communicator = job.get();
        // Only rank 0's hooks may be called: rank 1's would fail the test.
        EvalHooks rank_one;
        rank_one.known = [](std::size_t, std::size_t) -> std::optional<packing::SequenceMetrics> {
          ADD_FAILURE() << "rank 1's known hook was called";
          return std::nullopt;
        };
        rank_one.finished = [](std::size_t, std::size_t, const packing::SequenceMetrics&) { ADD_FAILURE() << "rank 1's finished hook was called"; };
        reports[r] = run_evaluation(catalog, shared, r == 0 ? hooks : rank_one);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  }
  for (auto& t : ranks) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  const json expected = without_timings(report_json(alone));
  EXPECT_EQ(without_timings(report_json(reports[0])), expected);
  EXPECT_EQ(without_timings(report_json(reports[1])), expected);
  EXPECT_EQ(finished.size(), config.methods.size() * config.sequences - 1);
  EXPECT_EQ(finished.count({1, 2}), 0U);
}

}  // namespace
}  // namespace opapack::eval
