#pragma once
// Option groups that several commands share, and the set-up they feed. Each group declares its
// options once, with one help text and one default, for every command that takes it.

#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/distributed.hpp"
#include "opapack/eval/evaluation.hpp"

namespace opapack::cli {

/// What every command that reads the catalog or packs shares.
struct CommonOptions {
  std::vector<std::string> catalogs;  ///< extra catalog files
  std::vector<double> container_cm = {32, 32, 30};
  double cell_cm = 1.0;
  bool json_output = false;
};

/// CLI11 transform: options are given in cm, the configs hold metres.
std::string centimetres_to_metres(const std::string& cm);

/// CLI11 check for counts, seeds and sizes: digits only, and within 0..2^64-1. CLI11 itself
/// reads "-1" into an unsigned option as 2^64-1 and clamps a value past it.
CLI::Validator whole_number();

/// --catalog (repeatable).
void add_catalog_option(CLI::App& app, CommonOptions& common);
/// --container-cm W,L,H and --cell-cm.
void add_container_options(CLI::App& app, CommonOptions& common);
/// --sequence-length and, when `buffer` is given, --buffer.
void add_sequence_options(CLI::App& app, std::size_t& sequence_length, std::size_t* buffer);
/// --friction, --restitution and --settle (the physics mode itself is each command's own).
void add_physics_parameter_options(CLI::App& app, eval::PhysicsParameters& physics);
/// --models, defaulting to the installed or the project's models (their `models_subfolder`, when
/// given: the cell's are in models/cell).
void add_models_option(CLI::App& app, std::filesystem::path& models_dir, const std::string& models_subfolder = "");
/// --safety, --lookahead-depth, --lookahead-width, --safety-margin-cm, --boxes, --box-assignment
/// and --rules.
void add_safety_options(CLI::App& app, eval::RunConfig& run);
/// Every option of a run (pack and eval): the groups above plus --subset, --seed, --physics and
/// --close-cm.
void add_run_options(CLI::App& app, CommonOptions& common, eval::RunConfig& run);

/// The distributed job's options (docs/scale.md): --dist-world, --dist-rank, --dist-master
/// HOST:PORT and --dist-timeout, into `dist`.
void add_dist_options(CLI::App& app, DistConfig& dist);
/// Joins the job when `dist` has more than one rank (learning::join_job), else null.
/// @throws as join_job.
std::unique_ptr<Communicator> join_if_distributed(const DistConfig& dist);

/// Fills the run's container, cell, cache folder and rules from the parsed options.
/// @throws Error(kInput) naming the rules file and field at fault.
void apply_common(const CommonOptions& common, eval::RunConfig& run);

/// The built-in catalog, the data home's imports and the --catalog files.
catalog::Catalog load_catalog(const CommonOptions& common);

/// The files a run reads, which no output may replace.
std::vector<std::string> inputs_of(const CommonOptions& common, const eval::RunConfig& run);

/// Where status lines go: stderr when one of `outputs` is `-` (standard output carries that
/// file), else stdout.
std::FILE* status_stream(std::initializer_list<const std::string*> outputs);

/// Refuses to write over a file that was given as an input.
/// @throws Error(kUsage) naming the output.
void check_output(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace opapack::cli
