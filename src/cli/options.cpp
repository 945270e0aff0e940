#include "options.hpp"

#include <charconv>
#include <cstdint>
#include <limits>
#include <system_error>

#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"
#include "opapack/learning/distributed.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/packing/rules.hpp"

namespace opapack::cli {
namespace fs = std::filesystem;

std::string centimetres_to_metres(const std::string& cm) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(cm, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cm.size()) throw CLI::ValidationError("'" + cm + "' is not a length in cm");
  return std::to_string(value / 100.0);
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
          return "'" + text + "' is not a whole number in 0.." + std::to_string(std::numeric_limits<std::uint64_t>::max());
        }
        return "";
      },
      "UINT", "whole number");
}

void add_dist_options(CLI::App& app, DistConfig& dist) {
  app.add_option("--dist-world", dist.world, "Ranks (processes) of a distributed job; 1: this process alone")
      ->check(whole_number())->capture_default_str()->group("Distributed");
  app.add_option("--dist-rank", dist.rank, "This process's rank in the job, 0..world-1 (rank 0 hosts the rendezvous and writes)")
      ->check(whole_number())->capture_default_str()->group("Distributed");
  app.add_option_function<std::string>("--dist-master", [&dist](const std::string& text) { parse_master(text, dist); },
                                       "HOST:PORT of rank 0's rendezvous store (default 127.0.0.1:29500)")
      ->group("Distributed");
  app.add_option("--dist-timeout", dist.peer_timeout_s, "Seconds without a rank's heartbeat (or its joining) before the job stops")
      ->capture_default_str()->group("Distributed");
}

std::unique_ptr<Communicator> join_if_distributed(const DistConfig& dist) {
  dist.validate();
  return dist.distributed() ? learning::join_job(dist) : nullptr;
}

void add_catalog_option(CLI::App& app, CommonOptions& common) {
  app.add_option("--catalog", common.catalogs, "Extra catalog file (.json or .csv); repeatable");
}

void add_container_options(CLI::App& app, CommonOptions& common) {
  app.add_option("--container-cm", common.container_cm, "Container inner size W,L,H in cm")
      ->delimiter(',')->expected(3)->capture_default_str();
  app.add_option("--cell-cm", common.cell_cm, "Heightmap cell side in cm")->capture_default_str();
}

void add_sequence_options(CLI::App& app, std::size_t& sequence_length, std::size_t* buffer) {
  app.add_option("--sequence-length", sequence_length, "Objects per sequence")->check(whole_number())->capture_default_str();
  if (buffer != nullptr) app.add_option("--buffer", *buffer, "Objects visible at once (k)")->check(whole_number())->capture_default_str();
}

void add_physics_parameter_options(CLI::App& app, eval::PhysicsParameters& physics) {
  app.add_option("--friction", physics.friction, "Coulomb friction in physics mode")->capture_default_str();
  app.add_option("--restitution", physics.restitution, "Restitution in physics mode, 0..1")->capture_default_str();
  app.add_option("--settle", physics.settle,
                 "Physics settling: fast (objects at rest stay static until touched) or full (the slower reference)")
      ->capture_default_str();
}

void add_models_option(CLI::App& app, fs::path& models_dir, const std::string& models_subfolder) {
  const fs::path default_dir = models_subfolder.empty() ? learning::default_models_dir() : learning::default_models_dir() / models_subfolder;
  if (!models_subfolder.empty()) models_dir = default_dir;
  app.add_option("--models", models_dir, "Folder of the learned methods' models (<dir>/<method>/model.pt)")->default_str(default_dir.string());
}

