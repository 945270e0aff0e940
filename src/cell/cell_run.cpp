#include "opapack/cell/cell_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/cell/frames.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/rng.hpp"

namespace opapack::cell {

void CellRunConfig::validate() const {
  if (methods.empty()) throw_usage("cell run needs at least one method");
  if (sequences < 1 || sequences > 100000) throw_usage(fmt::format("cell run sequences {} is outside 1..100000", sequences));
  if (objects < 1 || objects > 1000) throw_usage(fmt::format("cell run objects {} per sequence is outside 1..1000", objects));
  world.validate();
  pipeline.validate();
  pose.validate();
}

namespace {

std::mutex& log_mutex() {
  static std::mutex mutex;
  return mutex;
}

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  const std::size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle), values.end());
  if (values.size() % 2 == 1) return values[middle];
  const double upper = values[middle];
  return (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle))) / 2;
}

// One sequence of one method, scored against the world's truth after each step.
struct SequenceOutcome {
  packing::SequenceMetrics metrics;
  int squeezed_fragile = 0;
  int steps = 0;
  bool completed = false;
  std::string ended_by = "all_placed";  ///< the status of the step that ended it
  int fallen = 0, faults_injected = 0, faults_unrecovered = 0, rescans = 0, repicks = 0, seal_failures = 0, slips = 0, unpickable = 0;
  int picks = 0, picks_identified = 0;
  std::vector<double> translation_mm, rotation_deg;
  std::vector<std::pair<std::size_t, std::size_t>> confusions;  // (truth, identified)
  double identify_s = 0, pose_s = 0, plan_s = 0, grasp_s = 0;
};

class Worker {
 public:
  Worker(const packing::PackingModel& model, const Identifier& identifier, const PolicyFactory& make_policy, const CellRunConfig& config)
      : model_(model), identifier_(identifier), make_policy_(make_policy), config_(config), estimator_(model.catalog(), config.pose, 0.0) {}

  SequenceOutcome run(const std::string& method, std::size_t sequence_index, const std::vector<std::size_t>& sequence, std::uint64_t seed) {
    SimulatedCellConfig world_config = config_.world;
    world_config.seed = seed;
    SimulatedCell world(model_, sequence, world_config);
    auto policy = make_policy_(method);
    // Identification keeps no state between scans, so one set of templates serves every worker.
    CellPipeline pipeline(model_, world.layout(), world.buffer_camera(), world.box_camera(), world.gripper(), identifier_, estimator_, *policy,
                          config_.pipeline);
    SequenceOutcome out;
    int failures_in_a_row = 0;
    const int max_steps = static_cast<int>(3 * sequence.size() + 5);
    for (int step = 0; step < max_steps; ++step) {
      // The truth before the step, to score what the step's perception made of it.
      std::vector<std::optional<std::pair<std::size_t, Eigen::Isometry3d>>> truth(world.layout().regions.size());
      for (std::size_t r = 0; r < truth.size(); ++r) {
        if (const auto object = world.region_object(static_cast<int>(r))) truth[r] = std::pair{*object, world.region_pose(static_cast<int>(r))};
      }
      const WorldLog before = world.log();
      const StepLog log = pipeline.step();
      if (log.frames) {
        write_step_frames(config_.frames_dir, fmt::format("{}_{:03d}_{:02d}", method, sequence_index, step), *log.frames, world.layout());
      }
      // A fault is recovered when its step still got a complete scan, or when picks that lost
      // their vacuum were followed by one that held. A step whose picks all failed on patches
      // that do not seal (an unpickable object) failed for that, not for the faults in it.
      const int occlusions = world.log().occlusions_injected - before.occlusions_injected;
      const int leaks = world.log().suction_faults_injected - before.suction_faults_injected;
      const int seal_failures = world.log().seal_failures - before.seal_failures;
      if (!log.scan_complete) out.faults_unrecovered += std::max(occlusions, 1);
      if (log.status != StepLog::Status::kPlaced && seal_failures == 0) out.faults_unrecovered += leaks;
      if (config_.on_step) {
        const std::optional<std::size_t> true_object = log.region >= 0 && truth[static_cast<std::size_t>(log.region)]
                                                           ? std::optional<std::size_t>(truth[static_cast<std::size_t>(log.region)]->first)
                                                           : std::nullopt;
        nlohmann::json record = step_json(method, sequence_index, step, log, model_.catalog(), true_object);
        record["world"] = {{"occlusions", occlusions}, {"vacuum_losses", leaks}, {"seal_failures", seal_failures}};
        const std::lock_guard<std::mutex> lock(log_mutex());
        config_.on_step(record);
      }
      ++out.steps;
      out.identify_s += log.identify_s, out.pose_s += log.pose_s, out.plan_s += log.plan_s, out.grasp_s += log.grasp_s;
      out.rescans += log.rescans;
      out.repicks += std::max(0, log.pick_attempts - 1);
      if (log.status == StepLog::Status::kPlaced) {
        failures_in_a_row = 0;
        const auto& [true_object, true_pose] = *truth[static_cast<std::size_t>(log.region)];
        ++out.picks;
        if (log.identified == true_object) {
          ++out.picks_identified;
          const PoseError e = pose_error(log.pose.world_from_model, true_pose, symmetry(true_object));
          out.translation_mm.push_back(1000 * e.translation_m);
          out.rotation_deg.push_back(e.rotation_deg);
        } else {
          out.confusions.emplace_back(true_object, log.identified);
        }
        continue;
      }
      if (log.status == StepLog::Status::kPickFailed && ++failures_in_a_row < 3) continue;
      out.ended_by = to_string(log.status);
      break;
    }
    const WorldLog& w = world.log();
    out.unpickable = static_cast<int>(pipeline.unpickable());
    out.fallen = w.fallen;
    out.faults_injected = w.occlusions_injected + w.suction_faults_injected;
    out.seal_failures = w.seal_failures;
    out.slips = w.slips;
    packing::EpisodeResult episode{world.box_state(), {}, {}, {}, 0, 0, std::nullopt, false};
    episode.contact_load_kg = world.contact_loads();
    out.metrics = packing::compute_metrics(model_, episode, config_.metrics);
    const auto& placed = world.box_state().placed();
    const packing::SupportGraph graph = packing::scene_support_graph(model_, placed, config_.metrics.contact_tolerance_m);
    for (std::size_t i = 0; i < placed.size(); ++i) {
      if (placed[i].inside && model_.object(placed[i].placement.object).object->properties.fragile && graph.load_kg[i] > 1e-9) ++out.squeezed_fragile;
    }
    // Complete: no object lost, every fault recovered, and the packing ended by plan (all
    // placed, or nothing left fits), not by objects the gripper could not hold.
    out.completed = out.fallen == 0 && out.faults_unrecovered == 0 && out.ended_by != "pick_failed";
    return out;
  }

