#include "opapack/learning/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>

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
#include "opapack/packing/model.hpp"
#include "opapack/packing/simulator.hpp"
#include "opapack/sim/bullet_simulator.hpp"

namespace opapack::learning {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint64_t kSequenceStream = 0x5e9ULL << 40;
constexpr std::uint64_t kExploreStream = 0xe4bULL << 40;
constexpr std::uint64_t kLearnerStream = 0x1ea7ULL << 40;
constexpr std::uint64_t kPhysicsStream = 0xb17ULL << 40;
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
};

struct PendingStep {
  std::uint64_t state = 0;
  std::size_t slot = 0, action = 0;
  CandidateObservation candidates;
  double reward = 0;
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
  char text[32];
  std::snprintf(text, sizeof text, "%ldh%02ldm%02lds", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

const char* kMetricsHeader =
    "elapsed_s,env_steps,learn_steps,episodes,epsilon,return,compactness,avoidance_ok,fragile_loaded,loss,q_mean,"
    "env_steps_per_s,learn_steps_per_s";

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

TrainSummary train(const catalog::Catalog& catalog, const TrainConfig& config) {
  config.validate();
  const auto checkpoint_path = config.out / "checkpoint.pt";
  const auto model_file = config.out / "model.pt";
  const auto metrics_path = config.out / "metrics.csv";
  // Nothing a user trained is overwritten: a fresh run needs a folder without a run in it, and a
  // resume needs the checkpoint (a shipped model folder has model.pt but no checkpoint).
  if (!config.resume) {
    for (const auto& existing : {checkpoint_path, model_file, metrics_path}) {
      if (std::filesystem::exists(existing)) {
        throw_output(config.out.string(), "already holds a training run (" + existing.filename().string() +
                                              "); pass --resume to continue it or choose another --out");
      }
    }
  } else if (!std::filesystem::exists(checkpoint_path) && std::filesystem::exists(model_file)) {
    throw_output(config.out.string(), "has model.pt but no checkpoint.pt to resume from; choose another --out to train anew");
  }
  torch::manual_seed(config.seed);
  const std::size_t workers = std::min(resolve_workers(config.workers), config.envs);
  set_compute_threads(static_cast<int>(workers));
  keep_freed_memory();

  const auto pool = catalog.subset_indices(config.subset);
  const packing::PackingModel model(catalog, config.container, pool, workers, config.cache_dir);
  const ObjectTable table = build_object_table(model, config.net.points);
  const int nx = config.container.nx(), ny = config.container.ny();

  OpaNet online(config.net, nx, ny), target(config.net, nx, ny);
  torch::optim::Adam optimizer(online->parameters(), torch::optim::AdamOptions(config.learning_rate));
  TrainSummary summary;
  std::uint64_t next_episode = 0;
  nlohmann::json runs = nlohmann::json::array();  // every run that trained this model, resumed ones included
  nlohmann::json started_from;                     // the model a run started from (--init-from), else null
  if (config.resume && std::filesystem::exists(checkpoint_path)) {
    torch::serialize::InputArchive archive;
    c10::IValue meta_value;
    try {
      archive.load_from(checkpoint_path.string());
      archive.read("opapack_checkpoint", meta_value);
    } catch (const c10::Error& e) {
      throw_input(checkpoint_path.string(), "not a training checkpoint: " + std::string(e.what_without_backtrace()).substr(0, 200));
    }
    nlohmann::json meta;
    try {
      meta = nlohmann::json::parse(meta_value.toStringRef());
    } catch (const nlohmann::json::exception& e) {
      throw_input(checkpoint_path.string(), std::string("checkpoint metadata is not JSON: ") + e.what());
    }
    const std::string source = checkpoint_path.string();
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
    torch::serialize::InputArchive online_archive, target_archive, optimizer_archive;
    try {
      archive.read("online", online_archive);
      archive.read("target", target_archive);
      archive.read("optimizer", optimizer_archive);
      online->load(online_archive);
      target->load(target_archive);
      optimizer.load(optimizer_archive);
    } catch (const c10::Error& e) {
      throw_input(source, "checkpoint weights do not load: " + std::string(e.what_without_backtrace()).substr(0, 200));
    }
    summary.env_steps = counter("env_steps");
    summary.learn_steps = counter("learn_steps");
    summary.episodes = counter("episodes");
    next_episode = counter("next_episode");
    if (!field("elapsed_s").is_number()) throw_input(source, "field 'checkpoint.elapsed_s' is not a number");
    summary.elapsed_s = field("elapsed_s").get<double>();
    if (meta.contains("init_from")) started_from = meta["init_from"];
    if (meta.contains("runs") && meta["runs"].is_array()) {
      runs = meta["runs"];
    } else {  // a checkpoint from before runs were recorded: its last command stands for them
      runs.push_back({{"command", meta.value("command", "")}, {"commit", meta.value("commit", "")}, {"from_elapsed_s", 0.0},
                      {"from_env_steps", 0}});
    }
    // Rows logged after the checkpoint describe training that is now lost.
    if (std::filesystem::exists(metrics_path)) {
      std::istringstream in(read_text_file(metrics_path));
      std::string line, kept;
      while (std::getline(in, line)) {
        if (kept.empty() || std::stod(line.substr(0, line.find(','))) <= summary.elapsed_s + 1e-6) kept += line + "\n";
      }
      write_text_file_atomic(metrics_path, kept);
    }
  } else {
    if (!config.init_from.empty()) {
      LoadedModel start = load_model(config.init_from);
      try {
        init_from(*online, *start.net);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::kUsage) throw;
        throw_usage("train: --init-from " + config.init_from.string() + ": " + e.what());
      }
      started_from = {{"path", config.init_from.string()}, {"method", start.metadata.value("method", "")},
                      {"commit", start.metadata.value("commit", "")}, {"env_steps", start.metadata.value("env_steps", 0)},
                      {"elapsed_s", start.metadata.value("elapsed_s", 0.0)}};
    }
    copy_parameters(online, target);
    std::filesystem::create_directories(config.out);  // only now: a refused start leaves no folder behind
    write_text_file_atomic(metrics_path, std::string(kMetricsHeader) + "\n");
  }
  target->eval();
  runs.push_back({{"command", config.command}, {"commit", git_commit()}, {"from_elapsed_s", summary.elapsed_s},
                  {"from_env_steps", summary.env_steps}});

  const double budget_s = config.hours * 3600.0;
  const std::size_t state_capacity = config.replay_capacity + config.envs * static_cast<std::size_t>(config.n_step + 2);
  std::vector<StoredState> states(state_capacity);
  std::uint64_t next_state_id = 0;
  std::vector<Transition> transitions(config.replay_capacity);
  PrioritizedReplay replay(config.replay_capacity, config.priority_alpha);
  Rng learner_rng(Rng::derive_seed(config.seed, kLearnerStream + summary.learn_steps));

  ObserverOptions observer_options;
  observer_options.close_distance_m = config.metrics.close_distance_m;
  observer_options.contact_tolerance_m = config.metrics.contact_tolerance_m;
  observer_options.clearance_summary = config.net.map_encoders;
  std::vector<Env> envs(config.envs);
  auto store_state = [&](const BufferObservation& o) {
    const std::uint64_t id = next_state_id++;
    states[id % state_capacity].store(id, o);
    return id;
  };
  auto start_episode = [&](Env& env) {
    // A sequence whose whole first buffer fits nowhere teaches nothing: draw the next one.
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const std::uint64_t episode = next_episode++;
      Rng sequence_rng(Rng::derive_seed(config.seed, kSequenceStream + episode));
      env.explore = Rng(Rng::derive_seed(config.seed, kExploreStream + episode));
      env.state = std::make_unique<packing::PackingState>(model, packing::make_sequence(pool, config.sequence_length, sequence_rng),
                                                          config.buffer_size);
      if (config.randomization.varies()) {  // a world of its own for every episode
        env.simulator = sim::make_simulator(
            config.physics, sim::randomized({}, config.randomization, Rng::derive_seed(config.seed, kPhysicsStream + episode)));
      } else if (!env.simulator) {
        env.simulator = sim::make_simulator(config.physics);
      }
      if (!env.observer) env.observer = std::make_unique<Observer>(model, table, observer_options);
      env.simulator->reset(model, *env.state);
      env.observer->reset(*env.state);
      env.observer->observe(*env.state, env.observation);
      env.stats = {};
      env.pairs.reset();
      env.pending.clear();
      env.done = !env.observation.any_fits();
      if (!env.done) return;
    }
    throw_usage("train: no object of subset '" + config.subset + "' fits the container in 1000 sequences");
  };
  for (auto& env : envs) {
    start_episode(env);
    env.state_id = store_state(env.observation);
  }