void add_safety_options(CLI::App& app, eval::RunConfig& run) {
  app.add_option("--safety", run.safety,
                 "none (each method alone) or hard (no placement breaks an avoidance or load rule; plans ahead, puts aside)")
      ->capture_default_str();
  app.add_option("--lookahead-depth", run.safety_options.lookahead_depth,
                 "Hard safety: placements looked at per branch, the choice included (1: the one-step mask), 1..4")
      ->capture_default_str();
  app.add_option("--lookahead-width", run.safety_options.lookahead_width, "Hard safety: safe choices tried per search node, 1..16")
      ->capture_default_str();
  app.add_option("--safety-margin-cm", run.safety_options.margin_m,
                 "Hard safety: distance kept beyond d_close when planning, in cm (settling closes planned gaps)")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("0");
  app.add_option_function<std::string>(
         "--boxes",
         [&run](const std::string& value) {
           if (value == "auto") {
             run.boxes_auto = true;
             return;
           }
           std::size_t used = 0;
           long long n = 0;
           try {
             n = std::stoll(value, &used);
           } catch (const std::exception&) {
             used = 0;
           }
           if (used == 0 || used != value.size() || n < 1) throw CLI::ValidationError("--boxes: '" + value + "' is not a count >= 1 or auto");
           run.max_boxes = static_cast<std::size_t>(n);
         },
         "Boxes per sequence: N (at most N, a new one when nothing has a place in the open ones) or auto (as many as needed)")
      ->default_str("1");
  app.add_option_function<std::string>(
         "--box-assignment",
         [&run](const std::string& value) {
           if (value == "first") {
             run.box_assignment = packing::BoxAssignment::kFirstBox;
           } else if (value == "hungarian") {
             run.box_assignment = packing::BoxAssignment::kHungarian;
           } else {
             throw CLI::ValidationError("--box-assignment: unknown '" + value + "' (known: first, hungarian)");
           }
         },
         "With several boxes: first (the first open box with a place) or hungarian (objects to boxes by the methods' scores)")
      ->default_str("first");
  app.add_option("--rules", run.rules_file, "Rules file (JSON, docs/cli.md): avoidance pairs and load limits, added to or replacing the defaults");
}

void add_run_options(CLI::App& app, CommonOptions& common, eval::RunConfig& run) {
  add_catalog_option(app, common);
  add_safety_options(app, run);
  app.add_option("--subset", run.subset, "kitchen, hardware_stationery, daily_necessities, all, or an imported subset (ycb, or one a catalog names)")
      ->capture_default_str();
  app.add_option("--seed", run.seed, "Seed of the sequence generator")->check(whole_number())->capture_default_str();
  add_sequence_options(app, run.sequence_length, &run.episode.buffer_size);
  app.add_option("--physics", run.physics, "Physics mode: none or bullet")->capture_default_str();
  add_physics_parameter_options(app, run.physics_parameters);
  add_container_options(app, common);
  app.add_option("--close-cm", run.metrics.close_distance_m, "Close-pair distance d_close in cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");
  add_models_option(app, run.models_dir);
}

void apply_common(const CommonOptions& common, eval::RunConfig& run) {
  if (!run.rules_file.empty()) run.rules = packing::load_rules(run.rules_file);
  run.cache_dir = catalog::data_home() / "cache";
  run.container.width_m = common.container_cm[0] / 100.0;
  run.container.length_m = common.container_cm[1] / 100.0;
  run.container.height_m = common.container_cm[2] / 100.0;
  run.container.cell_m = common.cell_cm / 100.0;
}

catalog::Catalog load_catalog(const CommonOptions& common) {
  std::vector<fs::path> extra(common.catalogs.begin(), common.catalogs.end());
  return catalog::load_default_catalog(extra);
}

std::vector<std::string> inputs_of(const CommonOptions& common, const eval::RunConfig& run) {
  auto inputs = common.catalogs;
  if (!run.rules_file.empty()) inputs.push_back(run.rules_file);
  return inputs;
}

std::FILE* status_stream(std::initializer_list<const std::string*> outputs) {
  for (const std::string* out : outputs) {
    if (*out == "-") return stderr;
  }
  return stdout;
}

void check_output(const std::string& out, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (fs::exists(out, ec) && fs::equivalent(out, in, ec)) throw_usage("output " + out + " is also an input; refusing to overwrite it");
  }
}

}  // namespace opapack::cli
