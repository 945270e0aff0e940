#include "opapack/eval/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/named.hpp"
#include "opapack/core/version.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/viz/svg_plot.hpp"

namespace opapack::eval {
using nlohmann::json;

namespace {

const std::vector<std::string> kPaperSubsets = catalog::paper_subsets();

PaperFigure paper(double compactness, double avoidance, double pressure) { return {compactness, avoidance, pressure}; }

std::string percent(double share) {
  if (std::isnan(share)) return "";
  return fmt::format("{:.2f}%", share * 100.0);
}

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "";
  return fmt::format("{:.{}f}", v, decimals);
}

json number_or_null(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

const PaperFigure* paper_figure(const ExperimentSpec& spec, const std::string& subset, const std::string& method) {
  for (const auto& [key, figure] : spec.paper) {
    if (key.first == subset && key.second == method) return &figure;
  }
  return nullptr;
}

json variants_json(const ExperimentSpec& spec) {
  json out = json::array();
  for (const auto& v : spec.variants) {
    out.push_back({{"label", v.label}, {"friction", v.parameters.friction}, {"restitution", v.parameters.restitution}});
  }
  return out;
}

// What must match for a run to resume another: everything that changes the sequences or metrics.
json identity(const ExperimentConfig& c, const ExperimentSpec& spec) {
  const auto& k = c.run.container;
  json out = {{"experiment", spec.name},
          {"sequences", c.sequences},
          {"seed", c.seed},
          {"sequence_length", c.run.sequence_length},
          {"buffer_size", c.run.episode.buffer_size},
          {"close_distance_m", c.run.metrics.close_distance_m},
          {"container", {k.width_m, k.length_m, k.height_m, k.cell_m}},
          {"methods", spec.methods},
          {"subsets", spec.subsets},
          {"physics", spec.physics},
          {"physics_parameters", spec.physics == "none" ? json(nullptr)
                                                        : json{{"friction", c.run.physics_parameters.friction},
                                                               {"restitution", c.run.physics_parameters.restitution},
                                                               {"settle", c.run.physics_parameters.settle}}},
          {"models_dir", c.run.models_dir.string()},
          {"variants", variants_json(spec)}};
  // Recorded only when not the defaults, so that runs recorded before these existed resume.
  if (c.run.safety != "none") {
    out["safety"] = {{"mode", c.run.safety},
                     {"lookahead_depth", c.run.safety_options.lookahead_depth},
                     {"lookahead_width", c.run.safety_options.lookahead_width},
                     {"margin_m", c.run.safety_options.margin_m}};
  }
  if (!c.run.rules_file.empty()) out["rules"] = packing::rules_json(c.run.rules);
  if (c.run.several_boxes()) {
    out["boxes"] = {{"max", c.run.boxes_auto ? json("auto") : json(c.run.max_boxes)},
                    {"assignment", c.run.box_assignment == packing::BoxAssignment::kFirstBox ? "first" : "hungarian"}};
  }
  return out;
}

void check_same_run(const std::filesystem::path& file, const json& recorded, const json& wanted) {
  for (const auto& [key, value] : wanted.items()) {
    if (!recorded.contains(key) || recorded[key] != value) {
      throw_usage(file.string() + ": this folder holds a run with " + key + " = " +
                  (recorded.contains(key) ? recorded[key].dump() : std::string("(none)")) + ", not " + value.dump() +
                  "; choose another --out or the same settings to resume it");
    }
  }
}

// Per-sequence records of one subset: "method index metrics" lines, appended as they finish.
class SequenceLog {
 public:
  SequenceLog(std::filesystem::path path, const std::vector<std::string>& methods) : path_(std::move(path)) {
    std::ifstream in(path_);
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
      ++number;
      json row;
      try {
        row = json::parse(line);
      } catch (const json::exception&) {
        continue;  // a line cut short by a kill: that sequence runs again
      }
      const std::string source = path_.string() + " line " + std::to_string(number);
      const auto& method = json_member(row, "method", source, "record");
      const auto it = std::find(methods.begin(), methods.end(), method.is_string() ? method.get<std::string>() : "");
      if (it == methods.end()) throw_input(source, "method " + method.dump() + " is not one of this experiment's");
      const auto& index = json_member(row, "index", source, "record");
      if (!index.is_number_unsigned()) throw_input(source, "field 'record.index' is not a count: " + index.dump());
      known_[{static_cast<std::size_t>(it - methods.begin()), index.get<std::size_t>()}] =
          metrics_from_json(json_member(row, "metrics", source, "record"), source);
    }
    const bool cut_short = std::filesystem::exists(path_) && std::filesystem::file_size(path_) > 0 &&
                           [&] {
                             std::ifstream tail(path_, std::ios::binary);
                             tail.seekg(-1, std::ios::end);
                             return tail.get() != '\n';
                           }();
    out_.open(path_, std::ios::app);
    if (!out_) throw_output(path_.string(), "cannot append to it");
    if (cut_short) out_ << '\n';  // end the line a kill cut short, so the next record starts on its own
  }
  std::optional<packing::SequenceMetrics> known(std::size_t method, std::size_t index) const {
    const auto it = known_.find({method, index});
    if (it == known_.end()) return std::nullopt;
    return it->second;
  }
  std::size_t size() const { return known_.size(); }
  void append(const std::string& method, std::size_t index, const packing::SequenceMetrics& m) {
    out_ << json{{"method", method}, {"index", index}, {"metrics", metrics_json(m)}}.dump() << '\n';
    out_.flush();
    if (!out_) throw_output(path_.string(), "cannot append to it");
  }

 private:
  std::filesystem::path path_;
  std::map<std::pair<std::size_t, std::size_t>, packing::SequenceMetrics> known_;
  std::ofstream out_;
};

MethodSummary mean_over(const std::string& method, const std::vector<const MethodSummary*>& rows) {
  MethodSummary s;
  s.name = method;
  const auto n = static_cast<double>(rows.size());
  for (const auto* r : rows) {
    s.compactness += r->compactness / n;
    s.avoidance_accuracy += r->avoidance_accuracy / n;
    s.pressure_fragile_kg += r->pressure_fragile_kg / n;
    s.pressure_fragile_contact_kg += r->pressure_fragile_contact_kg / n;
    s.settle_ms += r->settle_ms / n;
    s.objects_packed += r->objects_packed / n;
    s.decision_ms += r->decision_ms / n;
    s.close_avoidance_pairs += r->close_avoidance_pairs / n;
    s.fallen += r->fallen / n;
    s.moved += r->moved / n;
    s.sequences_with_fragile += r->sequences_with_fragile;
  }
  return s;
}

}  // namespace