  std::deque<EpisodeStats> recent;
  double loss_sum = 0, q_sum = 0;
  std::size_t loss_count = 0;
  const auto run_start = Clock::now();
  auto last_checkpoint = run_start, last_log = run_start;
  const std::uint64_t run_start_env = summary.env_steps, run_start_learn = summary.learn_steps;
  const double elapsed_at_start = summary.elapsed_s;
  auto elapsed_total = [&] { return elapsed_at_start + std::chrono::duration<double>(Clock::now() - run_start).count(); };

  auto emit = [&](std::uint64_t state, std::size_t slot, std::size_t action, CandidateObservation candidates, double reward,
                  bool terminal, std::uint64_t next_state, double discount) {
    const std::size_t s = replay.push();
    Transition& t = transitions[s];
    t.state = state;
    t.slot = slot;
    t.action = action;
    t.candidates = std::move(candidates);
    t.candidates.placements.clear();
    t.reward = reward;
    t.terminal = terminal;
    t.next_state = next_state;
    t.discount = discount;
  };
  // n-step bookkeeping after env's step with reward r landing in state `next` (terminal or not).
  auto record = [&](Env& env, PendingStep step, std::uint64_t next, bool terminal) {
    env.pending.push_back(std::move(step));
    auto flush_front = [&](bool is_terminal) {
      double ret = 0, discount = 1;
      for (const auto& p : env.pending) {
        ret += discount * p.reward;
        discount *= config.gamma;
      }
      PendingStep& front = env.pending.front();
      emit(front.state, front.slot, front.action, std::move(front.candidates), ret, is_terminal, next, discount);
      env.pending.pop_front();
    };
    if (terminal) {
      while (!env.pending.empty()) flush_front(true);
    } else if (env.pending.size() == static_cast<std::size_t>(config.n_step)) {
      flush_front(false);
    }
  };

