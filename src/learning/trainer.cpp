#include "opapack/learning/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "model_file.hpp"
#include "threads.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/core/version.hpp"
#include "opapack/learning/replay.hpp"
#include "opapack/learning/reward.hpp"
#include "opapack/learning/training_log.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/packing/model.hpp"
#include "opapack/packing/safety.hpp"
#include "opapack/packing/simulator.hpp"
#include "opapack/sim/bullet_simulator.hpp"

namespace opapack::learning {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint64_t kSequenceStream = 0x5e9ULL << 40;
constexpr std::uint64_t kExploreStream = 0xe4bULL << 40;
constexpr std::uint64_t kLearnerStream = 0x1ea7ULL << 40;
constexpr std::uint64_t kPhysicsStream = 0xb17ULL << 40;
constexpr std::uint64_t kRankStream = 0x4a4cULL << 40;  // a distributed job's ranks other than 0
constexpr std::uint64_t kTeacherStream = 0x7eaULL << 40;
constexpr std::size_t kRecentEpisodes = 100;

/// A buffer observation kept in the replay memory: maps quantised to 16 bits of [0, 1].
struct StoredState {
  std::uint64_t id = 0;
  std::size_t slots = 0, count = 0;
  std::vector<std::uint16_t> maps;
  std::vector<int> object_rows;
  std::vector<std::uint8_t> fits;
  std::vector<float> summary;

  void store(std::uint64_t state_id, const BufferObservation& o) {
    id = state_id;
    slots = o.slots;
    count = o.count;
    maps.resize(o.maps.size());
    for (std::size_t k = 0; k < o.maps.size(); ++k) {
      maps[k] = static_cast<std::uint16_t>(std::lround(std::clamp(o.maps[k], 0.0f, 1.0f) * 65535.0f));
    }
    object_rows = o.object_rows;
    fits = o.fits;
    summary = o.summary;
  }
  void restore(BufferObservation& o) const {
    o.slots = slots;
    o.count = count;
    o.maps.resize(maps.size());
    for (std::size_t k = 0; k < maps.size(); ++k) o.maps[k] = static_cast<float>(maps[k]) / 65535.0f;
    o.object_rows = object_rows;
    o.fits = fits;
    o.summary = summary;
  }
};

struct Transition {
  std::uint64_t state = 0;
  std::size_t slot = 0;
  CandidateObservation candidates;  // placements dropped, features kept
  std::size_t action = 0;
  double reward = 0;  // the n-step return
  bool terminal = true;
  std::uint64_t next_state = 0;
  double discount = 0;
  // The teacher's choice in this state, for the large-margin loss: its object slot (-1: none) and
  // its placement's index among `candidates` (-1: none, or the learner chose another object).
  int expert_slot = -1, expert_action = -1;
};

struct PendingStep {
  std::uint64_t state = 0;
  std::size_t slot = 0, action = 0;
  CandidateObservation candidates;
  double reward = 0;
  int expert_slot = -1, expert_action = -1;  // as in Transition
};

struct EpisodeStats {
  double reward = 0, compactness = 0;
  bool avoidance_ok = true;
  int fragile_loaded = 0;
};

struct Env {
  std::unique_ptr<packing::PackingState> state;
  std::unique_ptr<packing::Simulator> simulator;
  std::unique_ptr<Observer> observer;
  Rng explore{0};
  BufferObservation observation;
  CandidateObservation candidates;
  std::uint64_t state_id = 0;
  std::size_t slot = 0, action = 0;
  std::deque<PendingStep> pending;
  EpisodeStats stats;
  AvoidancePairs pairs;
  StepReward last_reward;
  bool done = false;
  std::unique_ptr<packing::Policy> teacher;  ///< null without a teacher
  bool taught = false;   ///< the teacher plays on in this episode
  bool teacher_episode = false;  ///< the teacher played this episode from its start
  bool expert = false;   ///< this step's choice is the teacher's
  /// The teacher's choice where the learner plays and the teacher labels (DAgger): its slot
  /// (-1: no label) and placement; its index among the learner's candidates, or -1.
  int label_slot = -1, label_action = -1;
  packing::Placement label_placement;
};

double epsilon_at(const TrainConfig& c, std::uint64_t steps) {
  if (c.epsilon_decay_steps == 0) return c.epsilon_end;
  const double t = std::min(1.0, static_cast<double>(steps) / static_cast<double>(c.epsilon_decay_steps));
  return c.epsilon_start + t * (c.epsilon_end - c.epsilon_start);
}

void copy_parameters(OpaNet& from, OpaNet& to) {
  torch::NoGradGuard guard;
  auto source = from->parameters();
  auto target = to->parameters();
  for (std::size_t i = 0; i < source.size(); ++i) target[i].copy_(source[i]);
}

std::string format_duration(double seconds) {
  const auto s = static_cast<long>(std::max(0.0, seconds));
  return fmt::format("{}h{:02}m{:02}s", s / 3600, (s / 60) % 60, s % 60);
}

}  // namespace

