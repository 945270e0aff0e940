// opapack train and plot-training: a learned method's model, checkpoints and curves.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <utility>

#include "commands.hpp"
#include "opapack/core/io.hpp"
#include "opapack/learning/config.hpp"
#include "opapack/learning/trainer.hpp"
#include "opapack/eval/training_plots.hpp"

namespace opapack::cli {
namespace {

struct TrainOptions {
  learning::TrainConfig config;
  std::string method = "opa";
  /// Reward weights that replace the method's own; NaN: the method's.
  double theta = std::numeric_limits<double>::quiet_NaN(), lambda = theta, beta = theta;
  std::string command;  ///< the whole command line, for train.json
  DistConfig dist;
};

int run_train(const CommonOptions& common, TrainOptions options) {
  auto& config = options.config;
  const learning::TrainConfig preset = learning::make_train_config(options.method);
  config.method = preset.method;
  config.net = preset.net;
  config.reward = preset.reward;
  if (!std::isnan(options.theta)) config.reward.theta = options.theta;
  if (!std::isnan(options.lambda)) config.reward.lambda = options.lambda;
  if (!std::isnan(options.beta)) config.reward.beta = options.beta;
  eval::RunConfig run;
  apply_common(common, run);
  config.container = run.container;
  config.cache_dir = run.cache_dir;
  config.command = options.command;
  const auto cat = load_catalog(common);
  const auto job = join_if_distributed(options.dist);
  config.communicator = job.get();
  const auto summary = learning::train(cat, config);
  if (options.dist.rank != 0) {  // rank 0 writes the run and reports it
    std::printf("rank %zu of %zu: done after %llu environment steps of the job; rank 0 wrote %s\n", options.dist.rank,
                options.dist.world, static_cast<unsigned long long>(summary.env_steps), config.out.string().c_str());
    return 0;
  }
  std::printf("trained %s for %.1f min in total (this run %.1f min): %llu environment steps (%.1f/s), %llu learning steps "
              "(%.2f/s), %llu episodes%s; last 100 of its own episodes: return %.3f, compactness %.3f, avoidance ok %.1f%%\n",
              config.method.c_str(), summary.elapsed_s / 60.0, summary.run_s / 60.0,
              static_cast<unsigned long long>(summary.env_steps), summary.env_steps_per_s,
              static_cast<unsigned long long>(summary.learn_steps), summary.learn_steps_per_s,
              static_cast<unsigned long long>(summary.episodes),
              config.teacher.empty() ? "" : (" (" + std::to_string(summary.taught_episodes) + " played by the teacher this run)").c_str(),
              summary.recent_return, summary.recent_compactness, 100.0 * summary.recent_avoidance_ok);
  if (config.teacher_labels && summary.labelled_steps > 0) {
    const auto share = [&summary](std::uint64_t n) { return 100.0 * static_cast<double>(n) / static_cast<double>(summary.labelled_steps); };
    std::printf("the teacher labelled %llu of the learner's steps: it chose the teacher's object in %.1f%% of them, and its placement too in %.1f%%\n",
                static_cast<unsigned long long>(summary.labelled_steps), share(summary.label_object_agreements),
                share(summary.label_placement_agreements));
  }
  std::printf("wrote %s\n", (config.out / "model.pt").string().c_str());
  return 0;
}

int run_plot_training(const std::vector<std::string>& runs, const std::string& out) {
  std::vector<std::pair<std::string, std::filesystem::path>> labelled;
  for (const auto& run : runs) {
    const auto eq = run.find('=');
    if (eq != std::string::npos) {
      labelled.emplace_back(run.substr(0, eq), run.substr(eq + 1));
    } else {
      labelled.emplace_back(std::filesystem::path(run).filename().string(), run);
    }
  }
  write_text_file_atomic(out, eval::training_curves_svg(labelled, "Training curves"));
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

Command add_train_command(CLI::App& app, CommonOptions& common, int argc, char** argv) {
  auto options = std::make_shared<TrainOptions>();
  for (int i = 0; i < argc; ++i) options->command += (i ? " " : "") + std::string(argv[i]);
  auto& config = options->config;
  auto* trainer = app.add_subcommand("train", "Train a learned method (DQN) and write its model, checkpoints and curves");
  add_catalog_option(*trainer, common);
  std::string learned_names;
  for (const auto& m : learning::learned_methods()) learned_names += (learned_names.empty() ? "" : ", ") + m.name;
  trainer->add_option("--method", options->method, learned_names)->capture_default_str();
  trainer->add_option("--subset", config.subset, "Catalog subset the sequences are drawn from")->capture_default_str();
  trainer->add_option("--hours", config.hours, "Total training time, resumed runs included")->capture_default_str();
  trainer->add_option("--max-steps", config.max_env_steps, "Stop after this many environment steps (0: no limit)")->check(whole_number())->capture_default_str();
  trainer->add_option("--out", config.out, "Output folder (model.pt, checkpoint.pt, metrics.csv, train.json)")->required();
  trainer->add_flag("--resume", config.resume, "Continue the run in --out from its last checkpoint");
  trainer->add_option("--init-from", config.init_from, "Start from this model.pt (e.g. a trained irbpp for opa) instead of random weights");
  trainer->add_option("--teacher", config.teacher, "A model.pt whose policy, under hard safety, plays a share of the episodes as demonstrations (DQfD)");
  trainer->add_option("--teacher-share", config.teacher_share, "Share of the episodes the teacher plays")->capture_default_str();
  trainer->add_option_function<double>(
      "--teacher-max-fragile-load-kg", [&config](double kg) { config.teacher_max_fragile_load_kg = kg; },
      "The teacher puts no more than this load on any fragile object (default: no limit)");
  trainer->add_flag("--teacher-labels", config.teacher_labels,
                    "The teacher also labels each step of the learner's own episodes with its choice (DAgger)");
  trainer->add_option("--teacher-margin-cm", config.teacher_margin_m, "The teacher's planning margin beyond d_close, in cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");
  trainer->add_option("--expert-margin", config.expert_margin, "Margin of the expert loss, Q units")->capture_default_str();
  trainer->add_option("--expert-weight", config.expert_weight, "Weight of the expert loss")->capture_default_str();
  trainer->add_option("--seed", config.seed, "Seed of sequences, exploration and initial weights")->check(whole_number())->capture_default_str();
  trainer->add_option("--physics", config.physics, "none (default, fast) or bullet")->capture_default_str();
  auto& dr = config.randomization;
  const auto range_option = [trainer](const char* name, double& lo, double& hi, const char* what) {
    trainer->add_option_function<std::vector<double>>(name, [&lo, &hi](const std::vector<double>& v) { lo = v[0]; hi = v[1]; }, what)
        ->delimiter(',')->expected(2);
  };
  range_option("--dr-friction", dr.friction_min, dr.friction_max, "Physics randomisation: friction range LO,HI per episode");
  range_option("--dr-restitution", dr.restitution_min, dr.restitution_max, "Physics randomisation: restitution range LO,HI per episode");
  range_option("--dr-mass", dr.mass_scale_min, dr.mass_scale_max, "Physics randomisation: mass scale range LO,HI per object");
  trainer->add_option("--envs", config.envs, "Environments stepped in parallel")->check(whole_number())->capture_default_str();
  trainer->add_option("--workers", config.workers, "Threads (0: one per core)")->check(whole_number())->capture_default_str();
  trainer->add_option("--lr", config.learning_rate, "Adam learning rate")->capture_default_str();
  trainer->add_option("--batch", config.batch_size, "Batch size")->check(whole_number())->capture_default_str();
  trainer->add_option("--gamma", config.gamma, "Discount")->capture_default_str();
  trainer->add_option("--n-step", config.n_step, "Steps of the n-step return")->check(whole_number())->capture_default_str();
  trainer->add_option("--replay", config.replay_capacity, "Replay memory capacity (transitions)")->check(whole_number())->capture_default_str();
  trainer->add_option("--warmup", config.warmup, "Transitions collected before learning")->check(whole_number())->capture_default_str();
  trainer->add_option("--epsilon-decay", config.epsilon_decay_steps, "Environment steps of the epsilon decay")->check(whole_number())->capture_default_str();
  trainer->add_option("--epsilon-start", config.epsilon_start, "Initial epsilon")->capture_default_str();
  trainer->add_option("--epsilon-end", config.epsilon_end, "Final epsilon")->capture_default_str();
  trainer->add_option("--target-update", config.target_update, "Learning steps between target copies")->check(whole_number())->capture_default_str();
  trainer->add_option("--learn-steps", config.learn_steps_per_iteration, "Learning steps per parallel environment step")
      ->check(whole_number())
      ->capture_default_str();
  trainer->add_option("--checkpoint-minutes", config.checkpoint_minutes, "Minutes between checkpoints")->capture_default_str();
  trainer->add_option("--log-seconds", config.log_seconds, "Seconds between metrics rows")->capture_default_str();
  trainer->add_option("--theta", options->theta, "Reward weight of compactness (default: the method's)");
  trainer->add_option("--lambda", options->lambda, "Reward weight of the fragility term (default: the method's)");
  trainer->add_option("--beta", options->beta, "Reward weight of the avoidance term (default: the method's)");
  add_sequence_options(*trainer, config.sequence_length, &config.buffer_size);
  add_container_options(*trainer, common);
  trainer->add_option("--close-cm", config.metrics.close_distance_m, "d_close of the reward and avoidance features, in cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");
  add_dist_options(*trainer, options->dist);
  return {trainer, [&common, options] { return run_train(common, *options); }};
}

Command add_plot_training_command(CLI::App& app) {
  auto runs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* plot = app.add_subcommand("plot-training", "Plot training curves (metrics.csv of train folders) as SVG");
  plot->add_option("runs", *runs, "Train folders, optionally label=folder")->required();
  plot->add_option("--out", *out, "SVG file to write")->required();
  return {plot, [runs, out] { return run_plot_training(*runs, *out); }};
}

}  // namespace opapack::cli