 private:
  const ObjectSymmetry& symmetry(std::size_t object) {
    auto found = symmetries_.find(object);
    if (found == symmetries_.end()) found = symmetries_.emplace(object, find_symmetries(model_.object(object).object->mesh)).first;
    return found->second;
  }

  const packing::PackingModel& model_;
  const Identifier& identifier_;
  const PolicyFactory& make_policy_;
  const CellRunConfig& config_;
  RegistrationPoseEstimator estimator_;
  std::map<std::size_t, ObjectSymmetry> symmetries_;
};

}  // namespace

CellReport run_cell(const packing::PackingModel& model, const std::vector<std::size_t>& pool, const PolicyFactory& make_policy,
                    const CellRunConfig& config) {
  config.validate();
  if (pool.empty()) throw_usage("cell run has no objects to pack");
  const auto start = std::chrono::steady_clock::now();
  CellReport report;
  report.config = config;
  std::vector<std::vector<std::size_t>> sequences;
  for (std::size_t s = 0; s < config.sequences; ++s) {
    report.sequence_seeds.push_back(Rng::derive_seed(config.seed, s));
    Rng rng(report.sequence_seeds.back());
    sequences.push_back(packing::make_sequence(pool, config.objects, rng));
  }
  const TemplateIdentifier identifier(model.catalog(), pool, config.world.layout, config.templates);
  CellRunConfig run_config = config;
  if (!config.frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(config.frames_dir, ec);
    if (ec) throw_output(config.frames_dir.string(), "cannot create the frames folder: " + ec.message());
    run_config.pipeline.keep_frames = true;
  }
  const std::size_t workers = resolve_workers(config.workers);
  std::vector<std::unique_ptr<Worker>> pool_workers;
  for (std::size_t w = 0; w < workers; ++w) pool_workers.push_back(std::make_unique<Worker>(model, identifier, make_policy, run_config));

  const std::size_t jobs = config.methods.size() * config.sequences;
  std::vector<SequenceOutcome> outcomes(jobs);
  ProgressBar bar(jobs, "cell sequences", config.progress && ProgressBar::stderr_is_terminal());
  parallel_for(jobs, workers, [&](std::size_t job, std::size_t worker) {
    const std::size_t method = job / config.sequences, sequence = job % config.sequences;
    outcomes[job] = pool_workers[worker]->run(config.methods[method], sequence, sequences[sequence], report.sequence_seeds[sequence]);
    bar.tick();
  });
  bar.finish();

  std::vector<double> translation_mm, rotation_deg;
  std::size_t picks = 0, identified = 0, steps = 0;
  for (std::size_t m = 0; m < config.methods.size(); ++m) {
    CellMethodSummary summary;
    summary.name = config.methods[m];
    double step_s = 0;
    std::size_t method_steps = 0;
    for (std::size_t s = 0; s < config.sequences; ++s) {
      const SequenceOutcome& o = outcomes[m * config.sequences + s];
      summary.compactness += o.metrics.compactness;
      summary.close_avoidance_pairs += o.metrics.close_avoidance_pairs;
      summary.squeezed_fragile += o.squeezed_fragile;
      summary.objects_packed += o.metrics.objects_packed;
      summary.sequences_completed += o.completed ? 1 : 0;
      summary.picks += static_cast<std::size_t>(o.picks);
      summary.picks_identified += static_cast<std::size_t>(o.picks_identified);
      step_s += o.identify_s + o.pose_s + o.plan_s + o.grasp_s;
      method_steps += static_cast<std::size_t>(o.steps);
      report.sequences_completed += o.completed ? 1 : 0;
      report.objects_lost += o.fallen;
      report.faults_injected += o.faults_injected;
      report.faults_recovered += std::max(0, o.faults_injected - o.faults_unrecovered);
      report.rescans += o.rescans;
      report.repicks += o.repicks;
      report.seal_failures += o.seal_failures;
      report.slips += o.slips;
      report.objects_unpickable += o.unpickable;
      ++report.ended_by[o.ended_by];
      report.identify_s += o.identify_s, report.pose_s += o.pose_s, report.plan_s += o.plan_s, report.grasp_s += o.grasp_s;
      translation_mm.insert(translation_mm.end(), o.translation_mm.begin(), o.translation_mm.end());
      rotation_deg.insert(rotation_deg.end(), o.rotation_deg.begin(), o.rotation_deg.end());
      for (const auto& [truth, seen] : o.confusions) {
        ++report.confusions[model.catalog().objects()[truth].id + " -> " + model.catalog().objects()[seen].id];
      }
    }
    const auto n = static_cast<double>(config.sequences);
    summary.compactness /= n;
    summary.close_avoidance_pairs /= n;
    summary.squeezed_fragile /= n;
    summary.objects_packed /= n;
    summary.step_s = method_steps > 0 ? step_s / static_cast<double>(method_steps) : 0;
    picks += summary.picks;
    identified += summary.picks_identified;
    steps += method_steps;
    report.methods.push_back(summary);
  }
  report.sequences_total = jobs;
  report.identification_accuracy = picks > 0 ? static_cast<double>(identified) / static_cast<double>(picks) : std::nan("");
  report.pose_error_translation_mm_median = median(translation_mm);
  report.pose_error_rotation_deg_median = median(rotation_deg);
  if (steps > 0) {
    const auto n = static_cast<double>(steps);
    report.identify_s /= n, report.pose_s /= n, report.plan_s /= n, report.grasp_s /= n;
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

nlohmann::json step_json(const std::string& method, std::size_t sequence, int step, const StepLog& log, const catalog::Catalog& catalog,
                         std::optional<std::size_t> truth) {
  nlohmann::json j{{"method", method}, {"sequence", sequence}, {"step", step}, {"status", to_string(log.status)},
                   {"rescans", log.rescans}, {"scan_complete", log.scan_complete}, {"pick_attempts", log.pick_attempts},
                   {"identify_s", log.identify_s}, {"pose_s", log.pose_s}, {"plan_s", log.plan_s}, {"grasp_s", log.grasp_s}};
  if (log.region >= 0) {
    j["region"] = log.region;
    j["identified"] = catalog.objects()[log.identified].id;
    j["identification_distance"] = log.identification_distance;
    if (truth) j["truth"] = catalog.objects()[*truth].id;
    j["pose_fitness"] = log.pose.fitness;
    j["pose_rmse_m"] = log.pose.rmse_m;
    const Eigen::Vector3d t = log.pose.world_from_model.translation();
    const Eigen::Quaterniond q(log.pose.world_from_model.linear());
    j["estimated_translation_m"] = {t.x(), t.y(), t.z()};
    j["estimated_quaternion_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
    j["placement"] = {{"orientation", log.placement.orientation}, {"x", log.placement.x}, {"y", log.placement.y}, {"z_m", log.placement.z_m}};
  }
  return j;
}

nlohmann::json CellReport::to_json() const {
  nlohmann::json j;
  j["subset"] = subset;
  j["sequences"] = config.sequences;
  j["objects_per_sequence"] = config.objects;
  j["seed"] = config.seed;
  j["sequence_seeds"] = sequence_seeds;
  j["faults"] = {{"occlusion_rate", config.world.faults.occlusion}, {"suction_failure_rate", config.world.faults.suction}};
  j["sensor_noise"] = config.world.sensor_noise ? nlohmann::json{{"sigma_m", config.world.noise.sigma_m}, {"dropout", config.world.noise.dropout}}
                                                : nlohmann::json(nullptr);
  j["box_m"] = packing::to_json(config.world.layout.box);
  j["buffer_regions"] = config.world.layout.regions.size();
  const auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  j["identification_accuracy"] = number(identification_accuracy);
  j["identification_confusions"] = confusions;
  j["pose_error_translation_mm_median"] = number(pose_error_translation_mm_median);
  j["pose_error_rotation_deg_median"] = number(pose_error_rotation_deg_median);
  j["sequences_total"] = sequences_total;
  j["sequences_completed"] = sequences_completed;
  j["objects_lost"] = objects_lost;
  j["faults_injected"] = faults_injected;
  j["faults_recovered"] = faults_recovered;
  j["rescans"] = rescans;
  j["repicks"] = repicks;
  j["seal_failures"] = seal_failures;
  j["slips"] = slips;
  j["objects_unpickable"] = objects_unpickable;
  j["sequences_ended_by"] = ended_by;
  j["stage_s"] = {{"identify", identify_s}, {"pose", pose_s}, {"plan", plan_s}, {"grasp", grasp_s}};
  j["wall_s"] = wall_s;
  for (const auto& m : methods) {
    j["methods"][m.name] = {{"compactness", m.compactness},
                            {"close_avoidance_pairs", m.close_avoidance_pairs},
                            {"squeezed_fragile", m.squeezed_fragile},
                            {"objects_packed", m.objects_packed},
                            {"step_s", m.step_s},
                            {"sequences_completed", m.sequences_completed},
                            {"identification_accuracy", m.picks > 0 ? static_cast<double>(m.picks_identified) / static_cast<double>(m.picks) : 0.0}};
  }
  return j;
}

std::string cell_table(const CellReport& report) {
  std::string out = fmt::format("{:<10} {:>11} {:>15} {:>16} {:>7} {:>8} {:>10}\n", "method", "compactness", "avoidance pairs", "squeezed fragile",
                                "packed", "step s", "completed");
  for (const auto& m : report.methods) {
    out += fmt::format("{:<10} {:>11.3f} {:>15.2f} {:>16.2f} {:>7.1f} {:>8.2f} {:>6}/{:<3}\n", m.name, m.compactness, m.close_avoidance_pairs,
                       m.squeezed_fragile, m.objects_packed, m.step_s, m.sequences_completed, report.config.sequences);
  }
  out += fmt::format("identification {:.1f}% of picks, pose error median {:.2f} mm / {:.2f} deg\n", 100 * report.identification_accuracy,
                     report.pose_error_translation_mm_median, report.pose_error_rotation_deg_median);
  out += fmt::format("faults {} injected, {} recovered; {} re-scans, {} re-picks, {} seal failures, {} slips; objects lost {}, "
                     "left unpickable {}\n",
                     report.faults_injected, report.faults_recovered, report.rescans, report.repicks, report.seal_failures, report.slips,
                     report.objects_lost, report.objects_unpickable);
  std::string ends;
  for (const auto& [why, count] : report.ended_by) ends += fmt::format("{}{} {}", ends.empty() ? "" : ", ", count, why);
  out += "sequences ended by: " + ends + "\n";
  out += fmt::format("per step: identify {:.3f} s, pose {:.3f} s, plan {:.3f} s, grasp {:.3f} s\n", report.identify_s, report.pose_s,
                     report.plan_s, report.grasp_s);
  return out;
}

}  // namespace opapack::cell
