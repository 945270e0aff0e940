#pragma once
/// @file
/// Evaluation: several methods on the same seeded sequences, in parallel, with a JSON report
/// and a printed table. Also the single-sequence `pack` run and its result file.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/distributed.hpp"
#include "opapack/packing/boxes.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/rules.hpp"
#include "opapack/packing/safety.hpp"
#include "opapack/packing/simulator.hpp"

namespace opapack::eval {

/// Method names this build can run, in the order of the method table.
std::vector<std::string> available_methods();
/// A fresh policy for a method: a heuristic, a learned method (its model is read from
/// `<models_dir>/<method>/model.pt`; `irbpp` and `opa` are trained in physics, `irbpp-nophys`
/// and `opa-nophys` without), or `name=path/to/model.pt` for any model file. Learned
/// policies take the run's d_close (`close_distance_m`, metres) for their avoidance features.
/// @throws Error(kUsage) naming the method and the known ones; Error(kInput) naming the model
/// file when it is missing or not a model.
std::unique_ptr<packing::Policy> make_policy(const std::string& method, const std::filesystem::path& models_dir,
                                             double close_distance_m = 0.01);
/// Contact parameters of the physics mode (see docs/physics.md for the other defaults).
struct PhysicsParameters {
  double friction = packing::kDefaultFriction;
  double restitution = packing::kDefaultRestitution;
  /// "fast": objects at rest stay static until something moving touches them; "full": every
  /// object touching the pile is simulated at every step (the reference; about 5x slower).
  std::string settle = "fast";
};

/// Physics modes this build has: "none" (planned poses are final) and "bullet" (sim module).
/// @throws Error(kUsage) for any other name, or parameters out of range (naming the value).
std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const PhysicsParameters& parameters = {});

struct RunConfig {
  std::string subset = "all";
  std::size_t sequence_length = 100;
  std::uint64_t seed = 0;
  std::string physics = "none";
  PhysicsParameters physics_parameters;
  packing::ContainerConfig container;
  packing::EpisodeConfig episode;
  packing::MetricsConfig metrics;
  /// Where orientation maps are cached between runs; empty: no cache.
  std::filesystem::path cache_dir;
  /// Where the learned methods' models are (learning::default_models_dir() by default).
  std::filesystem::path models_dir;
  /// "none": each method alone; "hard": packing::HardSafetyPolicy around each method, with
  /// `safety_options` (their close distance is the metric's).
  std::string safety = "none";
  packing::SafetyOptions safety_options;
  /// The avoidance and load rules of the metrics, the property maps and hard safety.
  packing::PackingRules rules = packing::default_rules();
  std::string rules_file;  ///< where `rules` came from, for reports; empty for the defaults
  /// Boxes per sequence (packing::run_boxes): at most `max_boxes`, or as many as needed with
  /// `boxes_auto`; 1 and false pack one box with packing::run_episode, as before boxes existed.
  std::size_t max_boxes = 1;
  bool boxes_auto = false;
  packing::BoxAssignment box_assignment = packing::BoxAssignment::kFirstBox;
  bool several_boxes() const { return boxes_auto || max_boxes > 1; }
  /// @throws Error(kUsage) naming the field and value when out of range.
  void validate() const;
};

/// A fresh policy for `method` in a run: make_policy, wrapped for hard safety when
/// `run.safety` is "hard". @throws as make_policy.
std::unique_ptr<packing::Policy> make_run_policy(const std::string& method, const RunConfig& run);

struct EvalConfig {
  RunConfig run;
  std::vector<std::string> methods = {"firstfit", "dbl", "minz", "hm"};
  std::size_t sequences = 200;
  std::size_t workers = 0;    ///< 0: one per core
  bool progress = true;       ///< a progress bar on stderr when it is a terminal
  /// Run an AvoidanceAudit on every decision: each placement that breaks an avoidance pair is
  /// classed as avoidable or forced (no buffered object had a safe candidate). Costs a candidate
  /// search per such placement, outside the timed decisions.
  bool audit_avoidance = false;
  /// The job this evaluation is shared with (learning::join_job), or null for this process
  /// alone. Every rank runs the same evaluation: the workers of every rank take the sequences
  /// left to run one at a time from a counter the job shares, and every rank ends with the whole
  /// report, the same as one process would give, timings aside. Not owned.
  Communicator* communicator = nullptr;
};

