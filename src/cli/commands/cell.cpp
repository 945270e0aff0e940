// opapack cell run: the robot cell simulated end to end, perception in the loop (docs/cell.md).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "opapack/cell/cell_run.hpp"
#include "opapack/core/io.hpp"
#include "opapack/packing/model.hpp"

namespace opapack::cli {
namespace {

struct CellOptions {
  cell::CellRunConfig config;
  eval::RunConfig run;  ///< the planners' settings: models, close distance, rules, safety
  std::string subset = "ycb";
  bool no_noise = false;
  std::string out;
  std::string log;  ///< one JSON line per step
};

int run_cell(const CommonOptions& common, CellOptions options) {
  auto& config = options.config;
  eval::RunConfig& run = options.run;
  apply_common(common, run);
  // The cell's box, whatever --container-cm says: the planners plan on its grid.
  run.container = config.world.layout.box;
  run.subset = options.subset;
  run.physics = "bullet";
  config.world.sensor_noise = !options.no_noise;
  config.metrics = run.metrics;
  check_output(options.out, inputs_of(common, run));
  check_output(options.log, inputs_of(common, run));
  std::string steps;
  if (!options.log.empty()) config.on_step = [&steps](const nlohmann::json& step) { steps += step.dump() + "\n"; };
  config.validate();
  for (const auto& method : config.methods) (void)eval::make_run_policy(method, run);  // an unknown method fails before any work
  const auto cat = load_catalog(common);
  const auto pool = cat.subset_indices(options.subset);
  const packing::PackingModel model(cat, run.container, pool, config.workers, run.cache_dir, run.rules);
  auto report = cell::run_cell(model, pool, [&](const std::string& method) { return eval::make_run_policy(method, run); }, config);
  report.subset = options.subset;
  std::FILE* status = status_stream({&options.out});
  std::fprintf(status, "%zu sequences of %zu objects from '%s' in the cell, seed %llu, %.1f s\n", config.sequences, config.objects,
               options.subset.c_str(), static_cast<unsigned long long>(config.seed), report.wall_s);
  std::fputs(cell::cell_table(report).c_str(), status);
  if (!options.out.empty()) {
    write_json_file(options.out, report.to_json());
    std::fprintf(status, "wrote %s\n", options.out.c_str());
  }
  if (!options.log.empty()) {
    write_text_file_atomic(options.log, steps);
    std::fprintf(status, "wrote %s\n", options.log.c_str());
  }
  return 0;
}

}  // namespace

Command add_cell_command(CLI::App& app, CommonOptions& common) {
  auto options = std::make_shared<CellOptions>();
  auto& config = options->config;
  auto* cell = app.add_subcommand("cell", "The simulated robot cell");
  cell->require_subcommand(1);
  auto* run = cell->add_subcommand("run", "Pack sequences in the simulated cell: perception, planning, suction picks, physics");
  add_catalog_option(*run, common);
  add_models_option(*run, options->run.models_dir, "cell");  // trained for the cell's box and buffer
  run->add_option("--subset", options->subset, "Objects to draw from")->capture_default_str();
  run->add_option("--methods", config.methods, "Comma-separated methods")->delimiter(',')->capture_default_str();
  run->add_option("--sequences", config.sequences, "Number of sequences")->check(whole_number())->capture_default_str();
  run->add_option("--objects", config.objects, "Objects per sequence")->check(whole_number())->capture_default_str();
  run->add_option("--seed", config.seed, "Seed of the sequences, the buffer poses, the noise and the faults")
      ->check(whole_number())
      ->capture_default_str();
  run->add_option("--occlusion-rate", config.world.faults.occlusion, "Share of buffer scans with the arm's reflection over a region")
      ->capture_default_str();
  run->add_option("--suction-failure-rate", config.world.faults.suction, "Share of sealed picks that lose their vacuum")
      ->capture_default_str();
  run->add_flag("--no-noise", options->no_noise, "Render exact depth images (no noise, no dropped pixels)");
  run->add_option("--close-cm", options->run.metrics.close_distance_m, "d_close of the avoidance metric, cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");
  run->add_option("--workers", config.workers, "Sequences run in parallel (0: one per core)")->check(whole_number())->capture_default_str();
  run->add_option("--out", options->out, "Report JSON file");
  run->add_option("--log", options->log, "Step log: one JSON object per line and step");
  run->add_option("--frames", config.frames_dir, "Folder for each step's depth images (16-bit PNG, mm) and annotated PNG");
  return {run, [&common, options] { return run_cell(common, *options); }};
}

}  // namespace opapack::cli
