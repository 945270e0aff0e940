// metrics.csv: the one schema the trainer writes and plots read.
#include <gtest/gtest.h>

#include "opapack/core/error.hpp"
#include "opapack/learning/training_log.hpp"
#include "test_support.hpp"

namespace opapack::learning {
namespace {

TrainingLogRow sample_row(double elapsed_s, std::uint64_t env_steps) {
  TrainingLogRow r;
  r.elapsed_s = elapsed_s;
  r.env_steps = env_steps;
  r.learn_steps = 12;
  r.episodes = 3;
  r.epsilon = 0.25;
  r.episode_return = 6.5;
  r.compactness = 0.51876;
  r.avoidance_ok = 0.48;
  r.fragile_loaded = 1.5;
  r.loss = 0.06173;
  r.q_mean = 1.6037;
  r.env_steps_per_s = 28.73;
  r.learn_steps_per_s = 3.5;
  return r;
}

TEST(TrainingLog, RowsAreWrittenWithFixedDecimalsAndReadBack) {
  EXPECT_EQ(training_log_header(),
            "elapsed_s,env_steps,learn_steps,episodes,epsilon,return,compactness,avoidance_ok,fragile_loaded,loss,q_mean,"
            "env_steps_per_s,learn_steps_per_s\n");
  EXPECT_EQ(format_training_log_row(sample_row(5109.44, 158296)),
            "5109.4,158296,12,3,0.2500,6.5000,0.5188,0.4800,1.500,0.06173,1.6037,28.73,3.50\n");
  test::TempDir dir;
  test::write_file(dir / "metrics.csv", training_log_header() + format_training_log_row(sample_row(1, 100)) +
                                            format_training_log_row(sample_row(2, 200)));
  const auto rows = read_training_log(dir / "metrics.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].env_steps, 200u);
  EXPECT_EQ(rows[1].learn_steps, 12u);
  EXPECT_DOUBLE_EQ(rows[0].compactness, 0.5188);
  EXPECT_DOUBLE_EQ(rows[0].loss, 0.06173);
}

TEST(TrainingLog, AResumeKeepsOnlyTheRowsItsCheckpointCovers) {
  test::TempDir dir;
  const auto csv = dir / "metrics.csv";
  test::write_file(csv, training_log_header() + format_training_log_row(sample_row(60, 100)) +
                            format_training_log_row(sample_row(120, 200)) + format_training_log_row(sample_row(180, 300)));
  keep_training_log_until(csv, 120.0);
  const auto rows = read_training_log(csv);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows.back().env_steps, 200u);
  keep_training_log_until(csv, 0.0);
  EXPECT_EQ(test::read_file(csv), training_log_header());
  // Blank lines (a hand edit, a file cut short) are skipped, as the CSV reader skips them.
  test::write_file(csv, training_log_header() + "\n" + format_training_log_row(sample_row(60, 100)) + "\n\n");
  keep_training_log_until(csv, 100.0);
  EXPECT_EQ(read_training_log(csv).size(), 1u);
}

TEST(TrainingLog, MissingColumnsAndBadNumbersNameTheFile) {
  test::TempDir dir;
  test::write_file(dir / "metrics.csv", "elapsed_s,env_steps\n1,100\n");
  try {
    read_training_log(dir / "metrics.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("metrics.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("return"), std::string::npos) << e.what();
  }
  test::write_file(dir / "metrics.csv", training_log_header() + "x,1,1,1,1,1,1,1,1,1,1,1,1\n");
  EXPECT_THROW(read_training_log(dir / "metrics.csv"), Error);
  EXPECT_THROW(keep_training_log_until(dir / "metrics.csv", 10.0), Error);
}

TEST(TrainingLog, ARunWithoutTheFragilityTermLogsNoFragileLoads) {
  test::TempDir dir;
  test::write_file(dir / "metrics.csv", training_log_header() + format_training_log_row(sample_row(1, 100)));
  EXPECT_TRUE(read_training_curves(dir.path()).logs_fragile_loads);  // no train.json
  test::write_file(dir / "train.json", R"({"method": "irbpp", "reward": {"theta": 10, "lambda": 0, "beta": 0}})");
  EXPECT_FALSE(read_training_curves(dir.path()).logs_fragile_loads);
  test::write_file(dir / "train.json", R"({"method": "opa", "reward": {"theta": 10, "lambda": 2, "beta": 1}})");
  EXPECT_TRUE(read_training_curves(dir.path()).logs_fragile_loads);
  // A lambda that is not a number is bad input naming the field, not an internal error.
  test::write_file(dir / "train.json", R"({"reward": {"lambda": "x"}})");
  try {
    read_training_curves(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("train.json: field 'reward.lambda' value \"x\" is not a number"), std::string::npos) << e.what();
  }
  test::write_file(dir / "train.json", "[1, 2]");
  EXPECT_TRUE(read_training_curves(dir.path()).logs_fragile_loads);
}

}  // namespace
}  // namespace opapack::learning
