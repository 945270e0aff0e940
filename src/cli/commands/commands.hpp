#pragma once
// The opapack commands, one file each. A command adds its subcommand and options to the app and
// returns what runs it once the command line is parsed; the work itself is the modules'.

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "../options.hpp"

namespace opapack::cli {

/// A parsed subcommand and its action, which returns the exit code (errors are thrown as
/// opapack::Error and mapped to exit codes by main).
struct Command {
  CLI::App* subcommand = nullptr;
  std::function<int()> run;
};

Command add_pack_command(CLI::App& app, CommonOptions& common);
Command add_eval_command(CLI::App& app, CommonOptions& common);
Command add_experiment_command(CLI::App& app, CommonOptions& common);
/// `train` records its whole command line in train.json.
Command add_train_command(CLI::App& app, CommonOptions& common, int argc, char** argv);
Command add_plot_training_command(CLI::App& app);
/// catalog list, show, stats, import and export.
std::vector<Command> add_catalog_commands(CLI::App& app, CommonOptions& common);
Command add_recognize_command(CLI::App& app);
/// cell run.
Command add_cell_command(CLI::App& app, CommonOptions& common);
/// serve: the planning service.
Command add_serve_command(CLI::App& app, CommonOptions& common);

}  // namespace opapack::cli
