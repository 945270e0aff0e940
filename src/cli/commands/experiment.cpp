// opapack experiment: one of the paper's experiments, resumable, with its table and plots.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "opapack/eval/experiment.hpp"

namespace opapack::cli {
namespace {

int run_experiment(const CommonOptions& common, eval::ExperimentConfig config, const DistConfig& dist) {
  apply_common(common, config.run);
  const auto cat = load_catalog(common);
  const auto job = join_if_distributed(dist);
  config.communicator = job.get();
  const auto result = eval::run_experiment(cat, config);
  if (dist.rank != 0) {  // rank 0 writes the tables and plots
    std::printf("rank %zu of %zu: done, rank 0 writes %s\n", dist.rank, dist.world, config.out.string().c_str());
    return 0;
  }
  eval::write_experiment(result);
  std::fputs(eval::experiment_markdown(result).c_str(), stdout);
  const auto base = config.out / config.name;
  std::printf("\n%s in %.1f s (%zu sequence results read back from an earlier run)\nwrote %s.{md,csv,json,svg,png}\n",
              config.name.c_str(), result.wall_s, result.resumed_sequences, base.string().c_str());
  return 0;
}

}  // namespace

Command add_experiment_command(CLI::App& app, CommonOptions& common) {
  auto config = std::make_shared<eval::ExperimentConfig>();
  auto dist = std::make_shared<DistConfig>();
  std::string names;
  for (const auto& e : eval::experiments()) names += (names.empty() ? "" : ", ") + e.name;
  auto* experiment = app.add_subcommand("experiment", "Run one of the paper's experiments (resumable) and write its table and plots");
  experiment->add_option("name", config->name, "Experiment: " + names)->required();
  add_catalog_option(*experiment, common);
  experiment->add_option("--sequences", config->sequences, "Sequences per subset")->check(whole_number())->capture_default_str();
  experiment->add_option("--seed", config->seed, "Seed of the sequence generator")->check(whole_number())->capture_default_str();
  experiment->add_option("--out", config->out, "Folder for records, tables and plots (a killed run resumes from it)")->required();
  experiment->add_option("--workers", config->workers, "Threads (0: one per core)")->check(whole_number())->capture_default_str();
  experiment->add_option("--methods", config->methods, "Methods instead of the experiment's own (comma-separated)")->delimiter(',');
  experiment->add_option("--physics", config->physics,
                         "none or bullet instead of the experiment's own (table2, table5, physics and timing: bullet)");
  add_physics_parameter_options(*experiment, config->run.physics_parameters);
  add_sequence_options(*experiment, config->run.sequence_length, &config->run.episode.buffer_size);
  add_container_options(*experiment, common);
  add_models_option(*experiment, config->run.models_dir);
  add_safety_options(*experiment, config->run);
  add_dist_options(*experiment, *dist);
  return {experiment, [&common, config, dist] { return run_experiment(common, *config, *dist); }};
}

}  // namespace opapack::cli