void TrainConfig::validate() const {
  learned_method(method);
  if (out.empty()) throw_usage("train: --out is required");
  if (!(hours > 0) || !std::isfinite(hours)) throw_usage("train: --hours " + std::to_string(hours) + " must be positive");
  sim::make_simulator(physics);  // rejects an unknown mode before any work
  randomization.validate();
  if (randomization.varies() && physics == "none") throw_usage("train: physics randomisation needs --physics bullet");
  if (envs == 0 || envs > 256) throw_usage("train: envs " + std::to_string(envs) + " is outside 1..256");
  if (batch_size == 0) throw_usage("train: batch size must be at least 1");
  if (!(learning_rate > 0 && learning_rate < 1)) throw_usage("train: learning rate " + std::to_string(learning_rate) + " is outside (0, 1)");
  if (!(gamma > 0 && gamma <= 1)) throw_usage("train: gamma " + std::to_string(gamma) + " is outside (0, 1]");
  if (n_step < 1 || n_step > 50) throw_usage("train: n_step " + std::to_string(n_step) + " is outside 1..50");
  if (replay_capacity < batch_size) throw_usage("train: replay capacity " + std::to_string(replay_capacity) + " is below the batch size");
  if (warmup < batch_size) throw_usage("train: warmup " + std::to_string(warmup) + " is below the batch size");
  if (sequence_length == 0 || buffer_size == 0) throw_usage("train: sequence length and buffer size must be at least 1");
  if (!(epsilon_start >= 0 && epsilon_start <= 1) || !(epsilon_end >= 0 && epsilon_end <= 1)) {
    throw_usage("train: epsilon start " + std::to_string(epsilon_start) + " and end " + std::to_string(epsilon_end) +
                " must lie in [0, 1]");
  }
  if (!(teacher_margin_m >= 0 && teacher_margin_m <= 0.1)) {
    throw_usage("train: teacher margin " + std::to_string(100 * teacher_margin_m) + " cm is outside 0..10 cm");
  }
  if (!(teacher_share >= 0 && teacher_share <= 1)) throw_usage("train: teacher share " + std::to_string(teacher_share) + " is outside [0, 1]");
  if (teacher_labels && teacher.empty()) throw_usage("train: --teacher-labels needs a --teacher");
  if (teacher_max_fragile_load_kg) {
    if (teacher.empty()) throw_usage("train: --teacher-max-fragile-load-kg needs a --teacher");
    if (!(*teacher_max_fragile_load_kg >= 0) || !std::isfinite(*teacher_max_fragile_load_kg)) {
      throw_usage("train: teacher fragile load limit " + std::to_string(*teacher_max_fragile_load_kg) + " kg must be 0 or more");
    }
  }
  if (!(expert_margin >= 0) || !std::isfinite(expert_margin)) throw_usage("train: expert margin " + std::to_string(expert_margin) + " must be 0 or more");
  if (!(expert_weight >= 0) || !std::isfinite(expert_weight)) throw_usage("train: expert weight " + std::to_string(expert_weight) + " must be 0 or more");
  if (!init_from.empty() && resume) throw_usage("train: --init-from starts a run and --resume continues one; pass only one");
  if (!(checkpoint_minutes > 0)) throw_usage("train: checkpoint interval must be positive");
  if (!std::isfinite(metrics.close_distance_m) || metrics.close_distance_m <= 0) {
    throw_usage("train: close distance " + std::to_string(metrics.close_distance_m) + " m must be positive");
  }
  container.validate();
}

TrainConfig make_train_config(const std::string& method) {
  const LearnedMethod& m = learned_method(method);
  TrainConfig c;
  c.method = m.name;
  c.net = m.net;
  c.reward = m.reward;
  return c;
}

namespace {

struct RunFiles {
  std::filesystem::path checkpoint, model, metrics;
};

RunFiles run_files(const TrainConfig& config) {
  return {config.out / "checkpoint.pt", config.out / "model.pt", config.out / "metrics.csv"};
}

// The constant part of a run, fixed before its first step (after MuJoCo's mjModel).
struct TrainerSetup {
  const TrainConfig& config;
  const packing::PackingModel& model;
  const ObjectTable& table;
  const std::vector<std::size_t>& pool;
  std::size_t workers = 1;
  int nx = 0, ny = 0;
  std::size_t state_capacity = 0;  ///< stored buffer observations: the replay's plus those still pending
  ObserverOptions observer_options;
  double budget_s = 0;
  RunFiles files;
  Communicator* job = nullptr;  ///< a distributed job of more than one rank, else null
  std::size_t rank = 0, world = 1;
  bool writer() const { return rank == 0; }
};

// The mutable part: networks, optimiser, replay memory, environments, counters and clocks
// (after MuJoCo's mjData). The stages below each advance it by one named step.
struct TrainerState {
  explicit TrainerState(const TrainerSetup& setup)
      : online(setup.config.net, setup.nx, setup.ny),
        target(setup.config.net, setup.nx, setup.ny),
        optimizer(online->parameters(), torch::optim::AdamOptions(setup.config.learning_rate)),
        states(setup.state_capacity),
        transitions(setup.config.replay_capacity),
        replay(setup.config.replay_capacity, setup.config.priority_alpha) {}

  OpaNet online, target;
  torch::optim::Adam optimizer;
  TrainSummary summary;
  std::uint64_t labelled_at_log = 0, object_agreements_at_log = 0;  ///< the counts at the last status line
  std::uint64_t next_episode = 0;
  nlohmann::json runs = nlohmann::json::array();  ///< every run that trained this model, resumed ones included
  nlohmann::json started_from;                     ///< the model a run started from (--init-from), else null

  std::vector<StoredState> states;  ///< ring, indexed by state id modulo its size
  std::uint64_t next_state_id = 0;
  std::vector<Transition> transitions;
  PrioritizedReplay replay;
  Rng learner_rng{0};

  std::vector<Env> envs;
  std::deque<EpisodeStats> recent;
  double loss_sum = 0, q_sum = 0;
  std::size_t loss_count = 0;

  Clock::time_point run_start, last_log, last_checkpoint;
  std::uint64_t run_start_env = 0, run_start_learn = 0;
  double elapsed_at_start = 0;

  // A distributed job's agreement on the iteration under way (agree_on_iteration).
  std::uint64_t episodes_this_iteration = 0;
  bool job_go_on = true, job_learn = false, job_log = false, job_checkpoint = false;

  // One iteration's scratch, kept between iterations.
  std::vector<const BufferObservation*> observation_ptr;
  std::vector<const CandidateObservation*> candidate_ptr;
  torch::Tensor object_q, tokens, place_q;