  auto learn = [&](double beta) {
    std::vector<std::size_t> slots;
    std::vector<double> weights;
    replay.sample(config.batch_size, beta, learner_rng, slots, weights);
    std::vector<BufferObservation> now(slots.size()), next(slots.size());
    std::vector<const BufferObservation*> now_ptr, next_ptr;
    std::vector<const CandidateObservation*> candidate_ptr;
    std::vector<std::int64_t> slot_index, action_index, next_rows;
    std::vector<float> rewards, discounts;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const Transition& t = transitions[slots[i]];
      if (states[t.state % state_capacity].id != t.state || (!t.terminal && states[t.next_state % state_capacity].id != t.next_state)) {
        throw_internal("train: a replayed transition outlived its stored state");
      }
      states[t.state % state_capacity].restore(now[i]);
      now_ptr.push_back(&now[i]);
      candidate_ptr.push_back(&t.candidates);
      slot_index.push_back(static_cast<std::int64_t>(t.slot));
      action_index.push_back(static_cast<std::int64_t>(t.action));
      rewards.push_back(static_cast<float>(t.reward));
      discounts.push_back(t.terminal ? 0.0f : static_cast<float>(t.discount));
      if (!t.terminal) {
        states[t.next_state % state_capacity].restore(next[i]);
        next_ptr.push_back(&next[i]);
        next_rows.push_back(static_cast<std::int64_t>(i));
      }
    }
    const auto b = static_cast<std::int64_t>(slots.size());
    torch::Tensor bootstrap = torch::zeros({b});
    if (!next_ptr.empty()) {
      torch::NoGradGuard guard;
      const auto next_batch = make_object_batch(table, next_ptr, nx, ny);
      const auto choice = online->objects(next_batch).q.argmax(1, true);
      const auto value = target->objects(next_batch).q.gather(1, choice).squeeze(1);
      bootstrap.index_copy_(0, torch::tensor(next_rows, torch::kLong), value);
    }
    const auto y = torch::tensor(rewards) + torch::tensor(discounts) * bootstrap;
    const auto objects = online->objects(make_object_batch(table, now_ptr, nx, ny));
    const auto slot_t = torch::tensor(slot_index, torch::kLong);
    const auto q_object = objects.q.gather(1, slot_t.unsqueeze(1)).squeeze(1);
    const auto token = objects.tokens.index({torch::arange(b), slot_t});
    const auto q_place = online->placements(token, make_placement_batch(candidate_ptr))
                             .q.gather(1, torch::tensor(action_index, torch::kLong).unsqueeze(1))
                             .squeeze(1);
    const auto w = torch::tensor(std::vector<float>(weights.begin(), weights.end()));
    const auto huber = [&](const torch::Tensor& q) {
      return torch::nn::functional::huber_loss(q, y, torch::nn::functional::HuberLossFuncOptions().reduction(torch::kNone));
    };
    const auto loss = (w * (huber(q_place) + huber(q_object))).mean();
    optimizer.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(online->parameters(), 10.0);
    optimizer.step();
    const auto td = (q_place.detach() - y).abs().contiguous();
    for (std::size_t i = 0; i < slots.size(); ++i) replay.update(slots[i], td[static_cast<std::int64_t>(i)].item<float>());
    loss_sum += loss.item<double>();
    q_sum += q_place.detach().mean().item<double>();
    ++loss_count;
    ++summary.learn_steps;
    if (summary.learn_steps % config.target_update == 0) copy_parameters(online, target);
  };

  auto metadata = [&] {
    return nlohmann::json{{"method", config.method},
                          {"reward", to_json(config.reward)},
                          {"close_distance_m", config.metrics.close_distance_m},
                          {"subset", config.subset},
                          {"seed", config.seed},
                          {"env_steps", summary.env_steps},
                          {"learn_steps", summary.learn_steps},
                          {"episodes", summary.episodes},
                          {"elapsed_s", summary.elapsed_s},
                          {"command", config.command},
                          {"commit", git_commit()},
                          {"runs", runs},
                          {"init_from", started_from},
                          {"container", {{"width_m", config.container.width_m}, {"length_m", config.container.length_m},
                                         {"height_m", config.container.height_m}, {"cell_m", config.container.cell_m}}}};
  };
  auto write_outputs = [&] {
    summary.elapsed_s = elapsed_total();
    const auto meta = metadata();
    save_model(online, meta, model_file);
    auto checkpoint_meta = meta;
    checkpoint_meta["next_episode"] = next_episode;
    checkpoint_meta["net"] = to_json(config.net);
    torch::serialize::OutputArchive archive, online_archive, target_archive, optimizer_archive;
    online->save(online_archive);
    target->save(target_archive);
    optimizer.save(optimizer_archive);
    archive.write("online", online_archive);
    archive.write("target", target_archive);
    archive.write("optimizer", optimizer_archive);
    archive.write("opapack_checkpoint", c10::IValue(checkpoint_meta.dump()));
    save_archive(archive, checkpoint_path);
    auto train_json = meta;
    train_json["net"] = to_json(config.net);
    train_json["hyperparameters"] = {{"learning_rate", config.learning_rate}, {"batch_size", config.batch_size},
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
                                     {"buffer_size", config.buffer_size}};
    train_json["machine"] = {{"threads", workers}};
    write_json_file(config.out / "train.json", train_json);
  };
  auto log_row = [&] {
    const double run_s = std::chrono::duration<double>(Clock::now() - run_start).count();
    double ret = 0, comp = 0, ok = 0, frag = 0;
    for (const auto& e : recent) {
      ret += e.reward;
      comp += e.compactness;
      ok += e.avoidance_ok ? 1 : 0;
      frag += e.fragile_loaded;
    }
    const double n = std::max<double>(1.0, static_cast<double>(recent.size()));
    summary.recent_return = ret / n;
    summary.recent_compactness = comp / n;
    summary.recent_avoidance_ok = ok / n;
    summary.env_steps_per_s = static_cast<double>(summary.env_steps - run_start_env) / std::max(run_s, 1e-9);
    summary.learn_steps_per_s = static_cast<double>(summary.learn_steps - run_start_learn) / std::max(run_s, 1e-9);
    const double loss = loss_count ? loss_sum / static_cast<double>(loss_count) : 0.0;
    const double q = loss_count ? q_sum / static_cast<double>(loss_count) : 0.0;
    char row[512];
    std::snprintf(row, sizeof row, "%.1f,%llu,%llu,%llu,%.4f,%.4f,%.4f,%.4f,%.3f,%.5f,%.4f,%.2f,%.2f\n", elapsed_total(),
                  static_cast<unsigned long long>(summary.env_steps), static_cast<unsigned long long>(summary.learn_steps),
                  static_cast<unsigned long long>(summary.episodes), epsilon_at(config, summary.env_steps), summary.recent_return,
                  summary.recent_compactness, summary.recent_avoidance_ok, frag / n, loss, q, summary.env_steps_per_s,
                  summary.learn_steps_per_s);
    std::ofstream(metrics_path, std::ios::app) << row;
    loss_sum = q_sum = 0;
    loss_count = 0;
    if (config.progress) {
      const double done = std::min(elapsed_total(), budget_s);
      std::cerr << ProgressBar::format_line("train " + config.method, static_cast<std::size_t>(done - elapsed_at_start),
                                            static_cast<std::size_t>(std::max(1.0, budget_s - elapsed_at_start)), run_s)
                << " | env " << summary.env_steps << " (" << static_cast<int>(summary.env_steps_per_s) << "/s) learn "
                << summary.learn_steps << " | return " << summary.recent_return << " compactness " << summary.recent_compactness
                << " avoid-ok " << summary.recent_avoidance_ok << " eps " << epsilon_at(config, summary.env_steps)
                << " | left " << format_duration(budget_s - elapsed_total()) << "\n";
    }
  };

  std::vector<const BufferObservation*> observation_ptr(envs.size());
  std::vector<const CandidateObservation*> candidate_ptr(envs.size());
  while (elapsed_total() < budget_s && (config.max_env_steps == 0 || summary.env_steps < config.max_env_steps)) {
    const double epsilon = epsilon_at(config, summary.env_steps);
    // 1. Objects: one batched forward over every environment.
    for (std::size_t e = 0; e < envs.size(); ++e) observation_ptr[e] = &envs[e].observation;
    torch::Tensor object_q, tokens;
    {
      c10::InferenceMode guard;
      const auto out = online->objects(make_object_batch(table, observation_ptr, nx, ny));
      object_q = out.q.contiguous();
      tokens = out.tokens.contiguous();
    }
    const auto k = object_q.size(1);
    // 2. Each environment picks an object (epsilon-greedy among those that fit) and observes its candidates.
    parallel_for(envs.size(), workers, [&](std::size_t e, std::size_t) {
      Env& env = envs[e];
      std::vector<float> q(object_q.data_ptr<float>() + static_cast<std::int64_t>(e) * k,
                           object_q.data_ptr<float>() + static_cast<std::int64_t>(e + 1) * k);
      for (;;) {
        int slot = -1;
        if (env.explore.uniform01() < epsilon) {
          std::vector<int> valid;
          for (std::size_t s = 0; s < env.observation.count; ++s) {
            if (q[s] > kMaskedQ * 0.5f) valid.push_back(static_cast<int>(s));
          }
          if (!valid.empty()) slot = valid[env.explore.uniform_index(valid.size())];
        } else {
          slot = argmax_valid(q.data(), env.observation.count);
        }
        if (slot < 0) throw_internal("train: an environment with a fitting object found no candidates");
        env.observer->observe_candidates(*env.state, env.observation, static_cast<std::size_t>(slot), env.candidates);
        if (env.candidates.size() > 0) {
          env.slot = static_cast<std::size_t>(slot);
          return;
        }
        q[static_cast<std::size_t>(slot)] = kMaskedQ;
      }
    });
    // 3. Placements: one batched forward over the chosen objects' candidates.
    for (std::size_t e = 0; e < envs.size(); ++e) candidate_ptr[e] = &envs[e].candidates;
    torch::Tensor place_q;
    {
      c10::InferenceMode guard;
      std::vector<std::int64_t> chosen;
      for (const auto& env : envs) chosen.push_back(static_cast<std::int64_t>(env.slot));
      const auto token = tokens.index({torch::arange(static_cast<std::int64_t>(envs.size())), torch::tensor(chosen, torch::kLong)});
      place_q = online->placements(token, make_placement_batch(candidate_ptr)).q.contiguous();
    }
    const auto n = place_q.size(1);
    // 4. Each environment executes its placement, earns its reward and observes the next state.
    parallel_for(envs.size(), workers, [&](std::size_t e, std::size_t) {
      Env& env = envs[e];
      const float* q = place_q.data_ptr<float>() + static_cast<std::int64_t>(e) * n;
      env.action = env.explore.uniform01() < epsilon ? env.explore.uniform_index(env.candidates.size())
                                                     : static_cast<std::size_t>(argmax_valid(q, env.candidates.size()));
      const packing::Placement placement = env.candidates.placements[env.action];
      env.simulator->place(model, *env.state, placement);
      env.state->consume(env.slot);
      env.last_reward = step_reward(model, env.state->placed(), env.state->placed().size() - 1, env.pairs, config.reward,
                                    config.metrics);
      env.observer->observe(*env.state, env.observation);
      env.done = !env.observation.any_fits();
    });
    // 5. In environment order: store states and transitions, finish episodes.
    for (auto& env : envs) {
      const std::uint64_t next = env.done ? 0 : store_state(env.observation);
      PendingStep step{env.state_id, env.slot, env.action, std::move(env.candidates), env.last_reward.total()};
      env.candidates = {};
      record(env, std::move(step), next, env.done);
      env.stats.reward += env.last_reward.total();
      env.stats.compactness += env.last_reward.compactness / config.reward.theta;
      env.stats.avoidance_ok = env.stats.avoidance_ok && !env.last_reward.avoidance_broken;
      env.stats.fragile_loaded += env.last_reward.fragile_loaded;
      env.state_id = next;
      ++summary.env_steps;
      if (env.done) {
        ++summary.episodes;
        recent.push_back(env.stats);
        if (recent.size() > kRecentEpisodes) recent.pop_front();
        start_episode(env);
        env.state_id = store_state(env.observation);
      }
    }
    // 6. Learning.
    if (replay.size() >= config.warmup) {
      const double progress =
          std::min(1.0, static_cast<double>(summary.env_steps) / static_cast<double>(std::max<std::uint64_t>(config.priority_beta_steps, 1)));
      const double beta = config.priority_beta + progress * (1.0 - config.priority_beta);
      for (std::size_t i = 0; i < config.learn_steps_per_iteration; ++i) learn(beta);
    }
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_log).count() >= config.log_seconds) {
      log_row();
      last_log = now;
    }
    if (std::chrono::duration<double>(now - last_checkpoint).count() >= config.checkpoint_minutes * 60.0) {
      write_outputs();
      last_checkpoint = now;
    }
  }
  log_row();
  write_outputs();
  summary.run_s = std::chrono::duration<double>(Clock::now() - run_start).count();
  return summary;
}

}  // namespace opapack::learning