const std::vector<ExperimentSpec>& experiments() {
  static const std::vector<ExperimentSpec> specs = [] {
    const std::vector<std::string> table2_methods = {"firstfit", "dbl", "hm", "minz", "irbpp", "opa"};
    // The paper's Tables II, III and V (every figure measured in PyBullet), per subset and averaged.
    ExperimentSpec table2{"table2", "Table II: every method on each subset and on average", kPaperSubsets, true, table2_methods,
                          "bullet", false,
      {{{"average", "firstfit"}, paper(0.243, 0.7633, 3.10)},
       {{"hardware_stationery", "firstfit"}, paper(0.234, 0.8250, 3.92)},
       {{"daily_necessities", "firstfit"}, paper(0.226, 0.7750, 2.47)},
       {{"kitchen", "firstfit"}, paper(0.268, 0.6900, 2.91)},
       {{"average", "dbl"}, paper(0.288, 0.7883, 5.00)},
       {{"hardware_stationery", "dbl"}, paper(0.270, 0.8100, 6.82)},
       {{"daily_necessities", "dbl"}, paper(0.256, 0.8550, 3.43)},
       {{"kitchen", "dbl"}, paper(0.338, 0.7000, 4.76)},
       {{"average", "hm"}, paper(0.278, 0.8117, 4.86)},
       {{"hardware_stationery", "hm"}, paper(0.263, 0.8600, 6.29)},
       {{"daily_necessities", "hm"}, paper(0.242, 0.8700, 3.54)},
       {{"kitchen", "hm"}, paper(0.329, 0.7050, 4.75)},
       {{"average", "minz"}, paper(0.289, 0.7883, 4.93)},
       {{"hardware_stationery", "minz"}, paper(0.274, 0.8600, 7.13)},
       {{"daily_necessities", "minz"}, paper(0.258, 0.7900, 3.37)},
       {{"kitchen", "minz"}, paper(0.335, 0.7150, 4.31)},
       {{"average", "irbpp"}, paper(0.420, 0.5233, 5.07)},
       {{"hardware_stationery", "irbpp"}, paper(0.400, 0.6450, 6.55)},
       {{"daily_necessities", "irbpp"}, paper(0.418, 0.5250, 4.30)},
       {{"kitchen", "irbpp"}, paper(0.443, 0.4000, 4.36)},
       {{"average", "opa"}, paper(0.413, 0.9500, 3.58)},
       {{"hardware_stationery", "opa"}, paper(0.392, 0.9400, 3.76)},
       {{"daily_necessities", "opa"}, paper(0.415, 0.9400, 3.52)},
       {{"kitchen", "opa"}, paper(0.434, 0.9700, 3.45)}}};
    // The rungs were trained without physics, so the ladder is compared without it.
    ExperimentSpec table3{"table3", "Table III: the ablation ladder (+R_fragility, +R_avoidance, +property embedding, +map encoders)",
                          kPaperSubsets, true, {"irbpp-nophys", "irbpp-rf", "irbpp-rf-ra", "opa-prop", "opa-nophys"}, "none", false,
      {{{"average", "irbpp-nophys"}, paper(0.420, 0.5233, 5.07)},
       {{"hardware_stationery", "irbpp-nophys"}, paper(0.400, 0.6450, 6.55)},
       {{"daily_necessities", "irbpp-nophys"}, paper(0.418, 0.5250, 4.30)},
       {{"kitchen", "irbpp-nophys"}, paper(0.443, 0.4000, 4.36)},
       {{"average", "irbpp-rf"}, paper(0.419, 0.8333, 4.45)},
       {{"hardware_stationery", "irbpp-rf"}, paper(0.384, 0.8200, 4.73)},
       {{"daily_necessities", "irbpp-rf"}, paper(0.439, 0.8650, 4.89)},
       {{"kitchen", "irbpp-rf"}, paper(0.435, 0.8150, 3.72)},
       {{"average", "irbpp-rf-ra"}, paper(0.378, 0.9150, 4.23)},
       {{"hardware_stationery", "irbpp-rf-ra"}, paper(0.371, 0.8950, 4.68)},
       {{"daily_necessities", "irbpp-rf-ra"}, paper(0.408, 0.9100, 4.24)},
       {{"kitchen", "irbpp-rf-ra"}, paper(0.372, 0.9400, 3.40)},
       {{"average", "opa-prop"}, paper(0.412, 0.9250, 3.86)},
       {{"hardware_stationery", "opa-prop"}, paper(0.391, 0.9150, 4.26)},
       {{"daily_necessities", "opa-prop"}, paper(0.406, 0.9400, 3.76)},
       {{"kitchen", "opa-prop"}, paper(0.440, 0.9200, 3.56)},
       {{"average", "opa-nophys"}, paper(0.413, 0.9500, 3.58)},
       {{"hardware_stationery", "opa-nophys"}, paper(0.392, 0.9400, 3.76)},
       {{"daily_necessities", "opa-nophys"}, paper(0.415, 0.9400, 3.52)},
       {{"kitchen", "opa-nophys"}, paper(0.434, 0.9700, 3.45)}}};
    ExperimentSpec table5{"table5", "Table V: real scanned objects (YCB)", {"ycb"}, false, table2_methods, "bullet", false,
      {{{"ycb", "dbl"}, paper(0.441, 0.8300, 1.75)},
       {{"ycb", "hm"}, paper(0.430, 0.8600, 1.51)},
       {{"ycb", "minz"}, paper(0.446, 0.8750, 1.63)},
       {{"ycb", "irbpp"}, paper(0.606, 0.7100, 1.16)},
       {{"ycb", "opa"}, paper(0.585, 0.9450, 0.90)}}};
    ExperimentSpec physics{"physics", "Physics mode (Bullet): settled scenes, fallen and moved objects, contact pressure", {"all"},
                           false, table2_methods, "bullet", false, {}};
    ExperimentSpec timing{"timing", "Decision and settle time per method (one worker, so nothing shares a core)", {"all"}, false,
                          table2_methods, "bullet", true, {}};
    // The shipped irbpp and opa in worlds that differ from the one they were trained around.
    const auto world = [](const std::string& label, double friction, double restitution) {
      PhysicsParameters p;
      p.friction = friction;
      p.restitution = restitution;
      return PhysicsVariant{label, p};
    };
    ExperimentSpec robustness{"robustness", "Robustness: the learned methods in perturbed physics", kPaperSubsets, true,
                              {"irbpp", "opa"}, "bullet", false, {},
                              {world("default", 0.6, 0.05), world("friction_0.3", 0.3, 0.05), world("friction_0.9", 0.9, 0.05),
                               world("restitution_0.2", 0.6, 0.2)}};
    return std::vector<ExperimentSpec>{table2, table3, table5, physics, timing, robustness};
  }();
  return specs;
}

