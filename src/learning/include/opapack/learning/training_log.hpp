#pragma once
/// @file
/// A training run's metrics.csv: its one schema, written by the trainer and read by whoever
/// plots or inspects a run. One row per log interval (TrainConfig::log_seconds), after a
/// header line:
///   elapsed_s,env_steps,learn_steps,episodes,epsilon,return,compactness,avoidance_ok,
///   fragile_loaded,loss,q_mean,env_steps_per_s,learn_steps_per_s

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace opapack::learning {

struct TrainingLogRow {
  double elapsed_s = 0;  ///< training time in s, resumed runs included
  std::uint64_t env_steps = 0, learn_steps = 0, episodes = 0;  ///< totals so far
  double epsilon = 0;    ///< exploration rate at env_steps
  /// Means over the last 100 episodes: return, compactness, share with no avoidance penalty,
  /// fragile objects loaded per episode (0 for a run whose reward has lambda 0).
  double episode_return = 0, compactness = 0, avoidance_ok = 0, fragile_loaded = 0;
  double loss = 0, q_mean = 0;  ///< means over the learning steps since the previous row
  double env_steps_per_s = 0, learn_steps_per_s = 0;  ///< this run's rates
};

/// The column names, in file order.
const std::vector<std::string>& training_log_columns();
/// The header line, newline included.
std::string training_log_header();
/// One row as the trainer writes it (fixed decimals per column), newline included.
std::string format_training_log_row(const TrainingLogRow& row);

/// Reads a metrics.csv file.
/// @throws Error(kInput) naming the file, line, column and value of a missing file, column or
///         bad number.
std::vector<TrainingLogRow> read_training_log(const std::filesystem::path& csv);

/// Keeps the header and the rows logged at or before `elapsed_s` (a resumed run drops the rows
/// of training that its checkpoint lost). Atomic. @throws Error(kInput) for a bad row,
/// Error(kOutput) when the file cannot be written.
void keep_training_log_until(const std::filesystem::path& csv, double elapsed_s);

/// A train folder's curves: its metrics.csv and whether it counts fragile loads (its train.json
/// has a reward lambda other than 0, or no train.json).
struct TrainingCurves {
  std::vector<TrainingLogRow> rows;
  bool logs_fragile_loads = true;
};
/// @throws Error(kInput) naming the file for a missing or bad metrics.csv or a train.json that
///         is not JSON.
TrainingCurves read_training_curves(const std::filesystem::path& folder);

}  // namespace opapack::learning
