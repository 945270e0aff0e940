#include "opapack/learning/training_log.hpp"

#include <array>
#include <sstream>

#include <fmt/format.h>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::learning {
namespace {

struct Column {
  const char* name;
  int decimals;  ///< 0 for the counts
};

// The schema, once: names and decimals in file order, in the order of to_values and from_values.
constexpr std::array<Column, 13> kColumns = {{{"elapsed_s", 1},
                                              {"env_steps", 0},
                                              {"learn_steps", 0},
                                              {"episodes", 0},
                                              {"epsilon", 4},
                                              {"return", 4},
                                              {"compactness", 4},
                                              {"avoidance_ok", 4},
                                              {"fragile_loaded", 3},
                                              {"loss", 5},
                                              {"q_mean", 4},
                                              {"env_steps_per_s", 2},
                                              {"learn_steps_per_s", 2}}};
using Values = std::array<double, kColumns.size()>;

// Counts stay exact as doubles far beyond any run (2^53 steps).
Values to_values(const TrainingLogRow& r) {
  return {r.elapsed_s, static_cast<double>(r.env_steps), static_cast<double>(r.learn_steps), static_cast<double>(r.episodes),
          r.epsilon, r.episode_return, r.compactness, r.avoidance_ok, r.fragile_loaded, r.loss, r.q_mean, r.env_steps_per_s,
          r.learn_steps_per_s};
}

TrainingLogRow from_values(const Values& v) {
  TrainingLogRow r;
  r.elapsed_s = v[0];
  r.env_steps = static_cast<std::uint64_t>(v[1]);
  r.learn_steps = static_cast<std::uint64_t>(v[2]);
  r.episodes = static_cast<std::uint64_t>(v[3]);
  r.epsilon = v[4];
  r.episode_return = v[5];
  r.compactness = v[6];
  r.avoidance_ok = v[7];
  r.fragile_loaded = v[8];
  r.loss = v[9];
  r.q_mean = v[10];
  r.env_steps_per_s = v[11];
  r.learn_steps_per_s = v[12];
  return r;
}

}  // namespace

const std::vector<std::string>& training_log_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& c : kColumns) out.emplace_back(c.name);
    return out;
  }();
  return names;
}

std::string training_log_header() {
  std::string header;
  for (const auto& name : training_log_columns()) header += (header.empty() ? "" : ",") + name;
  return header + "\n";
}

std::string format_training_log_row(const TrainingLogRow& row) {
  const Values values = to_values(row);
  std::string line;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (c > 0) line += ',';
    line += fmt::format("{:.{}f}", values[c], kColumns[c].decimals);
  }
  line += '\n';
  return line;
}

std::vector<TrainingLogRow> read_training_log(const std::filesystem::path& csv) {
  const CsvTable table = CsvTable::read_file(csv.string());
  table.require_columns(training_log_columns());
  std::vector<TrainingLogRow> rows;
  for (const CsvRow& cells : table.rows()) {
    Values values{};
    for (std::size_t c = 0; c < kColumns.size(); ++c) values[c] = cells.number(kColumns[c].name);
    rows.push_back(from_values(values));
  }
  return rows;
}

void keep_training_log_until(const std::filesystem::path& csv, double elapsed_s) {
  std::istringstream in(read_text_file(csv));
  std::string line, kept;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (kept.empty()) {
      kept = line + "\n";  // the header
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines, as the CSV reader skips them
    double logged_at = 0;
    try {
      logged_at = std::stod(line.substr(0, line.find(',')));
    } catch (const std::exception&) {
      throw_input(csv.string() + ":" + std::to_string(number), "column 'elapsed_s' value '" + line.substr(0, line.find(',')) +
                                                                   "' is not a number");
    }
    if (logged_at <= elapsed_s + 1e-6) kept += line + "\n";
  }
  write_text_file_atomic(csv, kept);
}

TrainingCurves read_training_curves(const std::filesystem::path& folder) {
  TrainingCurves curves;
  curves.rows = read_training_log(folder / "metrics.csv");
  const auto train_json = folder / "train.json";
  if (std::filesystem::exists(train_json)) {
    const auto meta = read_json_file(train_json);
    const auto reward = meta.is_object() ? meta.find("reward") : meta.end();
    if (reward != meta.end() && reward->is_object()) {
      const auto lambda = reward->find("lambda");
      if (lambda != reward->end() && !lambda->is_number()) {
        throw_input(train_json.string(), "field 'reward.lambda' value " + lambda->dump() + " is not a number");
      }
      curves.logs_fragile_loads = lambda == reward->end() || lambda->get<double>() != 0.0;
    }
  }
  return curves;
}

}  // namespace opapack::learning
