// The opapack command: one file per command under commands/, the option groups they share in
// options.hpp. It uses the public API of the library modules only.
//
// Exit codes: 0 success, 1 internal error, 2 usage error (bad option, unknown method or
// subset), 3 bad input file or value, 4 an output could not be written, 5 a remote service or a
// rank of a distributed job did not answer.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands/commands.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/version.hpp"

int main(int argc, char** argv) {
  using namespace opapack;
  CLI::App app{"opapack: object-property-aware robotic bin packing"};
  app.set_version_flag("--version", std::string(version()) + " (" + git_commit() + ")");
  app.require_subcommand(1);
  // One line, like every other error (CLI11's default adds a second "Run with --help" line).
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return "opapack: error: " + std::string(e.what()) + " (see --help)\n"; });
  app.footer("Exit codes: 0 success, 1 internal error, 2 usage error, 3 bad input, 4 output not written, 5 a remote service or rank did not answer.");
  cli::CommonOptions common;
  std::vector<cli::Command> commands = {
      cli::add_pack_command(app, common),
      cli::add_eval_command(app, common),
      cli::add_experiment_command(app, common),
      cli::add_train_command(app, common, argc, argv),
      cli::add_plot_training_command(app),
  };
  for (auto& command : cli::add_catalog_commands(app, common)) commands.push_back(std::move(command));
  commands.push_back(cli::add_recognize_command(app));
  commands.push_back(cli::add_cell_command(app, common));
  commands.push_back(cli::add_serve_command(app, common));
  try {
    app.parse(argc, argv);
    for (const auto& command : commands) {
      if (command.subcommand->parsed()) return command.run();
    }
    return 0;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : exit_code(ErrorKind::kUsage);  // CLI11 prints the message
  } catch (const Error& e) {
    std::fprintf(stderr, "opapack: error: %s\n", e.what());
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "opapack: internal error: %s\n", e.what());
    return 1;
  }
}