const ExperimentSpec& find_experiment(const std::string& name) { return find_named(experiments(), name, "experiment"); }

namespace {

// Creates the run folder with its record of the configuration, or checks that the record there
// is of the same run (which then resumes).
void open_run_folder(const std::filesystem::path& out, const json& wanted) {
  const auto record = out / "experiment.json";
  if (!std::filesystem::exists(record)) {
    std::filesystem::create_directories(out / "sequences");
    write_json_file(record, wanted);
    return;
  }
  json recorded;
  try {
    recorded = json::parse(read_text_file(record));
  } catch (const json::exception& e) {
    throw_input(record.string(), std::string("not JSON: ") + e.what());
  }
  check_same_run(record, recorded, wanted);
}

}  // namespace

ExperimentResult run_experiment(const catalog::Catalog& catalog, const ExperimentConfig& config) {
  ExperimentSpec spec = find_experiment(config.name);
  if (!config.methods.empty()) spec.methods = config.methods;
  if (!config.physics.empty()) spec.physics = config.physics;
  RunConfig checked = config.run;
  checked.physics = spec.physics;
  checked.validate();  // an unknown physics mode or parameter fails before the run folder exists
  if (config.sequences == 0) throw_usage("number of sequences must be at least 1");
  if (config.out.empty()) throw_usage("an experiment needs --out DIR for its records and tables");
  for (const auto& subset : spec.subsets) {
    if (catalog.subset_indices(subset).empty()) {
      throw_input(subset, "subset '" + subset + "' has no objects" +
                              (subset == "ycb" ? std::string(" (import the scans first: opapack catalog import --ycb DIR)") : ""));
    }
  }
  // A missing model or unknown name must fail before the run folder exists, or it leaves an empty one behind.
  for (const auto& method : spec.methods) make_run_policy(method, config.run);
  const auto start = std::chrono::steady_clock::now();
  // In a distributed job only rank 0 reads and writes the run folder; the others run episodes.
  const bool writer = config.communicator == nullptr || config.communicator->rank() == 0;
  if (writer) open_run_folder(config.out, identity(config, spec));
  ExperimentResult result;
  result.config = config;
  result.spec = spec;
  const std::vector<PhysicsVariant> worlds =
      spec.variants.empty() ? std::vector<PhysicsVariant>{{"", config.run.physics_parameters}} : spec.variants;
  for (const auto& world : worlds) {
    const auto records = world.label.empty() ? config.out / "sequences" : config.out / "sequences" / world.label;
    if (writer) std::filesystem::create_directories(records);
    const std::size_t first_cell = result.cells.size();
    for (const auto& subset : spec.subsets) {
      EvalConfig eval;
      eval.run = config.run;
      eval.run.subset = subset;
      eval.run.seed = config.seed;
      eval.run.physics = spec.physics;
      // A variant sets the world (friction, restitution); the settle mode stays the run's.
      eval.run.physics_parameters.friction = world.parameters.friction;
      eval.run.physics_parameters.restitution = world.parameters.restitution;
      eval.methods = spec.methods;
      eval.sequences = config.sequences;
      eval.workers = spec.one_worker ? 1 : config.workers;
      eval.progress = config.progress;
      eval.communicator = config.communicator;
      std::optional<SequenceLog> log;
      EvalHooks hooks;
      if (writer) {
        log.emplace(records / (subset + ".jsonl"), spec.methods);
        result.resumed_sequences += log->size();
        hooks.known = [&](std::size_t m, std::size_t i) { return log->known(m, i); };
        hooks.finished = [&](std::size_t m, std::size_t i, const packing::SequenceMetrics& metrics) { log->append(spec.methods[m], i, metrics); };
      }
      EvalReport report = run_evaluation(catalog, eval, hooks);
      for (std::size_t m = 0; m < spec.methods.size(); ++m) {
        report.methods[m].name = spec.methods[m];
        result.cells.push_back({subset, spec.methods[m], world.label, std::move(report.methods[m])});
      }
    }
    if (spec.average) {
      for (const auto& method : spec.methods) {
        std::vector<const MethodSummary*> rows;
        for (std::size_t c = first_cell; c < result.cells.size(); ++c) {
          if (result.cells[c].method == method) rows.push_back(&result.cells[c].summary);
        }
        result.cells.push_back({"average", method, world.label, mean_over(method, rows)});
      }
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string experiment_markdown(const ExperimentResult& result) {
  const bool physics = result.spec.physics != "none";
  std::ostringstream md;
  md << "# " << result.spec.title << "\n\n"
     << result.config.sequences << " sequences of " << result.config.run.sequence_length << " objects per subset, seed "
     << result.config.seed << ", physics " << result.spec.physics << ", buffer " << result.config.run.episode.buffer_size
     << ", d_close " << fixed(result.config.run.metrics.close_distance_m * 100.0, 1) << " cm. Paper: its figure where it reports one.\n\n";
  const bool variants = !result.spec.variants.empty();
  md << (variants ? "| physics " : "") << "| subset | method | compactness | avoid. acc. | press. on frag. (kg) |";
  if (physics) md << " contact press. (kg) | fallen | moved | settle (ms) |";
  md << " packed | decision (ms) | paper compactness | paper avoid. acc. | paper press. (kg) |\n" << (variants ? "|---" : "")
     << "|---|---|---|---|---|";
  if (physics) md << "---|---|---|---|";
  md << "---|---|---|---|---|\n";
  for (const auto& cell : result.cells) {
    const auto& s = cell.summary;
    const PaperFigure* p = paper_figure(result.spec, cell.subset, cell.method);
    if (variants) md << "| " << cell.variant << " ";
    md << "| " << cell.subset << " | " << cell.method << " | " << fixed(s.compactness, 3) << " | " << percent(s.avoidance_accuracy)
       << " | " << fixed(s.pressure_fragile_kg, 2) << " |";
    if (physics) {
      md << " " << fixed(s.pressure_fragile_contact_kg, 2) << " | " << fixed(s.fallen, 2) << " | " << fixed(s.moved, 2) << " | "
         << fixed(s.settle_ms, 2) << " |";
    }
    md << " " << fixed(s.objects_packed, 1) << " | " << fixed(s.decision_ms, 2) << " | " << (p ? fixed(p->compactness, 3) : "") << " | "
       << (p ? percent(p->avoidance_accuracy) : "") << " | " << (p ? fixed(p->pressure_fragile_kg, 2) : "") << " |\n";
  }
  return md.str();
}

std::string experiment_csv(const ExperimentResult& result) {
  std::ostringstream csv;
  csv << "variant,subset,method,compactness,avoidance_accuracy,pressure_fragile_kg,pressure_fragile_contact_kg,fallen,moved,"
         "objects_packed,decision_ms,settle_ms,sequences,paper_compactness,paper_avoidance_accuracy,paper_pressure_fragile_kg\n";
  const bool physics = result.spec.physics != "none";
  for (const auto& cell : result.cells) {
    const auto& s = cell.summary;
    const PaperFigure* p = paper_figure(result.spec, cell.subset, cell.method);
    const PaperFigure none;
    const PaperFigure& f = p ? *p : none;
    csv << cell.variant << ',' << cell.subset << ',' << cell.method << ',' << fixed(s.compactness, 6) << ',' << fixed(s.avoidance_accuracy, 6) << ','
        << fixed(s.pressure_fragile_kg, 6) << ',' << (physics ? fixed(s.pressure_fragile_contact_kg, 6) : "") << ','
        << (physics ? fixed(s.fallen, 4) : "") << ',' << (physics ? fixed(s.moved, 4) : "") << ',' << fixed(s.objects_packed, 4) << ','
        << fixed(s.decision_ms, 4) << ',' << (physics ? fixed(s.settle_ms, 4) : "") << ','
        << (cell.subset == "average" ? 0 : result.config.sequences) << ','
        << fixed(f.compactness, 6) << ',' << fixed(f.avoidance_accuracy, 6) << ',' << fixed(f.pressure_fragile_kg, 6) << '\n';
  }
  return csv.str();
}

json experiment_json(const ExperimentResult& result) {
  json rows = json::array();
  const bool physics = result.spec.physics != "none";
  for (const auto& cell : result.cells) {
    const auto& s = cell.summary;
    json row = {{"subset", cell.subset},
                {"method", cell.method},
                {"variant", cell.variant},
                {"compactness", s.compactness},
                {"avoidance_accuracy", s.avoidance_accuracy},
                {"pressure_fragile_kg", s.pressure_fragile_kg},
                {"objects_packed", s.objects_packed},
                {"decision_ms", s.decision_ms},
                {"close_avoidance_pairs", s.close_avoidance_pairs},
                {"sequences", cell.subset == "average" ? 0 : result.config.sequences}};
    if (physics) {
      row["pressure_fragile_contact_kg"] = s.pressure_fragile_contact_kg;
      row["fallen"] = s.fallen;
      row["moved"] = s.moved;
      row["settle_ms"] = s.settle_ms;
    }
    if (const PaperFigure* p = paper_figure(result.spec, cell.subset, cell.method)) {
      row["paper"] = {{"compactness", number_or_null(p->compactness)},
                      {"avoidance_accuracy", number_or_null(p->avoidance_accuracy)},
                      {"pressure_fragile_kg", number_or_null(p->pressure_fragile_kg)}};
    }
    rows.push_back(row);
  }
  return {{"format", "opapack-experiment"},
          {"version", 1},
          {"experiment", result.spec.name},
          {"title", result.spec.title},
          {"config", identity(result.config, result.spec)},
          {"rows", rows},
          {"resumed_sequences", result.resumed_sequences},
          {"wall_s", result.wall_s},
          {"opapack_version", version()},
          {"commit", git_commit()},
          {"machine", machine_json()},
          {"units", {{"compactness", "share of the container volume"},
                     {"avoidance_accuracy", "share of sequences"},
                     {"pressure_fragile_kg", "kg"},
                     {"decision_ms", "ms per decision, wall time"},
                     {"settle_ms", "ms per placement's settle, wall time (physics)"}}}};
}

void write_experiment(const ExperimentResult& result) {
  const auto base = result.config.out / result.spec.name;
  write_text_file_atomic(base.string() + ".md", experiment_markdown(result));
  write_text_file_atomic(base.string() + ".csv", experiment_csv(result));
  write_json_file(base.string() + ".json", experiment_json(result));

  // Plots: one panel per metric, methods along x, one bar per subset (and the paper's average).
  std::vector<std::string> groups = result.spec.methods, subsets;
  for (const auto& cell : result.cells) {
    if (std::find(subsets.begin(), subsets.end(), cell.subset) == subsets.end()) subsets.push_back(cell.subset);
  }
  const bool physics = result.spec.physics != "none";
  // Each panel names how to read its metric from our summary and, where the paper reports it,
  // from the paper's figure.
  struct PlotMetric {
    std::string title;
    std::function<double(const MethodSummary&)> ours;
    std::function<double(const PaperFigure&)> paper;
  };
  std::vector<PlotMetric> metrics;
  if (result.spec.name == "timing") {
    metrics = {{"decision time (ms)", [](const MethodSummary& s) { return s.decision_ms; }, nullptr}};
    if (physics) metrics.push_back({"settle time per placement (ms)", [](const MethodSummary& s) { return s.settle_ms; }, nullptr});
  } else {
    metrics = {{"compactness", [](const MethodSummary& s) { return s.compactness; }, [](const PaperFigure& p) { return p.compactness; }},
               {"avoidance accuracy", [](const MethodSummary& s) { return s.avoidance_accuracy; },
                [](const PaperFigure& p) { return p.avoidance_accuracy; }},
               {"pressure on fragile objects (kg)", [](const MethodSummary& s) { return s.pressure_fragile_kg; },
                [](const PaperFigure& p) { return p.pressure_fragile_kg; }}};
    if (physics) {
      metrics.push_back({"fallen objects per sequence", [](const MethodSummary& s) { return s.fallen; }, nullptr});
      metrics.push_back({"moved objects per sequence", [](const MethodSummary& s) { return s.moved; }, nullptr});
    }
  }
  std::vector<viz::BarPanel> panels;
  for (const PlotMetric& metric : metrics) {
    viz::BarPanel panel{metric.title, metric.title, groups, {}};
    // One bar per subset; with physics variants, one per variant on the average (or the only subset).
    const bool by_variant = !result.spec.variants.empty();
    std::vector<std::string> keys;
    if (by_variant) {
      for (const auto& v : result.spec.variants) keys.push_back(v.label);
    } else {
      keys = subsets;
    }
    const std::string summary_row = result.spec.average ? "average" : subsets.front();
    for (const auto& key : keys) {
      viz::BarSeries series{key, std::vector<double>(groups.size(), std::nan(""))};
      for (const auto& cell : result.cells) {
        if (by_variant ? (cell.variant != key || cell.subset != summary_row) : cell.subset != key) continue;
        const auto g = static_cast<std::size_t>(std::find(groups.begin(), groups.end(), cell.method) - groups.begin());
        series.values[g] = metric.ours(cell.summary);
      }
      panel.series.push_back(std::move(series));
    }
    if (metric.paper && !result.spec.paper.empty()) {
      const std::string& where = summary_row;
      viz::BarSeries series{"paper (" + where + ")", std::vector<double>(groups.size(), std::nan(""))};
      for (std::size_t g = 0; g < groups.size(); ++g) {
        if (const PaperFigure* p = paper_figure(result.spec, where, groups[g])) series.values[g] = metric.paper(*p);
      }
      panel.series.push_back(std::move(series));
    }
    panels.push_back(std::move(panel));
  }
  const std::string svg = viz::svg_bar_panels(panels, std::min<int>(3, static_cast<int>(panels.size())), result.spec.title);
  write_text_file_atomic(base.string() + ".svg", svg);
  viz::write_svg_as_png(svg, base.string() + ".png");
}

}  // namespace opapack::eval