  double elapsed_total() const { return elapsed_at_start + std::chrono::duration<double>(Clock::now() - run_start).count(); }
};

// Nothing a user trained is overwritten: a fresh run needs a folder without a run in it, and a
// resume needs the checkpoint (a shipped model folder has model.pt but no checkpoint).
void refuse_to_overwrite(const TrainConfig& config, const RunFiles& files) {
  if (!config.resume) {
    for (const auto& existing : {files.checkpoint, files.model, files.metrics}) {
      if (std::filesystem::exists(existing)) {
        throw_output(config.out.string(), "already holds a training run (" + existing.filename().string() +
                                              "); pass --resume to continue it or choose another --out");
      }
    }
  } else if (!std::filesystem::exists(files.checkpoint) && std::filesystem::exists(files.model)) {
    throw_output(config.out.string(), "has model.pt but no checkpoint.pt to resume from; choose another --out to train anew");
  }
}

// Checks that a checkpoint belongs to this run, then takes its weights, counters and history.
void resume_from(CheckpointReader& checkpoint, const TrainerSetup& m, TrainerState& s) {
  const auto& config = m.config;
  const nlohmann::json& meta = checkpoint.metadata();
  const std::string source = m.files.checkpoint.string();
  const auto field = [&](const std::string& key) -> const nlohmann::json& { return json_member(meta, key, source, "checkpoint"); };
  const auto counter = [&](const std::string& key) {
    const auto& v = field(key);
    if (!v.is_number_unsigned()) throw_input(source, "field 'checkpoint." + key + "' is not a count: " + v.dump());
    return v.get<std::uint64_t>();
  };
  if (field("method") != config.method) {
    throw_input(source, "method " + field("method").dump() + " differs from --method '" + config.method + "'");
  }
  if (net_config_from_json(field("net"), source) != config.net) throw_input(source, "net configuration differs from this run's");
  // Checkpoints written before d_close was recorded were all trained at the 1 cm default.
  const double trained_close_m = meta.value("close_distance_m", 0.01);
  if (std::abs(trained_close_m - config.metrics.close_distance_m) > 1e-9) {
    throw_input(source, "close distance " + std::to_string(trained_close_m) + " m differs from this run's " +
                            std::to_string(config.metrics.close_distance_m) + " m");
  }
  // The network's maps are of the container's grid: a resume in another container would train a
  // model that no run of either container can use.
  if (meta.contains("container")) {
    const packing::ContainerConfig trained = packing::container_from_json(meta["container"]);
    const packing::ContainerConfig& now = config.container;
    const auto same = [](double a, double b) { return std::abs(a - b) < 1e-9; };
    if (!same(trained.width_m, now.width_m) || !same(trained.length_m, now.length_m) || !same(trained.height_m, now.height_m) ||
        !same(trained.cell_m, now.cell_m)) {
      throw_input(source, fmt::format("was trained in a {:.1f} x {:.1f} x {:.1f} cm container at {:.1f} cm cells; this run's is {:.1f} x {:.1f} x "
                                      "{:.1f} cm at {:.1f} cm (pass the run's own --container-cm and --cell-cm)",
                                      100 * trained.width_m, 100 * trained.length_m, 100 * trained.height_m, 100 * trained.cell_m,
                                      100 * now.width_m, 100 * now.length_m, 100 * now.height_m, 100 * now.cell_m));
    }
  }
  checkpoint.load(s.online, s.target, s.optimizer);
  s.summary.env_steps = counter("env_steps");
  s.summary.learn_steps = counter("learn_steps");
  s.summary.episodes = counter("episodes");
  s.next_episode = counter("next_episode");
  if (!field("elapsed_s").is_number()) throw_input(source, "field 'checkpoint.elapsed_s' is not a number");
  s.summary.elapsed_s = field("elapsed_s").get<double>();
  if (meta.contains("init_from")) s.started_from = meta["init_from"];
  if (meta.contains("runs") && meta["runs"].is_array()) {
    s.runs = meta["runs"];
  } else {  // a checkpoint from before runs were recorded: its last command stands for them
    s.runs.push_back({{"command", meta.value("command", "")}, {"commit", meta.value("commit", "")}, {"from_elapsed_s", 0.0},
                      {"from_env_steps", 0}});
  }
  // Rows logged after the checkpoint describe training that is now lost.
  if (std::filesystem::exists(m.files.metrics)) keep_training_log_until(m.files.metrics, s.summary.elapsed_s);
}

void resume_from_checkpoint(const TrainerSetup& m, TrainerState& s) {
  CheckpointReader checkpoint(m.files.checkpoint);
  json_input_errors(m.files.checkpoint.string(), [&] { resume_from(checkpoint, m, s); });
}

void start_new_run(const TrainerSetup& m, TrainerState& s) {
  const auto& config = m.config;
  if (!config.init_from.empty()) {
    LoadedModel start = load_model(config.init_from);
    try {
      init_from(*s.online, *start.net);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kUsage) throw;
      throw_usage("train: --init-from " + config.init_from.string() + ": " + e.what());
    }
    s.started_from = {{"path", config.init_from.string()}, {"method", start.metadata.method},
                      {"commit", start.metadata.json.value("commit", "")}, {"env_steps", start.metadata.json.value("env_steps", 0)},
                      {"elapsed_s", start.metadata.json.value("elapsed_s", 0.0)}};
  }
  copy_parameters(s.online, s.target);
  std::filesystem::create_directories(config.out);  // only now: a refused start leaves no folder behind
  write_text_file_atomic(m.files.metrics, training_log_header());
}

std::uint64_t store_state(const TrainerSetup& m, TrainerState& s, const BufferObservation& o) {
  const std::uint64_t id = s.next_state_id++;
  s.states[id % m.state_capacity].store(id, o);
  return id;
}

void start_episode(const TrainerSetup& m, TrainerState& s, Env& env) {
  const auto& config = m.config;
  // A sequence whose whole first buffer fits nowhere teaches nothing: draw the next one.
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // Ranks interleave their episode numbers, so that no two ranks play the same sequence.
    const std::uint64_t episode = s.next_episode++ * m.world + m.rank;
    Rng sequence_rng(Rng::derive_seed(config.seed, kSequenceStream + episode));
    env.explore = Rng(Rng::derive_seed(config.seed, kExploreStream + episode));
    env.state = std::make_unique<packing::PackingState>(m.model, packing::make_sequence(m.pool, config.sequence_length, sequence_rng),
                                                        config.buffer_size);
    if (config.randomization.varies()) {  // a world of its own for every episode
      env.simulator = sim::make_simulator(
          config.physics, sim::randomized({}, config.randomization, Rng::derive_seed(config.seed, kPhysicsStream + episode)));
    } else if (!env.simulator) {
      env.simulator = sim::make_simulator(config.physics);
    }
    if (!env.observer) env.observer = std::make_unique<Observer>(m.model, m.table, m.observer_options);
    env.simulator->reset(m.model, *env.state);
    env.observer->reset(*env.state);
    env.observer->observe(*env.state, env.observation);
    env.stats = {};
    env.pairs.reset();
    env.pending.clear();
    env.done = !env.observation.any_fits();
    if (!env.done) {
      // A stream of its own, so that a run without a teacher explores as before.
      env.taught = env.teacher && Rng(Rng::derive_seed(config.seed, kTeacherStream + episode)).uniform01() < config.teacher_share;
      env.teacher_episode = env.taught;
      if (env.taught || (env.teacher && config.teacher_labels)) env.teacher->reset(m.model, *env.state);
      env.state_id = store_state(m, s, env.observation);
      return;
    }
  }
  throw_usage("train: no object of subset '" + config.subset + "' fits the container in 1000 sequences");
}

