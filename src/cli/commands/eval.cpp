// opapack eval: several methods on the same seeded sequences, as a table and a report.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "opapack/core/io.hpp"
#include "opapack/eval/evaluation.hpp"

namespace opapack::cli {
namespace {

struct EvalOptions {
  eval::EvalConfig config;
  DistConfig dist;
  std::string out;
};

int run_eval(const CommonOptions& common, EvalOptions options) {
  auto& config = options.config;
  apply_common(common, config.run);
  check_output(options.out, inputs_of(common, config.run));
  const auto cat = load_catalog(common);
  const auto job = join_if_distributed(options.dist);
  config.communicator = job.get();
  const auto report = eval::run_evaluation(cat, config);
  if (options.dist.rank != 0) {  // rank 0 prints and writes the job's report
    std::printf("rank %zu of %zu: done, rank 0 has the report\n", options.dist.rank, options.dist.world);
    return 0;
  }
  std::FILE* status = status_stream({&options.out});
  std::fprintf(status, "%zu sequences of %zu objects from '%s', seed %llu, physics %s, %.1f s\n", config.sequences,
              config.run.sequence_length, config.run.subset.c_str(), static_cast<unsigned long long>(config.run.seed),
              config.run.physics.c_str(), report.wall_s);
  std::fputs(eval::format_table(report).c_str(), status);
  if (!options.out.empty()) {
    write_json_file(options.out, eval::report_json(report));
    std::fprintf(status, "wrote %s\n", options.out.c_str());
  }
  return 0;
}

}  // namespace

Command add_eval_command(CLI::App& app, CommonOptions& common) {
  auto options = std::make_shared<EvalOptions>();
  auto& config = options->config;
  auto* evaluate = app.add_subcommand("eval", "Evaluate methods on the same seeded sequences");
  add_run_options(*evaluate, common, config.run);
  evaluate->add_option("--methods", config.methods, "Comma-separated methods")->delimiter(',')->capture_default_str();
  evaluate->add_option("--sequences", config.sequences, "Number of sequences")->check(whole_number())->capture_default_str();
  evaluate->add_option("--workers", config.workers, "Threads (0: one per core)")->check(whole_number())->capture_default_str();
  evaluate->add_option("--out", options->out, "Report JSON file");
  add_dist_options(*evaluate, options->dist);
  evaluate->add_flag("--audit-avoidance", config.audit_avoidance,
                     "Class each placement that breaks an avoidance pair as avoidable or forced (no safe candidate)");
  return {evaluate, [&common, options] { return run_eval(common, *options); }};
}

}  // namespace opapack::cli