struct MethodSummary {
  std::string name;
  double compactness = 0;
  double avoidance_accuracy = 0;   ///< share of sequences with no close avoidance pair
  double pressure_fragile_kg = 0;  ///< mean over sequences that packed a fragile object
  double objects_packed = 0;
  double decision_ms = 0;          ///< mean over all decisions
  double settle_ms = 0;            ///< mean wall time of one placement's settle, over all placements (physics)
  double close_avoidance_pairs = 0;
  std::size_t sequences_with_fragile = 0;
  double fallen = 0;                       ///< mean objects per sequence that fell out (physics)
  double moved = 0;                        ///< mean objects per sequence that moved > 2 cm (physics)
  double pressure_fragile_contact_kg = 0;  ///< mean contact load on fragile objects (physics)
  /// With EvalConfig::audit_avoidance (else NaN): mean placements per sequence that broke an
  /// avoidance pair with a safe option at hand, and without one; share of the sequences that
  /// failed avoidance through forced placements only.
  double unsafe_avoidable = std::numeric_limits<double>::quiet_NaN();
  double unsafe_forced = std::numeric_limits<double>::quiet_NaN();
  double failed_forced_only = std::numeric_limits<double>::quiet_NaN();
  double set_aside = 0;  ///< mean objects per sequence put aside by hard safety
  double boxes_used = 1;  ///< mean boxes per sequence
  /// Mean over the sequences that used two boxes or more of their compactness_closed; NaN when none did.
  double compactness_closed = std::numeric_limits<double>::quiet_NaN();
  /// Per rule of the run's rules (RunConfig::rules.avoid, in order): the share of sequences
  /// with no close pair of that rule.
  std::vector<double> avoidance_by_rule;
  std::vector<packing::SequenceMetrics> per_sequence;
  std::vector<nlohmann::json> settled_poses;  ///< per sequence, in physics mode: every object's final pose
};

struct EvalReport {
  EvalConfig config;
  std::vector<std::uint64_t> sequence_seeds;
  std::vector<MethodSummary> methods;
  double wall_s = 0;
};

/// The seed of sequence `index` of a run seeded with `seed`: sequences do not depend on the
/// number of workers or on which methods run.
std::uint64_t sequence_seed(std::uint64_t seed, std::size_t index);
/// The object sequence for a run's sequence `index` (catalog indices).
std::vector<std::size_t> make_run_sequence(const catalog::Catalog& catalog, const RunConfig& config, std::size_t index);

/// Lets a caller persist and resume an evaluation one sequence at a time. Both are optional. In
/// a shared evaluation (EvalConfig::communicator) only rank 0's hooks are called: `known` for
/// every (method, sequence) before any episode runs, and `finished` for rank 0's episodes as they
/// end and for the other ranks' once they have been gathered.
struct EvalHooks {
  /// The metrics of (method, sequence) when they are already known: that episode is not run.
  std::function<std::optional<packing::SequenceMetrics>(std::size_t method, std::size_t index)> known;
  /// Called once per episode run, from the worker threads, one call at a time.
  std::function<void(std::size_t method, std::size_t index, const packing::SequenceMetrics&)> finished;
};

/// Runs every method on `sequences` sequences. @throws Error(kUsage) for a bad config or method;
/// Error(kUnavailable) naming the rank when a rank of a shared evaluation is lost.
EvalReport run_evaluation(const catalog::Catalog& catalog, const EvalConfig& config, const EvalHooks& hooks = {});
/// Summary of one method's per-sequence rows (the means of EvalReport).
MethodSummary summarise_method(const std::string& name, std::vector<packing::SequenceMetrics> rows);
/// The report as JSON: methods.<name>.{compactness, avoidance_accuracy, pressure_fragile_kg,
/// objects_packed, decision_ms, ..., sequences: [...]}, config, seed, commit, host.
nlohmann::json report_json(const EvalReport& report);
/// A fixed-width table of the method summaries.
std::string format_table(const EvalReport& report);

/// The packing model of a run: the subset's objects on the run's container and rules, with the
/// run's orientation cache, built with `workers` threads (0: one per core). @throws
/// Error(kUsage) for a bad config, or naming the container when it is too small for every
/// object of the subset.
std::shared_ptr<const packing::PackingModel> make_run_model(const catalog::Catalog& catalog, const RunConfig& config, std::size_t workers = 0);

struct PackResult {
  RunConfig config;
  std::string method;
  std::shared_ptr<const packing::PackingModel> model;
  std::vector<std::size_t> sequence;
  packing::EpisodeResult episode;  ///< the first box with several boxes
  std::vector<packing::EpisodeResult> boxes;  ///< every box, in opening order (one without several boxes)
  packing::SequenceMetrics metrics;
};
/// Packs sequence 0 of `config` with one method.
PackResult run_pack(const catalog::Catalog& catalog, const RunConfig& config, const std::string& method);
/// The inverse of metrics_json. @throws Error(kInput) naming `source` and the field.
packing::SequenceMetrics metrics_from_json(const nlohmann::json& j, const std::string& source);
/// Every placement (object id, orientation, cells, metres, pose) and the metrics.
nlohmann::json pack_json(const catalog::Catalog& catalog, const PackResult& result);

/// The metrics of one sequence as JSON (NaN pressure written as null).
nlohmann::json metrics_json(const packing::SequenceMetrics& m);
/// Host name, core count, compiler: recorded in reports and benchmarks.
nlohmann::json machine_json();

}  // namespace opapack::eval