// The teacher: the model's policy under hard safety's one-step mask (the exact-distance check of
// docs/metrics.md) with a planning margin; in physics it predicts each choice's settling in a
// default world of its own. Measured as an eval (irbpp, 20 sequences of each paper subset in
// physics, seed 777): a 1 cm margin keeps 95.0% of sequences clear at 0.586 compactness, no
// margin 86.7% at 0.588 (docs/learning.md).
std::unique_ptr<packing::Policy> make_teacher(const TrainConfig& config) {
  packing::SafetyOptions safety;
  safety.close_distance_m = config.metrics.close_distance_m;
  safety.lookahead_depth = 1;
  safety.margin_m = config.teacher_margin_m;
  auto predictor = config.physics == "none" ? nullptr : sim::make_simulator(config.physics);
  return std::make_unique<packing::HardSafetyPolicy>(load_policy(config.teacher, "teacher", config.metrics.close_distance_m), safety,
                                                     std::move(predictor));
}

// The index of `placement` (its orientation and cell) among `candidates`, or -1.
int candidate_index(const CandidateObservation& candidates, const packing::Placement& placement) {
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const packing::Placement& p = candidates.placements[i];
    if (p.orientation == placement.orientation && p.x == placement.x && p.y == placement.y) return static_cast<int>(i);
  }
  return -1;
}

// The teacher's choice `d` as the learner's object slot and candidate index. False, and the
// learner plays the rest of the episode, when the teacher has no safe place or its placement is
// none of the learner's candidates.
bool take_teacher_choice(Env& env, const packing::Decision& d) {
  if (d.status == packing::DecisionStatus::kPlace) {
    env.observer->observe_candidates(*env.state, env.observation, d.buffer_slot, env.candidates);
    const int index = candidate_index(env.candidates, d.placement);
    if (index >= 0) {
      env.slot = d.buffer_slot;
      env.action = static_cast<std::size_t>(index);
      env.expert = true;
      env.label_slot = static_cast<int>(d.buffer_slot);
      env.label_action = index;
      return true;
    }
  }
  env.taught = false;
  return false;
}

void start_environments(const TrainerSetup& m, TrainerState& s) {
  s.envs = std::vector<Env>(m.config.envs);
  for (auto& env : s.envs) {
    if (!m.config.teacher.empty()) env.teacher = make_teacher(m.config);
    start_episode(m, s, env);
  }
  if (!m.config.teacher.empty()) set_compute_threads(static_cast<int>(m.workers));  // loading a policy holds torch to one thread
  s.observation_ptr.resize(s.envs.size());
  s.candidate_ptr.resize(s.envs.size());
  s.run_start = s.last_log = s.last_checkpoint = Clock::now();
  s.run_start_env = s.summary.env_steps;
  s.run_start_learn = s.summary.learn_steps;
  s.elapsed_at_start = s.summary.elapsed_s;
}

// Whether a run that has trained for `elapsed_s` in total may go on.
bool within_budget(const TrainerSetup& m, const TrainerState& s, double elapsed_s) {
  return elapsed_s < m.budget_s && (m.config.max_env_steps == 0 || s.summary.env_steps < m.config.max_env_steps);
}

bool budget_left(const TrainerSetup& m, const TrainerState& s) { return within_budget(m, s, s.elapsed_total()); }

// Stage 1: the objects' Q-values, one batched forward over every environment.
void score_objects(const TrainerSetup& m, TrainerState& s) {
  for (std::size_t e = 0; e < s.envs.size(); ++e) s.observation_ptr[e] = &s.envs[e].observation;
  c10::InferenceMode guard;
  const auto out = s.online->objects(make_object_batch(m.table, s.observation_ptr, m.nx, m.ny));
  s.object_q = out.q.contiguous();
  s.tokens = out.tokens.contiguous();
}

// Stage 2: each environment picks an object (epsilon-greedy among those that fit) and observes
// its candidate placements; an object without candidates is masked and the next one tried.
void choose_objects(const TrainerSetup& m, TrainerState& s, double epsilon) {
  const auto k = s.object_q.size(1);
  const float* all_q = s.object_q.data_ptr<float>();
  parallel_for(s.envs.size(), m.workers, [&](std::size_t e, std::size_t) {
    Env& env = s.envs[e];
    env.expert = false;
    env.label_slot = env.label_action = -1;
    if (env.taught || (env.teacher && m.config.teacher_labels)) {
      const packing::Decision d = env.teacher->decide(m.model, *env.state);
      if (env.taught) {
        if (take_teacher_choice(env, d)) return;
      } else if (d.status == packing::DecisionStatus::kPlace && env.observation.fits[d.buffer_slot] != 0) {
        env.label_slot = static_cast<int>(d.buffer_slot);
        env.label_placement = d.placement;
      }
    }
    std::vector<float> q(all_q + static_cast<std::int64_t>(e) * k, all_q + static_cast<std::int64_t>(e + 1) * k);
    for (;;) {
      int slot = -1;
      if (env.explore.uniform01() < epsilon) {
        std::vector<int> valid;
        for (std::size_t i = 0; i < env.observation.count; ++i) {
          if (q[i] > kMaskedQ * 0.5f) valid.push_back(static_cast<int>(i));
        }
        if (!valid.empty()) slot = valid[env.explore.uniform_index(valid.size())];
      } else {
        slot = argmax_valid(q.data(), env.observation.count);
      }
      if (slot < 0) throw_internal("train: an environment with a fitting object found no candidates");
      env.observer->observe_candidates(*env.state, env.observation, static_cast<std::size_t>(slot), env.candidates);
      if (env.candidates.size() > 0) {
        env.slot = static_cast<std::size_t>(slot);
        if (env.label_slot == slot) env.label_action = candidate_index(env.candidates, env.label_placement);
        return;
      }
      q[static_cast<std::size_t>(slot)] = kMaskedQ;
    }
  });
}

// Stage 3: the placements' Q-values, one batched forward over the chosen objects' candidates.
void score_placements(TrainerState& s) {
  for (std::size_t e = 0; e < s.envs.size(); ++e) s.candidate_ptr[e] = &s.envs[e].candidates;
  c10::InferenceMode guard;
  std::vector<std::int64_t> chosen;
  for (const auto& env : s.envs) chosen.push_back(static_cast<std::int64_t>(env.slot));
  const auto token = s.tokens.index({torch::arange(static_cast<std::int64_t>(s.envs.size())), torch::tensor(chosen, torch::kLong)});
  s.place_q = s.online->placements(token, make_placement_batch(s.candidate_ptr)).q.contiguous();
}

