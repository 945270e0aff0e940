#pragma once
/// @file
/// DQN training of OPA-Net (docs/learning.md): double DQN with a target network, n-step
/// returns, proportional prioritised replay, epsilon-greedy exploration, several environments
/// stepped in parallel with their forward passes batched. Resumable: a checkpoint (network,
/// target, optimiser, counters) is written every `checkpoint_minutes`; `resume` continues from
/// it, losing at most one interval. The replay memory is not checkpointed (it is gigabytes); a
/// resumed run refills it before learning again.
///
/// Output directory: model.pt (the online network, usable by `eval` at every checkpoint),
/// checkpoint.pt, metrics.csv (one row per log interval) and train.json (configuration,
/// command, commit, totals).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/distributed.hpp"
#include "opapack/learning/config.hpp"
#include "opapack/packing/container.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/sim/bullet_simulator.hpp"

namespace opapack::learning {

struct TrainConfig {
  std::string method = "opa";  ///< a learned method (learned_methods())
  NetConfig net;               ///< set from the method by make_train_config()
  RewardConfig reward;         ///< likewise; theta, lambda and beta can be overridden
  std::string subset = "all";
  std::filesystem::path out;   ///< output directory
  bool resume = false;
  /// A model file (model.pt) to start from instead of random weights: its network with the parts
  /// this method adds silenced (init_from in opa_net.hpp), e.g. `opa` from a trained `irbpp`.
  /// Recorded as init_from in train.json and the model. Empty: random weights.
  std::filesystem::path init_from;
  /// Demonstrations, as in DQfD (Hester et al., 2018): a model file (model.pt of any learned
  /// method) whose policy, under hard safety's one-step mask (docs/metrics.md, "Hard safety";
  /// planning `teacher_margin_m` beyond d_close and, in physics, predicting each choice's
  /// settling), plays `teacher_share` of the episodes. Its choices go into the replay memory marked as
  /// expert, and the learner adds a large-margin loss that ranks each expert choice above every
  /// other object and placement by `expert_margin`. The taught episodes are drawn per episode
  /// from the seed; when the teacher finds no safe place while an object still fits, the learner
  /// plays the rest of that episode. Empty: no teacher.
  std::filesystem::path teacher;
  double teacher_share = 0.5;   ///< share of episodes the teacher plays, 0..1
  /// As in DAgger (Ross et al., 2011): the teacher also labels every step of the learner's own
  /// episodes with the choice it would make there, and the large-margin loss ranks that choice
  /// (its object; its placement too when the learner chose the same object) above the others,
  /// so that the learner is corrected in the states its own choices lead to.
  bool teacher_labels = false;
  /// The teacher also puts no more than this load (kg) on any fragile object (the rules'
  /// max_fragile_load_kg, docs/cli.md), so that it shows placements that spare fragile objects
  /// as well as pairs; only the teacher's mask reads it. Unset: no limit.
  std::optional<double> teacher_max_fragile_load_kg;
  double teacher_margin_m = 0.01;  ///< the teacher's planning margin beyond d_close, metres (0..0.1)
  double expert_margin = 0.8;   ///< margin of the expert loss, in Q units (DQfD's 0.8)
  double expert_weight = 1.0;   ///< weight of the expert loss beside the TD losses
  std::uint64_t seed = 0;
  double hours = 2.0;             ///< total training time over all resumed runs
  std::uint64_t max_env_steps = 0;  ///< stop after this many environment steps in total; 0: no limit
  std::string physics = "none";   ///< "none" or "bullet"
  /// Physics only: ranges the friction and restitution of each episode and each object's mass
  /// scale are drawn from (seeded by `seed` and the episode number). Fixed ranges: the defaults.
  sim::PhysicsRandomization randomization;
  std::size_t envs = 8;           ///< environments stepped in parallel
  std::size_t workers = 0;        ///< threads; 0: one per core
  std::size_t sequence_length = 100;
  std::size_t buffer_size = 10;
  packing::ContainerConfig container;
  packing::MetricsConfig metrics;
  double learning_rate = 6e-5;
  std::size_t batch_size = 64;
  double gamma = 0.99;
  int n_step = 3;
  std::size_t replay_capacity = 40000;
  std::size_t warmup = 2000;             ///< transitions in memory before learning starts
  std::size_t learn_steps_per_iteration = 1;  ///< gradient steps per parallel environment step
  double epsilon_start = 1.0, epsilon_end = 0.02;
  std::uint64_t epsilon_decay_steps = 100000;  ///< environment steps of the linear decay
  std::uint64_t target_update = 1000;          ///< learning steps between target copies
  double priority_alpha = 0.6, priority_beta = 0.4;  ///< beta anneals to 1 over priority_beta_steps
  std::uint64_t priority_beta_steps = 300000;        ///< environment steps (not time: runs stay reproducible)
  double checkpoint_minutes = 5.0;
  double log_seconds = 30.0;
  std::filesystem::path cache_dir;  ///< orientation cache
  std::string command;              ///< recorded in train.json and the model
  bool progress = true;             ///< status lines on stderr
  /// The distributed job this run is one rank of (join_job in distributed.hpp), or null for this
  /// process alone. Data-parallel (docs/scale.md): every rank steps its own `envs`
  /// environments into its own replay memory, and every learning step averages the ranks'
  /// gradients (one all-reduce), so that every rank holds the same network. Rank 0 alone reads
  /// and writes `out` and broadcasts its start (weights, optimiser, counters) to the others;
  /// env_steps, episodes and max_env_steps count the whole job, and rank 0's clock decides
  /// when the budget is spent. Not owned.
  Communicator* communicator = nullptr;
  /// @throws Error(kUsage) naming the field and value when out of range.
  void validate() const;
};

/// A config for a method with its net and reward. @throws Error(kUsage) for an unknown method.
TrainConfig make_train_config(const std::string& method);

struct TrainSummary {
  std::uint64_t env_steps = 0, learn_steps = 0, episodes = 0;
  double elapsed_s = 0;       ///< total training time including resumed runs
  double run_s = 0;           ///< this run's wall time
  double env_steps_per_s = 0;  ///< this run
  double learn_steps_per_s = 0;
  double recent_return = 0;        ///< mean over the last 100 episodes
  double recent_compactness = 0;
  double recent_avoidance_ok = 0;  ///< share of the last 100 episodes with no avoidance penalty
  std::uint64_t taught_episodes = 0;  ///< episodes the teacher played, this run (not in the means above)
  /// With teacher labels, this run: the learner's steps the teacher labelled, those where the
  /// learner chose the teacher's object, and those where it chose its placement too.
  std::uint64_t labelled_steps = 0, label_object_agreements = 0, label_placement_agreements = 0;
};

/// Trains until the time budget or step limit is reached and writes the output directory.
/// @throws Error(kUsage) for a bad config or an init_from model whose network is not a subset of
/// this method's, Error(kInput) for a checkpoint that does not match it on resume or an
/// init_from or teacher file that is not a model, Error(kOutput) when the output directory cannot be
/// written or `out` already holds a run and resume is off, Error(kUnavailable) naming the rank
/// when a rank of the job is lost (the last checkpoint stays as it was).
TrainSummary train(const catalog::Catalog& catalog, const TrainConfig& config);

}  // namespace opapack::learning
