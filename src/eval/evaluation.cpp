#include "opapack/eval/evaluation.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/named.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/core/version.hpp"
#include "opapack/learning/config.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/sim/bullet_simulator.hpp"
#include "opapack/packing/scene.hpp"

namespace opapack::eval {
using nlohmann::json;

namespace {
// The models trained without physics, kept beside the physics-trained defaults (docs/learning.md).
const std::vector<std::string> kNoPhysicsModels = {"irbpp-nophys", "opa-nophys"};
}  // namespace

std::vector<std::string> available_methods() {
  auto names = packing::heuristic_names();
  for (const auto& m : learning::learned_methods()) names.push_back(m.name);
  names.insert(names.end(), kNoPhysicsModels.begin(), kNoPhysicsModels.end());
  return names;
}

std::unique_ptr<packing::Policy> make_policy(const std::string& method, const std::filesystem::path& models_dir,
                                             double close_distance_m) {
  if (const auto eq = method.find('='); eq != std::string::npos) {
    return learning::load_policy(method.substr(eq + 1), method.substr(0, eq), close_distance_m);
  }
  const auto& heuristics = packing::heuristic_names();
  if (std::find(heuristics.begin(), heuristics.end(), method) != heuristics.end()) return packing::make_heuristic(method);
  const auto& learned = learning::learned_methods();
  if (std::any_of(learned.begin(), learned.end(), [&](const auto& m) { return m.name == method; }) ||
      std::find(kNoPhysicsModels.begin(), kNoPhysicsModels.end(), method) != kNoPhysicsModels.end()) {
    // The models trained without physics are models of their method: "opa-nophys" holds an opa.
    const std::string suffix = "-nophys";
    const bool nophys = method.size() > suffix.size() && method.compare(method.size() - suffix.size(), suffix.size(), suffix) == 0;
    return learning::load_policy(learning::model_path(models_dir.empty() ? learning::default_models_dir() : models_dir, method), method,
                                 close_distance_m, nophys ? method.substr(0, method.size() - suffix.size()) : method);
  }
  std::string known;
  for (const auto& n : available_methods()) known += (known.empty() ? "" : ", ") + n;
  throw_usage("unknown method '" + method + "' (known: " + known + ", or name=path/to/model.pt)");
}

std::unique_ptr<packing::Simulator> make_simulator(const std::string& physics, const PhysicsParameters& parameters) {
  sim::BulletConfig config;
  config.friction = parameters.friction;
  config.restitution = parameters.restitution;
  require_one_of(parameters.settle, {"fast", "full"}, "settle mode");
  config.freeze_at_rest = parameters.settle == "fast";
  return sim::make_simulator(physics, config);
}

std::unique_ptr<packing::Policy> make_run_policy(const std::string& method, const RunConfig& run) {
  auto policy = make_policy(method, run.models_dir, run.metrics.close_distance_m);
  if (run.safety == "none") return policy;
  packing::SafetyOptions options = run.safety_options;
  options.close_distance_m = run.metrics.close_distance_m;
  // In physics, each choice's settling is predicted in a world of its own before it is made.
  auto predictor = run.physics == "none" ? nullptr : make_simulator(run.physics, run.physics_parameters);
  return std::make_unique<packing::HardSafetyPolicy>(std::move(policy), options, std::move(predictor));
}

void RunConfig::validate() const {
  container.validate();
  if (max_boxes == 0 || max_boxes > 1000) throw_usage("boxes " + std::to_string(max_boxes) + " must be in 1..1000, or auto");
  require_one_of(safety, {"none", "hard"}, "safety mode");
  if (safety == "hard") {
    packing::SafetyOptions options = safety_options;
    options.close_distance_m = metrics.close_distance_m;
    options.validate();
  }
  if (sequence_length == 0 || sequence_length > 100000) {
    throw_usage("sequence length " + std::to_string(sequence_length) + " must be in 1..100000");
  }
  if (episode.buffer_size == 0 || episode.buffer_size > 100) {
    throw_usage("buffer size " + std::to_string(episode.buffer_size) + " must be in 1..100");
  }
  if (!(metrics.close_distance_m >= 0) || !std::isfinite(metrics.close_distance_m)) {
    throw_usage("close distance " + std::to_string(metrics.close_distance_m) + " m must be >= 0");
  }
  make_simulator(physics, physics_parameters);
}

std::uint64_t sequence_seed(std::uint64_t seed, std::size_t index) { return Rng::derive_seed(seed, index); }

std::vector<std::size_t> make_run_sequence(const catalog::Catalog& catalog, const RunConfig& config, std::size_t index) {
  Rng rng(sequence_seed(config.seed, index));
  return packing::make_sequence(catalog.subset_indices(config.subset), config.sequence_length, rng);
}

namespace {

// Objects of the subset that fit the empty container in some orientation; an error when none
// does, since every sequence would end before it starts.
void check_objects_fit(const packing::PackingModel& model, const std::string& subset) {
  const auto& c = model.config();
  for (std::size_t index : model.indices()) {
    for (const auto& o : model.object(index).orientations) {
      if (o.maps.nx <= c.nx() && o.maps.ny <= c.ny() && static_cast<double>(o.maps.height_m) <= c.height_m + 1e-5) return;
    }
  }
  throw_usage(fmt::format("container {:.1f} x {:.1f} x {:.1f} cm", c.width_m * 100, c.length_m * 100, c.height_m * 100) + " is too small for every object of subset '" + subset + "'");
}

}  // namespace

MethodSummary summarise_method(const std::string& name, std::vector<packing::SequenceMetrics> rows) {
  MethodSummary s;
  s.name = name;
  double pressure = 0, contact = 0, decision_total = 0, settle_total = 0;
  long decisions = 0, settles = 0;
  double audited = 0, avoidable = 0, forced = 0, forced_only = 0, closed_total = 0;
  std::size_t ok = 0, closed_count = 0;
  s.boxes_used = 0;
  for (const auto& m : rows) {
    s.compactness += m.compactness;
    s.objects_packed += m.objects_packed;
    s.close_avoidance_pairs += m.close_avoidance_pairs;
    ok += m.avoidance_ok ? 1 : 0;
    if (!std::isnan(m.pressure_fragile_kg)) {
      pressure += m.pressure_fragile_kg;
      contact += std::isnan(m.pressure_fragile_contact_kg) ? 0.0 : m.pressure_fragile_contact_kg;
      ++s.sequences_with_fragile;
    }
    s.fallen += m.fallen;
    s.moved += m.moved;
    s.set_aside += static_cast<double>(m.set_aside_ids.size());
    s.boxes_used += m.boxes_used;
    if (!std::isnan(m.compactness_closed)) {
      closed_total += m.compactness_closed;
      ++closed_count;
    }
    if (m.unsafe_avoidable >= 0) {
      audited += 1;
      avoidable += m.unsafe_avoidable;
      forced += m.unsafe_forced;
      forced_only += !m.avoidance_ok && m.unsafe_avoidable == 0 && m.unsafe_forced > 0 ? 1 : 0;  // physics can fail a sequence with neither
    }
    decision_total += m.decision_ms * m.decisions;
    decisions += m.decisions;
    settle_total += m.settle_ms * m.settles;
    settles += m.settles;
  }
  const auto n = static_cast<double>(std::max<std::size_t>(rows.size(), 1));
  for (const auto& m : rows) {
    if (s.avoidance_by_rule.size() < m.close_pairs_by_rule.size()) s.avoidance_by_rule.resize(m.close_pairs_by_rule.size(), 0.0);
    for (std::size_t r = 0; r < m.close_pairs_by_rule.size(); ++r) s.avoidance_by_rule[r] += m.close_pairs_by_rule[r] == 0 ? 1.0 : 0.0;
  }
  for (auto& share : s.avoidance_by_rule) share /= n;
  s.compactness /= n;
  s.objects_packed /= n;
  s.close_avoidance_pairs /= n;
  s.avoidance_accuracy = static_cast<double>(ok) / n;
  s.pressure_fragile_kg = s.sequences_with_fragile > 0 ? pressure / static_cast<double>(s.sequences_with_fragile) : 0.0;
  s.pressure_fragile_contact_kg = s.sequences_with_fragile > 0 ? contact / static_cast<double>(s.sequences_with_fragile) : 0.0;
  s.fallen /= n;
  s.moved /= n;
  s.set_aside /= n;
  s.boxes_used = rows.empty() ? 1.0 : s.boxes_used / n;
  if (closed_count > 0) s.compactness_closed = closed_total / static_cast<double>(closed_count);
  s.decision_ms = decisions > 0 ? decision_total / static_cast<double>(decisions) : 0.0;
  s.settle_ms = settles > 0 ? settle_total / static_cast<double>(settles) : 0.0;
  if (audited > 0) {
    s.unsafe_avoidable = avoidable / audited;
    s.unsafe_forced = forced / audited;
    s.failed_forced_only = forced_only / audited;
  }
  s.per_sequence = std::move(rows);
  return s;
}

namespace {

json nan_to_null(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

// In hard safety, the objects the episode ended with in the buffer for want of a safe place.
// With several boxes, an object is set aside when it had an unsafe placement in some box; every
// box's state shows the same final buffer.
void record_set_aside(const catalog::Catalog& catalog, const packing::PackingModel& model, const RunConfig& run,
                      const std::vector<packing::EpisodeResult>& boxes, packing::SequenceMetrics& metrics) {
  if (run.safety != "hard" || boxes.empty()) return;
  std::vector<char> aside(boxes.front().final_state.buffer().size(), 0);
  for (const auto& box : boxes) {
    for (const std::size_t slot : packing::unsafe_only_slots(model, box.final_state, run.metrics.close_distance_m + run.safety_options.margin_m)) {
      aside[slot] = 1;
    }
  }
  for (std::size_t slot = 0; slot < aside.size(); ++slot) {
    if (aside[slot]) metrics.set_aside_ids.push_back(catalog.objects()[boxes.front().final_state.buffer()[slot].object].id);
  }
}

// Packs one sequence with one method, in one box or several; returns the boxes' results.
std::vector<packing::EpisodeResult> pack_sequence(const packing::PackingModel& model, const std::vector<std::size_t>& sequence,
                                                  const std::string& method, const RunConfig& run, packing::Policy& policy,
                                                  packing::Simulator& simulator, const packing::DecisionInspector& inspect,
                                                  packing::SequenceMetrics& metrics) {
  if (!run.several_boxes()) {
    std::vector<packing::EpisodeResult> one;
    one.push_back(packing::run_episode(model, sequence, policy, simulator, run.episode, inspect));
    metrics = packing::compute_metrics(model, one.front(), run.metrics);
    return one;
  }
  packing::BoxesConfig boxes;
  boxes.buffer_size = run.episode.buffer_size;
  boxes.max_boxes = run.max_boxes;
  boxes.open_when_needed = run.boxes_auto;
  boxes.assignment = run.box_assignment;
  auto result = packing::run_boxes(
      model, sequence, [&] { return make_run_policy(method, run); },
      [&] { return make_simulator(run.physics, run.physics_parameters); }, boxes);
  metrics = packing::compute_box_metrics(model, result, run.metrics);
  return std::move(result.boxes);
}

// Final poses of every placed object, for replay.
json poses_json(const catalog::Catalog& catalog, const packing::PackingState& state) {
  json out = json::array();
  for (const auto& p : state.placed()) {
    json entry = packing::pose_json(p.pose);
    entry["object"] = catalog.objects()[p.placement.object].id;
    entry["inside"] = p.inside;
    out.push_back(entry);
  }
  return out;
}

// The container as models record it, plus the candidate height step the run planned with.
json container_json(const packing::ContainerConfig& container) {
  json j = packing::to_json(container);
  j["z_step_m"] = container.z_step();
  return j;
}

json run_config_json(const RunConfig& c) {
  return {{"subset", c.subset},
          {"sequence_length", c.sequence_length},
          {"seed", c.seed},
          {"physics", c.physics},
          {"friction", c.physics_parameters.friction},
          {"restitution", c.physics_parameters.restitution},
          {"settle", c.physics_parameters.settle},
          {"buffer_size", c.episode.buffer_size},
          {"safety", c.safety},
          {"lookahead_depth", c.safety_options.lookahead_depth},
          {"lookahead_width", c.safety_options.lookahead_width},
          {"safety_margin_m", c.safety_options.margin_m},
          {"rules", packing::rules_json(c.rules)},
          {"rules_file", c.rules_file},
          {"boxes", c.boxes_auto ? json("auto") : json(c.max_boxes)},
          {"box_assignment", c.box_assignment == packing::BoxAssignment::kFirstBox ? "first" : "hungarian"},
          {"close_distance_m", c.metrics.close_distance_m},
          {"contact_tolerance_m", c.metrics.contact_tolerance_m},
          {"container", container_json(c.container)}};
}

}  // namespace

json machine_json() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return {{"host", host}, {"cores", std::thread::hardware_concurrency()}, {"compiler", "g++ " __VERSION__}};
}

namespace {

// What a shared evaluation starts from: rank 0's known (method, sequence) metrics, broadcast so
// that every rank splits the same remaining work.
using KnownRows = std::vector<std::vector<std::optional<packing::SequenceMetrics>>>;

KnownRows known_rows(const EvalConfig& config, const EvalHooks& hooks, Communicator* job) {
  KnownRows known(config.methods.size(), std::vector<std::optional<packing::SequenceMetrics>>(config.sequences));
  std::string message;
  if (!job || job->rank() == 0) {
    json rows = json::array();
    for (std::size_t i = 0; hooks.known && i < config.sequences; ++i) {
      for (std::size_t m = 0; m < config.methods.size(); ++m) {
        known[m][i] = hooks.known(m, i);
        if (job && known[m][i]) rows.push_back({{"method", m}, {"sequence", i}, {"metrics", metrics_json(*known[m][i])}});
      }
    }
    if (!job) return known;
    message = rows.dump();
  }
  job->broadcast(message, 0);
  if (job->rank() == 0) return known;
  for (const auto& row : json::parse(message)) {
    known[row["method"].get<std::size_t>()][row["sequence"].get<std::size_t>()] = metrics_from_json(row["metrics"], "rank 0's known rows");
  }
  return known;
}

}  // namespace

EvalReport run_evaluation(const catalog::Catalog& catalog, const EvalConfig& config, const EvalHooks& hooks) {
  config.run.validate();
  if (config.methods.empty()) throw_usage("no methods given");
  if (config.sequences == 0) throw_usage("number of sequences must be at least 1");
  if (config.audit_avoidance && config.run.several_boxes()) throw_usage("--audit-avoidance audits one box: leave out --boxes");
  for (const auto& m : config.methods) make_run_policy(m, config.run);  // reject unknown names before any work
  const auto start = std::chrono::steady_clock::now();
  const auto model = make_run_model(catalog, config.run, config.workers);
  Communicator* job = config.communicator != nullptr && config.communicator->world() > 1 ? config.communicator : nullptr;

  EvalReport report;
  report.config = config;
  for (std::size_t i = 0; i < config.sequences; ++i) report.sequence_seeds.push_back(sequence_seed(config.run.seed, i));
  const KnownRows known = known_rows(config, hooks, job);
  // The sequences with an episode left to run. In a job, every rank's workers take the next of
  // them from one shared counter, so that no rank idles while another has several left.
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < config.sequences; ++i) {
    if (std::any_of(known.begin(), known.end(), [&](const auto& rows) { return !rows[i]; })) todo.push_back(i);
  }
  const std::unique_ptr<SharedCounter> next_sequence = job ? job->shared_counter() : nullptr;
  const std::size_t workers = std::max<std::size_t>(std::min(resolve_workers(config.workers), todo.size()), 1);
  // One policy and simulator per worker and method: they keep scratch between episodes.
  std::vector<std::vector<std::unique_ptr<packing::Policy>>> policies(workers);
  std::vector<std::unique_ptr<packing::Simulator>> simulators(workers);
  for (std::size_t w = 0; w < workers; ++w) {
    for (const auto& m : config.methods) policies[w].push_back(make_run_policy(m, config.run));
    simulators[w] = make_simulator(config.run.physics, config.run.physics_parameters);
  }
  std::vector<std::vector<packing::SequenceMetrics>> rows(config.methods.size(),
                                                          std::vector<packing::SequenceMetrics>(config.sequences));
  for (std::size_t m = 0; m < config.methods.size(); ++m) {
    for (std::size_t i = 0; i < config.sequences; ++i) {
      if (known[m][i]) rows[m][i] = *known[m][i];
    }
  }
  const bool physics = config.run.physics != "none";
  std::vector<std::vector<json>> poses(config.methods.size(), std::vector<json>(physics ? config.sequences : 0));
  ProgressBar bar(todo.size() * config.methods.size(), job ? "eval sequences x methods (this rank's part)" : "eval sequences x methods",
                  config.progress && ProgressBar::stderr_is_terminal());
  std::mutex finished_mutex;
  json ran = json::array();  // a shared evaluation's episodes of this rank, for the others
  const auto run_sequence = [&](std::size_t i, std::size_t w) {
    std::optional<std::vector<std::size_t>> sequence;
    for (std::size_t m = 0; m < config.methods.size(); ++m) {
      if (known[m][i]) {
        bar.tick();
        continue;
      }
      if (job) job->check();
      if (!sequence) sequence = make_run_sequence(catalog, config.run, i);
      packing::AvoidanceAudit audit(config.run.metrics.close_distance_m);
      packing::DecisionInspector inspect;
      if (config.audit_avoidance || job) {
        // A lost rank stops a long episode within a decision, not at its end.
        inspect = [&](const packing::PackingState& state, const packing::Decision& d) {
          if (job) job->check();
          if (config.audit_avoidance) audit.record(*model, state, d);
        };
      }
      const auto boxes = pack_sequence(*model, *sequence, config.methods[m], config.run, *policies[w][m], *simulators[w], inspect, rows[m][i]);
      record_set_aside(catalog, *model, config.run, boxes, rows[m][i]);
      if (config.audit_avoidance) {
        rows[m][i].unsafe_avoidable = audit.avoidable();
        rows[m][i].unsafe_forced = audit.forced();
      }
      if (physics) {
        poses[m][i] = json::array();
        for (std::size_t b = 0; b < boxes.size(); ++b) {
          for (auto pose : poses_json(catalog, boxes[b].final_state)) {
            if (boxes.size() > 1) pose["box"] = b;
            poses[m][i].push_back(std::move(pose));
          }
        }
      }
      {
        std::lock_guard lock(finished_mutex);
        if (job) ran.push_back({{"method", m}, {"sequence", i}, {"metrics", metrics_json(rows[m][i])}, {"poses", physics ? poses[m][i] : json()}});
        // Rank 0 records its own episodes as they finish, so that a lost job keeps them.
        if ((!job || job->rank() == 0) && hooks.finished) hooks.finished(m, i, rows[m][i]);
      }
      bar.tick();
    }
  };
  if (job) {
    parallel_for(workers, workers, [&](std::size_t, std::size_t w) {
      for (std::uint64_t k; (k = next_sequence->fetch_add(1)) < todo.size();) run_sequence(todo[k], w);
    });
  } else {
    parallel_for(todo.size(), workers, [&](std::size_t k, std::size_t w) { run_sequence(todo[k], w); });
  }
  bar.finish();
  if (job) {
    // Every rank's episodes, on every rank; rank 0 records the other ranks' in sequence order.
    const bool records = job->rank() == 0 && hooks.finished;
    std::vector<std::pair<std::size_t, std::size_t>> gathered;
    const auto cbor = json::to_cbor(ran);
    const auto messages = job->all_gather(std::string(cbor.begin(), cbor.end()));
    for (std::size_t r = 0; r < messages.size(); ++r) {
      const std::string source = "rank " + std::to_string(r) + "'s episodes";
      for (const auto& episode : json::from_cbor(messages[r])) {
        const auto m = episode["method"].get<std::size_t>(), i = episode["sequence"].get<std::size_t>();
        rows[m][i] = metrics_from_json(episode["metrics"], source);
        if (physics) poses[m][i] = episode["poses"];
        if (records && r != 0) gathered.emplace_back(i, m);
      }
    }
    std::sort(gathered.begin(), gathered.end());
    for (const auto& [i, m] : gathered) hooks.finished(m, i, rows[m][i]);
  }
  for (std::size_t m = 0; m < config.methods.size(); ++m) {
    report.methods.push_back(summarise_method(policies[0][m]->name(), std::move(rows[m])));
    report.methods.back().settled_poses = std::move(poses[m]);
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

json metrics_json(const packing::SequenceMetrics& m) {
  json j = {{"compactness", m.compactness},
          {"objects_packed", m.objects_packed},
          {"sequence_length", m.sequence_length},
          {"close_pairs", m.close_pairs},
          {"close_avoidance_pairs", m.close_avoidance_pairs},
          {"close_pairs_by_rule", m.close_pairs_by_rule},
          {"avoidance_ok", m.avoidance_ok},
          {"fragile_packed", m.fragile_packed},
          {"pressure_fragile_kg", nan_to_null(m.pressure_fragile_kg)},
          {"max_load_fragile_kg", m.max_load_fragile_kg},
          {"pressure_fragile_contact_kg", nan_to_null(m.pressure_fragile_contact_kg)},
          {"decision_ms", m.decision_ms},
          {"decisions", m.decisions},
          {"settle_ms", m.settle_ms},
          {"settles", m.settles},
          {"fallen", m.fallen},
          {"moved", m.moved},
          {"set_aside", m.set_aside_ids.size()},
          {"set_aside_ids", m.set_aside_ids},
          {"boxes_used", m.boxes_used}};
  if (!m.boxes.empty()) {
    j["compactness_closed"] = nan_to_null(m.compactness_closed);
    json boxes = json::array();
    for (const auto& b : m.boxes) {
      boxes.push_back({{"compactness", b.compactness},
                       {"objects_packed", b.objects_packed},
                       {"close_avoidance_pairs", b.close_avoidance_pairs},
                       {"avoidance_ok", b.avoidance_ok},
                       {"pressure_fragile_kg", nan_to_null(b.pressure_fragile_kg)}});
    }
    j["boxes"] = boxes;
  }
  if (m.unsafe_avoidable >= 0) {
    j["unsafe_avoidable"] = m.unsafe_avoidable;
    j["unsafe_forced"] = m.unsafe_forced;
  }
  return j;
}

packing::SequenceMetrics metrics_from_json(const json& j, const std::string& source) {
  const auto number = [&](const char* key) {
    const auto& v = json_member(j, key, source, "metrics");
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();  // NaN is written as null
    if (!v.is_number()) throw_input(source, std::string("field 'metrics.") + key + "' is not a number: " + v.dump());
    return v.get<double>();
  };
  const auto count = [&](const char* key) { return static_cast<int>(number(key)); };
  packing::SequenceMetrics m;
  m.compactness = number("compactness");
  m.objects_packed = count("objects_packed");
  m.sequence_length = count("sequence_length");
  m.close_pairs = count("close_pairs");
  m.close_avoidance_pairs = count("close_avoidance_pairs");
  const auto& ok = json_member(j, "avoidance_ok", source, "metrics");
  if (!ok.is_boolean()) throw_input(source, "field 'metrics.avoidance_ok' is not true or false: " + ok.dump());
  m.avoidance_ok = ok.get<bool>();
  m.fragile_packed = count("fragile_packed");
  m.pressure_fragile_kg = number("pressure_fragile_kg");
  m.max_load_fragile_kg = number("max_load_fragile_kg");
  m.pressure_fragile_contact_kg = number("pressure_fragile_contact_kg");
  m.decision_ms = number("decision_ms");
  m.decisions = count("decisions");
  if (j.contains("settles")) {  // rows written before settle times were recorded have neither
    m.settle_ms = number("settle_ms");
    m.settles = count("settles");
  }
  m.fallen = count("fallen");
  m.moved = count("moved");
  if (j.contains("close_pairs_by_rule")) {  // rows written before the rules have none
    const auto& counts = j["close_pairs_by_rule"];
    if (!counts.is_array() || std::any_of(counts.begin(), counts.end(), [](const json& v) { return !v.is_number_integer(); })) {
      throw_input(source, "field 'metrics.close_pairs_by_rule' is not an array of counts: " + counts.dump());
    }
    m.close_pairs_by_rule = counts.get<std::vector<int>>();
  }
  if (j.contains("boxes_used")) m.boxes_used = count("boxes_used");
  if (j.contains("compactness_closed")) m.compactness_closed = number("compactness_closed");
  if (j.contains("boxes")) {
    const auto& boxes = j["boxes"];
    if (!boxes.is_array()) throw_input(source, "field 'metrics.boxes' is not an array: " + boxes.dump());
    for (const auto& b : boxes) {
      const auto box_number = [&](const char* key) {
        const auto& v = json_member(b, key, source, "metrics.boxes[]");
        if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
        if (!v.is_number()) throw_input(source, std::string("field 'metrics.boxes[].") + key + "' is not a number: " + v.dump());
        return v.get<double>();
      };
      const auto& ok_box = json_member(b, "avoidance_ok", source, "metrics.boxes[]");
      if (!ok_box.is_boolean()) throw_input(source, "field 'metrics.boxes[].avoidance_ok' is not true or false: " + ok_box.dump());
      m.boxes.push_back({box_number("compactness"), static_cast<int>(box_number("objects_packed")),
                         static_cast<int>(box_number("close_avoidance_pairs")), ok_box.get<bool>(), box_number("pressure_fragile_kg")});
    }
  }
  if (j.contains("set_aside_ids")) {  // rows written before hard safety have none
    const auto& ids = j["set_aside_ids"];
    if (!ids.is_array() || std::any_of(ids.begin(), ids.end(), [](const json& v) { return !v.is_string(); })) {
      throw_input(source, "field 'metrics.set_aside_ids' is not an array of ids: " + ids.dump());
    }
    m.set_aside_ids = ids.get<std::vector<std::string>>();
  }
  if (j.contains("unsafe_avoidable")) {  // written by audited runs only
    m.unsafe_avoidable = count("unsafe_avoidable");
    m.unsafe_forced = count("unsafe_forced");
  }
  return m;
}

json report_json(const EvalReport& report) {
  json methods = json::object();
  for (const auto& s : report.methods) {
    json rows = json::array();
    for (std::size_t i = 0; i < s.per_sequence.size(); ++i) {
      json row = metrics_json(s.per_sequence[i]);
      row["index"] = i;
      if (i < s.settled_poses.size()) row["settled_poses"] = s.settled_poses[i];
      rows.push_back(row);
    }
    methods[s.name] = {{"compactness", s.compactness},
                       {"avoidance_accuracy", s.avoidance_accuracy},
                       {"pressure_fragile_kg", s.pressure_fragile_kg},
                       {"objects_packed", s.objects_packed},
                       {"decision_ms", s.decision_ms},
                       {"close_avoidance_pairs", s.close_avoidance_pairs},
                       {"sequences_with_fragile", s.sequences_with_fragile},
                       {"fallen", s.fallen},
                       {"moved", s.moved},
                       {"pressure_fragile_contact_kg", s.pressure_fragile_contact_kg},
                       {"set_aside", s.set_aside},
                       {"boxes_used", s.boxes_used},
                       {"compactness_closed", nan_to_null(s.compactness_closed)},
                       {"sequences", rows}};
    json by_rule = json::object();
    const auto& rules = report.config.run.rules.avoid;
    for (std::size_t r = 0; r < std::min(rules.size(), s.avoidance_by_rule.size()); ++r) by_rule[rules[r].name] = s.avoidance_by_rule[r];
    methods[s.name]["avoidance_by_rule"] = by_rule;
    if (report.config.run.physics != "none") methods[s.name]["settle_ms"] = s.settle_ms;
    if (!std::isnan(s.unsafe_avoidable)) {
      methods[s.name]["unsafe_avoidable"] = s.unsafe_avoidable;
      methods[s.name]["unsafe_forced"] = s.unsafe_forced;
      methods[s.name]["failed_forced_only"] = s.failed_forced_only;
    }
  }
  json seeds = json::array();
  for (std::size_t i = 0; i < report.sequence_seeds.size(); ++i) seeds.push_back({{"index", i}, {"seed", report.sequence_seeds[i]}});
  return {{"format", "opapack-eval-report"},
          {"version", 1},
          {"opapack_version", version()},
          {"commit", git_commit()},
          {"seed", report.config.run.seed},
          {"sequences", report.config.sequences},
          {"methods_order", report.config.methods},
          {"config", run_config_json(report.config.run)},
          {"machine", machine_json()},
          {"units", {{"pressure_fragile_kg", "kg"}, {"decision_ms", "ms"}, {"settle_ms", "ms"}, {"compactness", "fraction of container volume"}}},
          {"sequence_seeds", seeds},
          {"methods", methods}};
}

std::string format_table(const EvalReport& report) {
  const bool physics = report.config.run.physics != "none";
  std::string out;
  out += fmt::format("{:<10} {:>12} {:>12} {:>16} {:>10} {:>14}", "method", "compactness", "avoid. acc.", "press. frag (kg)", "packed",
                     "decision (ms)");
  if (physics) out += fmt::format(" {:>8} {:>8} {:>18} {:>11}", "fallen", "moved", "contact frag (kg)", "settle (ms)");
  if (report.config.audit_avoidance) out += fmt::format(" {:>16} {:>13} {:>18}", "unsafe avoidable", "unsafe forced", "failed forced only");
  const bool hard = report.config.run.safety == "hard";
  const bool boxes = report.config.run.several_boxes();
  if (hard) out += "  set aside";
  if (boxes) out += "  boxes  compact. closed";
  out += "\n";
  for (const auto& s : report.methods) {
    out += fmt::format("{:<10} {:12.3f} {:11.2f}% {:16.2f} {:10.1f} {:14.3f}", s.name, s.compactness, 100 * s.avoidance_accuracy,
                       s.pressure_fragile_kg, s.objects_packed, s.decision_ms);
    if (physics) out += fmt::format(" {:8.2f} {:8.2f} {:18.2f} {:11.2f}", s.fallen, s.moved, s.pressure_fragile_contact_kg, s.settle_ms);
    if (report.config.audit_avoidance) {
      out += fmt::format(" {:16.2f} {:13.2f} {:17.2f}%", s.unsafe_avoidable, s.unsafe_forced, 100 * s.failed_forced_only);
    }
    if (hard) out += fmt::format(" {:10.2f}", s.set_aside);
    if (boxes) out += fmt::format(" {:6.2f} {:16.3f}", s.boxes_used, s.compactness_closed);
    out += "\n";
  }
  return out;
}

std::shared_ptr<const packing::PackingModel> make_run_model(const catalog::Catalog& catalog, const RunConfig& config, std::size_t workers) {
  config.validate();
  auto model = std::make_shared<const packing::PackingModel>(catalog, config.container, catalog.subset_indices(config.subset), workers,
                                                             config.cache_dir, config.rules);
  check_objects_fit(*model, config.subset);
  return model;
}

PackResult run_pack(const catalog::Catalog& catalog, const RunConfig& config, const std::string& method) {
  config.validate();
  auto policy = make_run_policy(method, config);
  auto simulator = make_simulator(config.physics, config.physics_parameters);
  auto model = make_run_model(catalog, config);
  auto sequence = make_run_sequence(catalog, config, 0);
  packing::SequenceMetrics metrics;
  auto boxes = pack_sequence(*model, sequence, method, config, *policy, *simulator, {}, metrics);
  record_set_aside(catalog, *model, config, boxes, metrics);
  auto first = boxes.front();
  return PackResult{config, method, std::move(model), std::move(sequence), std::move(first), std::move(boxes), metrics};
}

json pack_json(const catalog::Catalog& catalog, const PackResult& result) {
  json placements = json::array();
  const double cell = result.config.container.cell_m;
  for (std::size_t box = 0; box < result.boxes.size(); ++box) {
    for (const auto& placed : result.boxes[box].final_state.placed()) {
      const auto& p = placed.placement;
      const auto& object = catalog.objects()[p.object];
      const auto& orientation = result.model->object(p.object).orientations[static_cast<std::size_t>(p.orientation)];
      placements.push_back({{"object", object.id},
                            {"name", object.name},
                            {"orientation", p.orientation},
                            {"stable_pose", orientation.pose},
                            {"yaw_deg", orientation.yaw * 45},
                            {"cell", {p.x, p.y}},
                            {"position_m", {p.x * cell, p.y * cell, static_cast<double>(p.z_m)}},
                            {"z_m", static_cast<double>(p.z_m)},
                            {"pose", packing::pose_json(placed.pose)},
                            {"inside", placed.inside}});
      if (result.config.several_boxes()) placements.back()["box"] = box;
    }
  }
  json sequence = json::array();
  for (std::size_t index : result.sequence) sequence.push_back(catalog.objects()[index].id);
  json out = {{"format", "opapack-pack-result"},
              {"version", 1},
              {"opapack_version", version()},
              {"commit", git_commit()},
              {"method", result.method},
              {"seed", result.config.seed},
              {"config", run_config_json(result.config)},
              {"sequence", sequence},
              {"placements", placements},
              {"ended_by_no_fit", result.episode.ended_by_no_fit},
              {"metrics", metrics_json(result.metrics)}};
  return out;
}

}  // namespace opapack::eval