// Stage 4: each environment makes its placement (epsilon-greedy), settles it, earns its reward
// and observes the next state.
void place_objects(const TrainerSetup& m, TrainerState& s, double epsilon) {
  const auto n = s.place_q.size(1);
  const float* all_q = s.place_q.data_ptr<float>();
  parallel_for(s.envs.size(), m.workers, [&](std::size_t e, std::size_t) {
    Env& env = s.envs[e];
    const float* q = all_q + static_cast<std::int64_t>(e) * n;
    if (!env.expert) {
      env.action = env.explore.uniform01() < epsilon ? env.explore.uniform_index(env.candidates.size())
                                                     : static_cast<std::size_t>(argmax_valid(q, env.candidates.size()));
    }
    const packing::Placement placement = env.candidates.placements[env.action];
    env.simulator->place(m.model, *env.state, placement);
    env.state->consume(env.slot);
    env.last_reward = step_reward(m.model, env.state->placed(), env.state->placed().size() - 1, env.pairs, m.config.reward,
                                  m.config.metrics);
    env.observer->observe(*env.state, env.observation);
    env.done = !env.observation.any_fits();
  });
}

void push_transition(TrainerState& s, const PendingStep& step, CandidateObservation candidates, double n_step_return, bool terminal,
                     std::uint64_t next_state, double discount) {
  Transition& t = s.transitions[s.replay.push()];
  t.state = step.state;
  t.slot = step.slot;
  t.action = step.action;
  t.candidates = std::move(candidates);
  t.candidates.placements.clear();
  t.reward = n_step_return;
  t.terminal = terminal;
  t.next_state = next_state;
  t.discount = discount;
  t.expert_slot = step.expert_slot;
  t.expert_action = step.expert_action;
}

// n-step bookkeeping after an environment's step landing in state `next` (terminal or not):
// the oldest pending step becomes a transition once it has n rewards, or at the episode's end.
void record_step(const TrainerSetup& m, TrainerState& s, Env& env, PendingStep step, std::uint64_t next, bool terminal) {
  env.pending.push_back(std::move(step));
  const auto flush_front = [&](bool is_terminal) {
    double n_step_return = 0, discount = 1;
    for (const auto& p : env.pending) {
      n_step_return += discount * p.reward;
      discount *= m.config.gamma;
    }
    PendingStep& front = env.pending.front();
    push_transition(s, front, std::move(front.candidates), n_step_return, is_terminal, next, discount);
    env.pending.pop_front();
  };
  if (terminal) {
    while (!env.pending.empty()) flush_front(true);
  } else if (env.pending.size() == static_cast<std::size_t>(m.config.n_step)) {
    flush_front(false);
  }
}

// Stage 5, in environment order: store states and transitions, count steps, finish episodes
// and start the next ones.
void record_steps(const TrainerSetup& m, TrainerState& s) {
  for (auto& env : s.envs) {
    const std::uint64_t next = env.done ? 0 : store_state(m, s, env.observation);
    PendingStep step{env.state_id, env.slot, env.action, std::move(env.candidates), env.last_reward.total(), env.label_slot, env.label_action};
    env.candidates = {};
    record_step(m, s, env, std::move(step), next, env.done);
    env.stats.reward += env.last_reward.total();
    env.stats.compactness += env.last_reward.compactness / m.config.reward.theta;
    env.stats.avoidance_ok = env.stats.avoidance_ok && !env.last_reward.avoidance_broken;
    env.stats.fragile_loaded += env.last_reward.fragile_loaded;
    if (!env.expert && env.label_slot >= 0) {  // how far the learner already chooses as its teacher would
      ++s.summary.labelled_steps;
      if (static_cast<int>(env.slot) == env.label_slot) {
        ++s.summary.label_object_agreements;
        if (env.label_action == static_cast<int>(env.action)) ++s.summary.label_placement_agreements;
      }
    }
    env.state_id = next;
    s.summary.env_steps += m.world;  // every rank steps as many environments per iteration
    if (env.done) {
      ++s.episodes_this_iteration;
      // The log's means are the learner's own episodes.
      if (env.teacher_episode) {
        ++s.summary.taught_episodes;
      } else {
        s.recent.push_back(env.stats);
        if (s.recent.size() > kRecentEpisodes) s.recent.pop_front();
      }
      start_episode(m, s, env);
    }
  }
}

// Replaces every parameter's gradient by the mean over the job's ranks: one all-reduce of all of
// them. A parameter without a gradient counts as zero, so that every rank sends the same length.
void average_gradients(Communicator& job, OpaNet& net) {
  auto parameters = net->parameters();
  std::vector<torch::Tensor> grads;
  for (auto& p : parameters) {
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    grads.push_back(p.grad().flatten());
  }
  torch::Tensor flat = torch::cat(grads).contiguous();
  job.all_reduce_sum(flat.data_ptr<float>(), static_cast<std::size_t>(flat.numel()));
  flat.div_(static_cast<double>(job.world()));
  std::int64_t offset = 0;
  for (auto& p : parameters) {
    p.mutable_grad().copy_(flat.narrow(0, offset, p.numel()).view_as(p));
    offset += p.numel();
  }
}

