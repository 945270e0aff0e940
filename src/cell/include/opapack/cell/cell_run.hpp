#pragma once
/// @file
/// `opapack cell run`: packing sequences in the simulated cell with several methods, and the
/// report of Table VI's metrics with perception's own figures (docs/cell.md).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/cell/pipeline.hpp"
#include "opapack/cell/world.hpp"
#include "opapack/packing/metrics.hpp"

namespace opapack::cell {

struct CellRunConfig {
  std::vector<std::string> methods = {"dbl", "hm", "minz", "irbpp", "opa"};
  std::size_t sequences = 50;
  std::size_t objects = 10;  ///< objects per sequence
  std::uint64_t seed = 0;
  SimulatedCellConfig world;  ///< its seed is derived per sequence from `seed`
  PipelineConfig pipeline;
  PoseEstimationConfig pose;
  TemplateConfig templates;
  packing::MetricsConfig metrics;
  std::size_t workers = 0;  ///< sequences run in parallel (0: one per core); each step's stages run on one core
  bool progress = true;
  /// When set, each step's pictures go here (write_step_frames), named
  /// `<method>_<sequence>_<step>` (the folder is created).
  std::filesystem::path frames_dir;
  /// Called with each step's record (step_json), from the worker that ran it, one call at a time.
  std::function<void(const nlohmann::json&)> on_step;
  /// @throws Error(kUsage) naming the field when out of range.
  void validate() const;
};

/// What one method did over the run's sequences (means per sequence unless said otherwise).
struct CellMethodSummary {
  std::string name;
  double compactness = 0;
  double close_avoidance_pairs = 0;
  double squeezed_fragile = 0;  ///< fragile objects in the box carrying any weight
  double objects_packed = 0;
  double step_s = 0;            ///< mean perception and planning time per step
  std::size_t sequences_completed = 0;
  std::size_t picks = 0, picks_identified = 0;
};

struct CellReport {
  CellRunConfig config;
  std::string subset;
  std::vector<std::uint64_t> sequence_seeds;
  std::vector<CellMethodSummary> methods;
  double identification_accuracy = 0;  ///< share of picks whose object was identified right
  /// Wrong identifications: "true id -> identified id" and how often.
  std::map<std::string, int> confusions;
  double pose_error_translation_mm_median = 0;
  double pose_error_rotation_deg_median = 0;
  std::size_t sequences_total = 0, sequences_completed = 0;
  int objects_lost = 0;  ///< objects that fell out of the box
  int objects_unpickable = 0;  ///< objects left in the buffer because no pick held them (CellPipeline::unpickable)
  int faults_injected = 0, faults_recovered = 0;
  int rescans = 0, repicks = 0, seal_failures = 0, slips = 0;
  /// How the sequences ended: "all_placed", "no_placement" (nothing left fits), "buffer_empty",
  /// or "pick_failed" (three steps in a row without a pick that held).
  std::map<std::string, int> ended_by;
  double identify_s = 0, pose_s = 0, plan_s = 0, grasp_s = 0;  ///< mean per step
  double wall_s = 0;
  nlohmann::json to_json() const;
};

/// Makes a fresh planner for a method name (eval::make_run_policy in the CLI).
using PolicyFactory = std::function<std::unique_ptr<packing::Policy>(const std::string& method)>;

/// Runs every method on the same `config.sequences` sequences of `config.objects` objects drawn
/// from `pool` (catalog indices of `model`), each in a fresh simulated cell seeded per sequence.
/// @throws Error(kUsage) from config.validate() or an empty pool; what the factory throws.
CellReport run_cell(const packing::PackingModel& model, const std::vector<std::size_t>& pool, const PolicyFactory& make_policy,
                    const CellRunConfig& config);

/// A step's record for the run's log: method, sequence, step, status, region, identified and true
/// object, pose error, re-scans, pick attempts and stage times.
nlohmann::json step_json(const std::string& method, std::size_t sequence, int step, const StepLog& log,
                         const catalog::Catalog& catalog, std::optional<std::size_t> truth);

/// The report as a printed table: one row per method, then perception's figures.
std::string cell_table(const CellReport& report);

}  // namespace opapack::cell
