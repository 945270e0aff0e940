#pragma once
/// @file
/// The paper's experiments from one call: each runs a set of methods on seeded sequences of
/// one or more subsets, persists every finished sequence so a killed run resumes where it
/// stopped, and writes one table as Markdown, CSV and JSON (with the paper's figures beside
/// ours where the paper gives them) and its plots as SVG and PNG. docs/experiments.md.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/eval/evaluation.hpp"

namespace opapack::eval {

/// A figure the paper reports; NaN where it gives none.
struct PaperFigure {
  double compactness = std::nan("");
  double avoidance_accuracy = std::nan("");  ///< share, 0..1
  double pressure_fragile_kg = std::nan("");
};

/// A world the experiment's methods are measured in: its friction and restitution under a
/// label (the settle mode is the run's).
struct PhysicsVariant {
  std::string label;  ///< also the name of its records' folder: letters, digits, '_', '.'
  PhysicsParameters parameters;
};

struct ExperimentSpec {
  std::string name, title;
  std::vector<std::string> subsets;  ///< each evaluated on its own sequences
  bool average = false;              ///< add the mean over the subsets, as the paper's "average"
  std::vector<std::string> methods;
  std::string physics = "none";
  bool one_worker = false;  ///< timing: decisions are timed without a second worker beside them
  /// The paper's figures, by (subset or "average", method).
  std::vector<std::pair<std::pair<std::string, std::string>, PaperFigure>> paper;
  /// Physics worlds to measure every subset in (robustness); empty: the run's own parameters only.
  std::vector<PhysicsVariant> variants = {};
};

/// table2, table3, table5, physics, timing, robustness.
const std::vector<ExperimentSpec>& experiments();
/// @throws Error(kUsage) "unknown experiment 'X' (known: ...)".
const ExperimentSpec& find_experiment(const std::string& name);

struct ExperimentConfig {
  std::string name;
  std::size_t sequences = 200;  ///< per subset
  std::uint64_t seed = 2026;
  std::filesystem::path out;    ///< folder for the tables, plots and per-sequence records
  RunConfig run;                ///< container, metrics, models, cache; subset and physics come from the experiment
  std::vector<std::string> methods;  ///< empty: the experiment's own
  /// "none" or "bullet" instead of the experiment's own physics mode; empty: its own. The
  /// physics parameters (friction, restitution, settle mode) come from `run`.
  std::string physics;
  std::size_t workers = 0;      ///< 0: one per core (timing uses one)
  bool progress = true;
  /// The distributed job the experiment is shared with, or null (EvalConfig::communicator). Only
  /// rank 0 reads and writes `out`; every rank returns the whole result. Not owned.
  Communicator* communicator = nullptr;
};

struct ExperimentCell {
  std::string subset, method;  ///< subset is "average" for the mean row
  std::string variant;         ///< PhysicsVariant::label, empty without variants
  MethodSummary summary;       ///< per_sequence is empty for the mean row
};

struct ExperimentResult {
  ExperimentConfig config;
  ExperimentSpec spec;
  std::vector<ExperimentCell> cells;  ///< subsets in order, then the average; methods in order within each
  std::size_t resumed_sequences = 0;  ///< read back from an earlier, interrupted run
  double wall_s = 0;
};

/// Runs (or resumes) an experiment. Every finished (subset, method, sequence) is appended to
/// `<out>/sequences/<subset>.jsonl` (`<out>/sequences/<variant>/<subset>.jsonl` with variants) as it completes; a run started again with the same
/// configuration skips those. `<out>/experiment.json` records the configuration.
/// @throws Error(kUsage) for an unknown experiment or method, or when `<out>` holds a run of
/// another configuration (naming the field that differs); Error(kInput) for an empty subset or a
/// learned method whose model file is missing or broken. Methods are checked before `<out>` is created.
ExperimentResult run_experiment(const catalog::Catalog& catalog, const ExperimentConfig& config);

/// The table as Markdown: one row per (subset, method), ours then the paper's figures.
std::string experiment_markdown(const ExperimentResult& result);
/// The same rows as CSV, with a header; NaN is an empty field.
std::string experiment_csv(const ExperimentResult& result);
/// The rows, the configuration, seed, commit, machine and versions.
nlohmann::json experiment_json(const ExperimentResult& result);
/// Writes `<out>/<name>.md`, `.csv`, `.json`, and the plots `<out>/<name>.svg` and `.png`.
/// @throws Error(kOutput) naming a file that cannot be written.
void write_experiment(const ExperimentResult& result);

}  // namespace opapack::eval