// One double-DQN step on a prioritised batch: the online net picks the next object, the target
// net values it; both the chosen object's and the chosen placement's Q-values regress to the
// n-step target.
void learn_step(const TrainerSetup& m, TrainerState& s, double beta) {
  std::vector<std::size_t> slots;
  std::vector<double> weights;
  s.replay.sample(m.config.batch_size, beta, s.learner_rng, slots, weights);
  std::vector<BufferObservation> now(slots.size()), next(slots.size());
  std::vector<const BufferObservation*> now_ptr, next_ptr;
  std::vector<const CandidateObservation*> candidate_ptr;
  std::vector<std::int64_t> slot_index, action_index, next_rows, expert_slots, expert_actions;
  std::vector<float> rewards, discounts, object_labelled, placement_labelled;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Transition& t = s.transitions[slots[i]];
    object_labelled.push_back(t.expert_slot >= 0 ? 1.0f : 0.0f);
    placement_labelled.push_back(t.expert_action >= 0 ? 1.0f : 0.0f);
    expert_slots.push_back(std::max(t.expert_slot, 0));
    expert_actions.push_back(std::max(t.expert_action, 0));
    if (s.states[t.state % m.state_capacity].id != t.state ||
        (!t.terminal && s.states[t.next_state % m.state_capacity].id != t.next_state)) {
      throw_internal("train: a replayed transition outlived its stored state");
    }
    s.states[t.state % m.state_capacity].restore(now[i]);
    now_ptr.push_back(&now[i]);
    candidate_ptr.push_back(&t.candidates);
    slot_index.push_back(static_cast<std::int64_t>(t.slot));
    action_index.push_back(static_cast<std::int64_t>(t.action));
    rewards.push_back(static_cast<float>(t.reward));
    discounts.push_back(t.terminal ? 0.0f : static_cast<float>(t.discount));
    if (!t.terminal) {
      s.states[t.next_state % m.state_capacity].restore(next[i]);
      next_ptr.push_back(&next[i]);
      next_rows.push_back(static_cast<std::int64_t>(i));
    }
  }
  const auto b = static_cast<std::int64_t>(slots.size());
  torch::Tensor bootstrap = torch::zeros({b});
  if (!next_ptr.empty()) {
    torch::NoGradGuard guard;
    const auto next_batch = make_object_batch(m.table, next_ptr, m.nx, m.ny);
    const auto choice = s.online->objects(next_batch).q.argmax(1, true);
    const auto value = s.target->objects(next_batch).q.gather(1, choice).squeeze(1);
    bootstrap.index_copy_(0, torch::tensor(next_rows, torch::kLong), value);
  }
  const auto y = torch::tensor(rewards) + torch::tensor(discounts) * bootstrap;
  const auto objects = s.online->objects(make_object_batch(m.table, now_ptr, m.nx, m.ny));
  const auto slot_t = torch::tensor(slot_index, torch::kLong);
  const auto q_object = objects.q.gather(1, slot_t.unsqueeze(1)).squeeze(1);
  const auto token = objects.tokens.index({torch::arange(b), slot_t});
  const auto action_t = torch::tensor(action_index, torch::kLong);
  const auto q_places = s.online->placements(token, make_placement_batch(candidate_ptr)).q;
  const auto q_place = q_places.gather(1, action_t.unsqueeze(1)).squeeze(1);
  const auto w = torch::tensor(std::vector<float>(weights.begin(), weights.end()));
  const auto huber = [&](const torch::Tensor& q) {
    return torch::nn::functional::huber_loss(q, y, torch::nn::functional::HuberLossFuncOptions().reduction(torch::kNone));
  };
  auto loss = (w * (huber(q_place) + huber(q_object))).mean();
  // DQfD's large-margin loss on the teacher's choices: max over a of Q(a) + margin [a != a_E],
  // minus Q(a_E), for the object and the placement. Masked entries hold kMaskedQ and never win.
  // a_E is the teacher's choice: the action taken when the teacher played, its label when the
  // learner did (the placement only when both chose the same object).
  if (std::any_of(object_labelled.begin(), object_labelled.end(), [](float e) { return e > 0; })) {
    const auto margin_loss = [&](const torch::Tensor& q_all, const torch::Tensor& expert_choice) {
      const auto others = torch::ones_like(q_all).scatter_(1, expert_choice.unsqueeze(1), 0.0) * m.config.expert_margin;
      return std::get<0>((q_all + others).max(1)) - q_all.gather(1, expert_choice.unsqueeze(1)).squeeze(1);
    };
    const auto j = torch::tensor(object_labelled) * margin_loss(objects.q, torch::tensor(expert_slots, torch::kLong)) +
                   torch::tensor(placement_labelled) * margin_loss(q_places, torch::tensor(expert_actions, torch::kLong));
    loss = loss + m.config.expert_weight * j.sum() / static_cast<double>(b);
  }
  s.optimizer.zero_grad();
  loss.backward();
  if (m.job) average_gradients(*m.job, s.online);
  torch::nn::utils::clip_grad_norm_(s.online->parameters(), 10.0);
  s.optimizer.step();
  const auto td = (q_place.detach() - y).abs().contiguous();
  for (std::size_t i = 0; i < slots.size(); ++i) s.replay.update(slots[i], td[static_cast<std::int64_t>(i)].item<float>());
  s.loss_sum += loss.item<double>();
  s.q_sum += q_place.detach().mean().item<double>();
  ++s.loss_count;
  ++s.summary.learn_steps;
  if (s.summary.learn_steps % m.config.target_update == 0) copy_parameters(s.online, s.target);
}

// Stage 6: learning, once the memory holds the warm-up; the priority exponent anneals to 1.
void learn(const TrainerSetup& m, TrainerState& s) {
  const auto& config = m.config;
  if (m.job ? !s.job_learn : s.replay.size() < config.warmup) return;
  const double progress =
      std::min(1.0, static_cast<double>(s.summary.env_steps) / static_cast<double>(std::max<std::uint64_t>(config.priority_beta_steps, 1)));
  const double beta = config.priority_beta + progress * (1.0 - config.priority_beta);
  for (std::size_t i = 0; i < config.learn_steps_per_iteration; ++i) learn_step(m, s, beta);
}

nlohmann::json run_metadata(const TrainerSetup& m, const TrainerState& s) {
  const auto& config = m.config;
  return nlohmann::json{{"method", config.method},
                        {"reward", to_json(config.reward)},
                        {"close_distance_m", config.metrics.close_distance_m},
                        {"subset", config.subset},
                        {"seed", config.seed},
                        {"env_steps", s.summary.env_steps},
                        {"learn_steps", s.summary.learn_steps},
                        {"episodes", s.summary.episodes},
                        {"elapsed_s", s.summary.elapsed_s},
                        {"command", config.command},
                        {"commit", git_commit()},
                        {"runs", s.runs},
                        {"init_from", s.started_from},
                        {"container", packing::to_json(config.container)}};
}

nlohmann::json hyperparameters(const TrainConfig& config) {
  return {{"learning_rate", config.learning_rate}, {"batch_size", config.batch_size},
          {"gamma", config.gamma}, {"n_step", config.n_step},
          {"replay_capacity", config.replay_capacity}, {"warmup", config.warmup},
          {"envs", config.envs}, {"epsilon_start", config.epsilon_start},
          {"epsilon_end", config.epsilon_end}, {"epsilon_decay_steps", config.epsilon_decay_steps},
          {"target_update", config.target_update}, {"priority_alpha", config.priority_alpha},
          {"priority_beta", config.priority_beta},
          {"priority_beta_steps", config.priority_beta_steps}, {"physics", config.physics},
          {"physics_randomization",
           {{"friction", {config.randomization.friction_min, config.randomization.friction_max}},
            {"restitution", {config.randomization.restitution_min, config.randomization.restitution_max}},
            {"mass_scale", {config.randomization.mass_scale_min, config.randomization.mass_scale_max}}}},
          {"hours", config.hours}, {"sequence_length", config.sequence_length},
          {"buffer_size", config.buffer_size},
          {"teacher", config.teacher.empty() ? nlohmann::json(nullptr)
                                             : nlohmann::json{{"path", config.teacher.string()}, {"share", config.teacher_share},
                                                              {"labels", config.teacher_labels},
                                                              {"max_fragile_load_kg", config.teacher_max_fragile_load_kg
                                                                                          ? nlohmann::json(*config.teacher_max_fragile_load_kg)
                                                                                          : nlohmann::json(nullptr)},
                                                              {"margin", config.expert_margin}, {"weight", config.expert_weight},
                                                              {"safety", "hard, lookahead depth 1"},
                                                              {"planning_margin_m", config.teacher_margin_m},
                                                              {"predicts_settling", config.physics != "none"}}}};
}

// The next episode number no rank has used: every rank's own count, the highest of them (a
// collective in a job).
std::uint64_t job_next_episode(const TrainerSetup& m, const TrainerState& s) {
  if (!m.job) return s.next_episode;
  std::uint64_t highest = 0;
  for (const auto& count : m.job->all_gather(std::to_string(s.next_episode))) highest = std::max<std::uint64_t>(highest, std::stoull(count));
  return highest;
}

// model.pt, checkpoint.pt and train.json, each atomically; in a job, rank 0's, after every rank
// has given its episode count.
void write_outputs(const TrainerSetup& m, TrainerState& s) {
  const std::uint64_t next_episode = job_next_episode(m, s);
  if (!m.writer()) return;
  s.summary.elapsed_s = s.elapsed_total();
  const auto meta = run_metadata(m, s);
  save_model(s.online, meta, m.files.model);
  auto checkpoint_meta = meta;
  checkpoint_meta["next_episode"] = next_episode;
  checkpoint_meta["net"] = to_json(m.config.net);
  save_checkpoint(s.online, s.target, s.optimizer, checkpoint_meta, m.files.checkpoint);
  auto train_json = meta;
  train_json["net"] = to_json(m.config.net);
  train_json["hyperparameters"] = hyperparameters(m.config);
  train_json["machine"] = {{"threads", m.workers}, {"ranks", m.world}};
  write_json_file(m.config.out / "train.json", train_json);
}

// One metrics.csv row (and a status line): means over the last episodes and learning steps. In a
// job, rank 0's episodes stand for the job's.
void log_metrics(const TrainerSetup& m, TrainerState& s) {
  if (!m.writer()) return;
  const auto& config = m.config;
  auto& summary = s.summary;
  const double run_s = std::chrono::duration<double>(Clock::now() - s.run_start).count();
  double ret = 0, comp = 0, ok = 0, frag = 0;
  for (const auto& e : s.recent) {
    ret += e.reward;
    comp += e.compactness;
    ok += e.avoidance_ok ? 1 : 0;
    frag += e.fragile_loaded;
  }
  const double n = std::max<double>(1.0, static_cast<double>(s.recent.size()));
  summary.recent_return = ret / n;
  summary.recent_compactness = comp / n;
  summary.recent_avoidance_ok = ok / n;
  summary.env_steps_per_s = static_cast<double>(summary.env_steps - s.run_start_env) / std::max(run_s, 1e-9);
  summary.learn_steps_per_s = static_cast<double>(summary.learn_steps - s.run_start_learn) / std::max(run_s, 1e-9);
  TrainingLogRow row;
  row.elapsed_s = s.elapsed_total();
  row.env_steps = summary.env_steps;
  row.learn_steps = summary.learn_steps;
  row.episodes = summary.episodes;
  row.epsilon = epsilon_at(config, summary.env_steps);
  row.episode_return = summary.recent_return;
  row.compactness = summary.recent_compactness;
  row.avoidance_ok = summary.recent_avoidance_ok;
  row.fragile_loaded = frag / n;
  row.loss = s.loss_count ? s.loss_sum / static_cast<double>(s.loss_count) : 0.0;
  row.q_mean = s.loss_count ? s.q_sum / static_cast<double>(s.loss_count) : 0.0;
  row.env_steps_per_s = summary.env_steps_per_s;
  row.learn_steps_per_s = summary.learn_steps_per_s;
  std::ofstream(m.files.metrics, std::ios::app) << format_training_log_row(row);
  s.loss_sum = s.q_sum = 0;
  s.loss_count = 0;
  if (config.progress) {
    const double done = std::min(s.elapsed_total(), m.budget_s);
    std::cerr << ProgressBar::format_line("train " + config.method, static_cast<std::size_t>(done - s.elapsed_at_start),
                                          static_cast<std::size_t>(std::max(1.0, m.budget_s - s.elapsed_at_start)), run_s)
              << " | env " << summary.env_steps << " (" << static_cast<int>(summary.env_steps_per_s) << "/s) learn "
              << summary.learn_steps << " | return " << summary.recent_return << " compactness " << summary.recent_compactness
              << " avoid-ok " << summary.recent_avoidance_ok << " eps " << epsilon_at(config, summary.env_steps);
    if (config.teacher_labels && summary.labelled_steps > s.labelled_at_log) {
      const auto agreed = static_cast<double>(summary.label_object_agreements - s.object_agreements_at_log);
      const auto labelled = static_cast<double>(summary.labelled_steps - s.labelled_at_log);
      std::cerr << " | the teacher's object " << static_cast<int>(100.0 * agreed / labelled) << "% of labelled steps";
    }
    std::cerr << " | left " << format_duration(m.budget_s - s.elapsed_total()) << "\n";
  }
  s.labelled_at_log = summary.labelled_steps;
  s.object_agreements_at_log = summary.label_object_agreements;
}

bool log_due(const TrainerSetup& m, const TrainerState& s, Clock::time_point now) {
  return std::chrono::duration<double>(now - s.last_log).count() >= m.config.log_seconds;
}

bool checkpoint_due(const TrainerSetup& m, const TrainerState& s, Clock::time_point now) {
  return std::chrono::duration<double>(now - s.last_checkpoint).count() >= m.config.checkpoint_minutes * 60.0;
}

// Stage 5b, in a job: one all-reduce of small counts settles what this iteration ends with. The
// ranks add up their finished episodes and learn only once every memory holds the warm-up;
// rank 0's clock says whether to log, checkpoint and go on. Alone, each is decided where it is
// needed.
void agree_on_iteration(const TrainerSetup& m, TrainerState& s) {
  if (!m.job) {
    s.summary.episodes += s.episodes_this_iteration;
    s.episodes_this_iteration = 0;
    return;
  }
  const auto now = Clock::now();
  const bool leader = m.rank == 0;
  std::int64_t counts[5] = {static_cast<std::int64_t>(s.episodes_this_iteration), s.replay.size() >= m.config.warmup ? 1 : 0,
                            leader && budget_left(m, s) ? 1 : 0, leader && log_due(m, s, now) ? 1 : 0,
                            leader && checkpoint_due(m, s, now) ? 1 : 0};
  m.job->all_reduce_sum(counts, 5);
  s.summary.episodes += static_cast<std::uint64_t>(counts[0]);
  s.episodes_this_iteration = 0;
  s.job_learn = counts[1] == static_cast<std::int64_t>(m.world);
  s.job_go_on = counts[2] > 0;
  s.job_log = counts[3] > 0;
  s.job_checkpoint = counts[4] > 0;
}

bool keep_going(const TrainerSetup& m, const TrainerState& s) { return m.job ? s.job_go_on : budget_left(m, s); }

void log_and_checkpoint_when_due(const TrainerSetup& m, TrainerState& s) {
  const auto now = Clock::now();
  if (m.job ? s.job_log : log_due(m, s, now)) {
    log_metrics(m, s);
    s.last_log = now;
  }
  if (m.job ? s.job_checkpoint : checkpoint_due(m, s, now)) {
    write_outputs(m, s);
    s.last_checkpoint = now;
  }
}

// In a job, rank 0 started or resumed the run; the others take its weights, optimiser and
// counters, and its word on whether there is budget left.
void share_start(const TrainerSetup& m, TrainerState& s) {
  if (!m.job) return;
  std::string message;
  if (m.writer()) {
    const auto bytes = [](const auto& value) {
      std::ostringstream out;
      torch::save(value, out);
      const std::string text = out.str();
      return nlohmann::json::binary(std::vector<std::uint8_t>(text.begin(), text.end()));
    };
    const nlohmann::json start = {{"online", bytes(s.online)},
                                  {"target", bytes(s.target)},
                                  {"optimizer", bytes(s.optimizer)},
                                  {"env_steps", s.summary.env_steps},
                                  {"learn_steps", s.summary.learn_steps},
                                  {"episodes", s.summary.episodes},
                                  {"next_episode", s.next_episode},
                                  {"elapsed_s", s.summary.elapsed_s},
                                  // This run's clock starts later: what counts now is the earlier runs' time.
                                  {"go_on", within_budget(m, s, s.summary.elapsed_s)}};
    const auto cbor = nlohmann::json::to_cbor(start);
    message.assign(cbor.begin(), cbor.end());
  }
  m.job->broadcast(message, 0);
  const nlohmann::json start = nlohmann::json::from_cbor(message);
  s.job_go_on = start["go_on"].get<bool>();
  if (m.writer()) return;
  const auto load = [&](const char* key, auto& value) {
    const auto& data = start[key].get_binary();
    std::istringstream in(std::string(data.begin(), data.end()));
    torch::load(value, in);
  };
  load("online", s.online);
  load("target", s.target);
  load("optimizer", s.optimizer);
  s.summary.env_steps = start["env_steps"].get<std::uint64_t>();
  s.summary.learn_steps = start["learn_steps"].get<std::uint64_t>();
  s.summary.episodes = start["episodes"].get<std::uint64_t>();
  s.next_episode = start["next_episode"].get<std::uint64_t>();
  s.summary.elapsed_s = start["elapsed_s"].get<double>();
}

}  // namespace

TrainSummary train(const catalog::Catalog& catalog, const TrainConfig& config) {
  config.validate();
  const RunFiles files = run_files(config);
  Communicator* job = config.communicator != nullptr && config.communicator->world() > 1 ? config.communicator : nullptr;
  const std::size_t rank = job ? job->rank() : 0;
  if (rank == 0) refuse_to_overwrite(config, files);
  const std::size_t workers = std::min(resolve_workers(config.workers), config.envs);
  set_compute_threads(static_cast<int>(workers));
  keep_freed_memory();

  const auto pool = catalog.subset_indices(config.subset);
  // The load limit is a rule only hard safety reads: the learner's reward and observation are
  // those of the default rules.
  packing::PackingRules rules = packing::default_rules();
  rules.max_fragile_load_kg = config.teacher_max_fragile_load_kg;
  const packing::PackingModel model(catalog, config.container, pool, workers, config.cache_dir, rules);
  const ObjectTable table = build_object_table(model, config.net.points);
  ObserverOptions observer_options;
  observer_options.close_distance_m = config.metrics.close_distance_m;
  observer_options.contact_tolerance_m = config.metrics.contact_tolerance_m;
  observer_options.clearance_summary = config.net.map_encoders;
  const TrainerSetup setup{.config = config,
                           .model = model,
                           .table = table,
                           .pool = pool,
                           .workers = workers,
                           .nx = config.container.nx(),
                           .ny = config.container.ny(),
                           .state_capacity = config.replay_capacity + config.envs * static_cast<std::size_t>(config.n_step + 2),
                           .observer_options = observer_options,
                           .budget_s = config.hours * 3600.0,
                           .files = files,
                           .job = job,
                           .rank = rank,
                           .world = job ? job->world() : 1};

  // Torch's generator is the process's: trainings on several threads (a job's ranks in one
  // process) seed it and draw their initial weights one at a time, each getting its seed's.
  static std::mutex initial_weights;
  TrainerState state = [&] {
    std::lock_guard lock(initial_weights);
    torch::manual_seed(config.seed);
    return TrainerState(setup);
  }();
  if (setup.writer()) {  // in a job, rank 0 starts the run and share_start hands it to the others
    if (config.resume && std::filesystem::exists(files.checkpoint)) {
      resume_from_checkpoint(setup, state);
    } else {
      start_new_run(setup, state);
    }
  }
  share_start(setup, state);
  state.target->eval();
  state.runs.push_back({{"command", config.command}, {"commit", git_commit()}, {"from_elapsed_s", state.summary.elapsed_s},
                        {"from_env_steps", state.summary.env_steps}});
  // Each rank samples its own memory with a stream of its own (rank 0's is the one of a lone run).
  const std::uint64_t rank_seed = rank == 0 ? config.seed : Rng::derive_seed(config.seed, kRankStream + rank);
  state.learner_rng = Rng(Rng::derive_seed(rank_seed, kLearnerStream + state.summary.learn_steps));
  start_environments(setup, state);
  while (keep_going(setup, state)) {
    const double epsilon = epsilon_at(config, state.summary.env_steps);
    score_objects(setup, state);
    choose_objects(setup, state, epsilon);
    score_placements(state);
    place_objects(setup, state, epsilon);
    record_steps(setup, state);
    agree_on_iteration(setup, state);
    learn(setup, state);
    log_and_checkpoint_when_due(setup, state);
  }
  log_metrics(setup, state);
  write_outputs(setup, state);
  state.summary.run_s = std::chrono::duration<double>(Clock::now() - state.run_start).count();
  return state.summary;
}

}  // namespace opapack::learning
