// The opapack command. It uses the public API of the library modules only.
//
// Exit codes: 0 success, 1 internal error, 2 usage error (bad option, unknown method or
// subset), 3 bad input file or value, 4 an output could not be written or a remote service did
// not answer.
#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>

#include "opapack/catalog/catalog.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/named.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/core/version.hpp"
#include "opapack/eval/evaluation.hpp"
#include "opapack/eval/experiment.hpp"
#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/validation.hpp"
#include "opapack/core/csv.hpp"
#include "opapack/properties/properties.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/learning/config.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/learning/trainer.hpp"
#include "opapack/viz/svg_plot.hpp"
#include "opapack/viz/gltf.hpp"
#include "opapack/viz/render.hpp"
#include "opapack/viz/viewer.hpp"
#include "opapack/recognition/name_parser.hpp"
#include "opapack/recognition/recognizer.hpp"
#include "opapack/recognition/scoring.hpp"
#include "opapack/recognition/vlm_backend.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace opapack;

namespace {

struct CommonOptions {
  std::vector<std::string> catalogs;  // extra catalog files
  std::vector<double> container_cm = {32, 32, 30};
  double cell_cm = 1.0;
  bool json_output = false;
};

// CLI11 transform: options are given in cm, the configs hold metres.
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

void add_catalog_option(CLI::App& app, CommonOptions& common) {
  app.add_option("--catalog", common.catalogs, "Extra catalog file (.json or .csv); repeatable");
}

// --safety, --lookahead-depth, --lookahead-width and --rules (read by apply_rules).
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
  app.add_option("--subset", run.subset, "kitchen, hardware_stationery, daily_necessities, all, or ycb once imported")
      ->capture_default_str();
  app.add_option("--seed", run.seed, "Seed of the sequence generator")->capture_default_str();
  app.add_option("--sequence-length", run.sequence_length, "Objects per sequence")->capture_default_str();
  app.add_option("--buffer", run.episode.buffer_size, "Objects visible at once (k)")->capture_default_str();
  app.add_option("--physics", run.physics, "Physics mode: none or bullet")->capture_default_str();
  app.add_option("--friction", run.physics_parameters.friction, "Coulomb friction in physics mode")->capture_default_str();
  app.add_option("--restitution", run.physics_parameters.restitution, "Restitution in physics mode, 0..1")->capture_default_str();
  app.add_option("--settle", run.physics_parameters.settle,
                 "Physics settling: fast (objects at rest stay static until touched) or full (the slower reference)")
      ->capture_default_str();
  app.add_option("--container-cm", common.container_cm, "Container inner size W,L,H in cm")
      ->delimiter(',')->expected(3)->capture_default_str();
  app.add_option("--cell-cm", common.cell_cm, "Heightmap cell side in cm")->capture_default_str();
  app.add_option("--close-cm", run.metrics.close_distance_m, "Close-pair distance d_close in cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");
  app.add_option("--models", run.models_dir, "Folder of the learned methods' models (<dir>/<method>/model.pt)")
      ->default_str(learning::default_models_dir().string());
}

void apply_container(const CommonOptions& common, eval::RunConfig& run) {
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

// The files a run reads, which no output may replace.
std::vector<std::string> inputs_of(const CommonOptions& common, const eval::RunConfig& run) {
  auto inputs = common.catalogs;
  if (!run.rules_file.empty()) inputs.push_back(run.rules_file);
  return inputs;
}

// Refuses to write over a file that was given as an input.
void check_output(const std::string& out, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (fs::exists(out, ec) && fs::equivalent(out, in, ec)) throw_usage("output " + out + " is also an input; refusing to overwrite it");
  }
}

std::string format_number(double v, int decimals = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

json object_summary(const catalog::CatalogObject& o) {
  const auto extent = o.mesh.bounds().extents();
  return {{"id", o.id},
          {"name", o.name},
          {"category", o.category},
          {"subset", o.subset},
          {"properties", properties::to_json(o.properties)},
          {"volume_m3", o.mass.volume_m3},
          {"weight_kg", o.weight_kg},
          {"extent_m", {extent.x(), extent.y(), extent.z()}}};
}

json object_detail(const catalog::CatalogObject& o) {
  json j = object_summary(o);
  json poses = json::array();
  for (const auto& p : o.poses) poses.push_back({{"probability", p.probability}, {"hull_facet", p.facet}});
  j["source"] = o.source;
  j["triangles"] = o.mesh.faces.size();
  j["watertight"] = o.watertight;
  j["mass_method"] = geometry::to_string(o.mass.method);
  j["center_of_mass_m"] = {o.mass.center_of_mass_m.x(), o.mass.center_of_mass_m.y(), o.mass.center_of_mass_m.z()};
  j["convex_parts"] = o.convex_parts.size();
  j["decomposition"] = catalog::to_string(o.decomposition);
  j["stable_poses"] = poses;
  j["warnings"] = o.warnings;
  if (o.measured_mass_kg) j["measured_mass_kg"] = *o.measured_mass_kg;
  return j;
}

int cmd_catalog_list(const CommonOptions& common, const std::string& subset) {
  const auto cat = load_catalog(common);
  json list = json::array();
  std::vector<std::size_t> indices;
  if (subset.empty()) {
    for (std::size_t i = 0; i < cat.size(); ++i) indices.push_back(i);
  } else {
    indices = cat.subset_indices(subset);
  }
  if (common.json_output) {
    for (auto i : indices) list.push_back(object_summary(cat.objects()[i]));
    std::cout << list.dump(2) << "\n";
    return 0;
  }
  std::printf("%-28s %-20s %-16s %10s %9s  %s\n", "id", "subset", "category", "volume_cm3", "weight_kg", "name");
  for (auto i : indices) {
    const auto& o = cat.objects()[i];
    std::printf("%-28s %-20s %-16s %10.1f %9.3f  %s\n", o.id.c_str(), o.subset.c_str(), o.category.c_str(),
                o.mass.volume_m3 * 1e6, o.weight_kg, o.name.c_str());
  }
  return 0;
}

int cmd_catalog_show(const CommonOptions& common, const std::string& id) {
  const auto cat = load_catalog(common);
  const json j = object_detail(cat.at(id));
  if (common.json_output) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << j["id"].get<std::string>() << ": " << j["name"].get<std::string>() << "\n";
  for (const auto& key : {"category", "subset", "source", "decomposition", "mass_method"}) {
    std::cout << "  " << key << ": " << j[key].get<std::string>() << "\n";
  }
  std::cout << "  volume: " << format_number(j["volume_m3"].get<double>() * 1e6, 1) << " cm^3, weight: "
            << format_number(j["weight_kg"].get<double>()) << " kg, watertight: " << (j["watertight"].get<bool>() ? "yes" : "no")
            << ", convex parts: " << j["convex_parts"] << ", stable poses: " << j["stable_poses"].size() << "\n";
  std::cout << "  properties:";
  for (const auto& [key, value] : j["properties"].items()) std::cout << " " << key << "=" << (value.is_string() ? value.get<std::string>() : value.dump());
  std::cout << "\n";
  for (const auto& w : j["warnings"]) std::cout << "  warning: " << w.get<std::string>() << "\n";
  return 0;
}

// What random 100-object sequences of a subset hold (200 seeded draws): the share with at
// least one avoidance pair, the share with at least 3 fragile objects, and the mean number of
// fragile objects.
struct SequenceMix {
  double with_avoidance_pair = 0;
  std::array<double, 4> with_rule{};  ///< per avoidance rule
  double with_3_fragile = 0;
  double fragile_mean = 0;
};

SequenceMix sequence_mix(const catalog::Catalog& cat, const std::vector<std::size_t>& pool) {
  Rng rng(1);
  SequenceMix mix;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<std::size_t> sequence(100);
    for (auto& s : sequence) s = pool[rng.uniform_index(pool.size())];
    unsigned rules = 0;
    int fragile = 0;
    for (std::size_t a = 0; a < sequence.size(); ++a) {
      fragile += cat.objects()[sequence[a]].properties.fragile ? 1 : 0;
      for (std::size_t b = a + 1; b < sequence.size() && rules != 15u; ++b) {
        rules |= properties::avoidance_mask(cat.objects()[sequence[a]].properties, cat.objects()[sequence[b]].properties);
      }
    }
    mix.with_avoidance_pair += rules != 0 ? 1 : 0;
    for (std::size_t r = 0; r < 4; ++r) mix.with_rule[r] += (rules >> r) & 1u;
    mix.with_3_fragile += fragile >= 3 ? 1 : 0;
    mix.fragile_mean += fragile;
  }
  // Counts to shares once, so the shares print exactly (0.985, not 0.98500000000000076).
  mix.with_avoidance_pair /= trials;
  for (auto& r : mix.with_rule) r /= trials;
  mix.with_3_fragile /= trials;
  mix.fragile_mean /= trials;
  return mix;
}

int cmd_catalog_stats(const CommonOptions& common) {
  const auto cat = load_catalog(common);
  json subsets = json::object();
  std::map<std::string, std::size_t> categories;
  for (const auto& o : cat.objects()) ++categories[o.category];
  for (const auto& [name, count] : cat.subset_counts()) {
    const auto pool = cat.subset_indices(name);
    json rates = json::object();
    for (auto flag : properties::kAllFlags) {
      std::size_t n = 0;
      for (auto i : pool) n += cat.objects()[i].properties.get(flag) ? 1u : 0u;
      rates[std::string(properties::flag_name(flag))] = static_cast<double>(n) / static_cast<double>(pool.size());
    }
    double vmin = 1e9, vmax = 0, wmin = 1e9, wmax = 0;
    for (auto i : pool) {
      vmin = std::min(vmin, cat.objects()[i].mass.volume_m3), vmax = std::max(vmax, cat.objects()[i].mass.volume_m3);
      wmin = std::min(wmin, cat.objects()[i].weight_kg), wmax = std::max(wmax, cat.objects()[i].weight_kg);
    }
    std::set<std::string> subset_categories;
    for (auto i : pool) subset_categories.insert(cat.objects()[i].category);
    const SequenceMix mix = sequence_mix(cat, pool);
    json by_rule = json::object();
    for (std::size_t r = 0; r < 4; ++r) by_rule[std::string(properties::avoidance_rules()[r].name)] = mix.with_rule[r];
    subsets[name] = {{"objects", count},
                     {"categories", subset_categories.size()},
                     {"property_rates", rates},
                     {"volume_m3", {{"min", vmin}, {"max", vmax}}},
                     {"weight_kg", {{"min", wmin}, {"max", wmax}}},
                     {"sequences_with_avoidance_pair", mix.with_avoidance_pair},
                     {"sequences_with_pair_by_rule", by_rule},
                     {"sequences_with_3_fragile", mix.with_3_fragile},
                     {"fragile_per_sequence", mix.fragile_mean}};
  }
  const json stats = {{"objects", cat.size()}, {"subsets", subsets}, {"categories", categories}};
  if (common.json_output) {
    std::cout << stats.dump(2) << "\n";
    return 0;
  }
  std::printf("%zu objects, %zu categories\n", cat.size(), categories.size());
  std::printf("%-20s %7s %5s", "subset", "objects", "cats");
  for (auto flag : properties::kAllFlags) std::printf(" %6.6s", std::string(properties::flag_name(flag)).c_str());
  std::printf(" %11s %9s %11s %10s\n", "weight_kg", "volume_L", "seq_avoid", "seq_frag3");
  for (const auto& [name, s] : subsets.items()) {
    std::printf("%-20s %7zu %5zu", name.c_str(), s["objects"].get<std::size_t>(), s["categories"].get<std::size_t>());
    for (auto flag : properties::kAllFlags) {
      std::printf(" %5.0f%%", 100 * s["property_rates"][std::string(properties::flag_name(flag))].get<double>());
    }
    std::printf(" %5.2f-%-5.2f %4.2f-%-4.1f %10.0f%% %9.0f%%\n", s["weight_kg"]["min"].get<double>(), s["weight_kg"]["max"].get<double>(),
                1000 * s["volume_m3"]["min"].get<double>(), 1000 * s["volume_m3"]["max"].get<double>(),
                100 * s["sequences_with_avoidance_pair"].get<double>(), 100 * s["sequences_with_3_fragile"].get<double>());
  }
  return 0;
}

// What a mesh says about its object, for the recogniser; nothing for a surface that does not
// enclose a volume (open, non-manifold or inside out), whose volume would mean nothing.
std::optional<recognition::ShapeEvidence> shape_evidence(const geometry::TriangleMesh& mesh, const std::string& source) {
  const geometry::MeshReport report = geometry::validate_mesh(mesh, source);
  if (report.open_edges > 0 || report.nonmanifold_edges > 0 || report.inconsistent_edges > 0 || !(report.signed_volume_m3 > 0)) {
    return std::nullopt;
  }
  recognition::ShapeEvidence e;
  e.volume_cm3 = report.signed_volume_m3 * 1e6;
  e.area_cm2 = mesh.area() * 1e4;
  e.hull_volume_cm3 = geometry::convex_hull(mesh.vertices, source).volume_m3() * 1e6;
  return e;
}

// Labels every mesh of a folder with the offline recogniser, from its file name ("bottle_of_bleach.obj")
// and size, into a property CSV the user can review: <out without .json>.labels.csv.
std::string label_meshes(const std::string& dir, const std::string& subset, const std::string& out) {
  std::vector<fs::path> meshes;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && geometry::is_mesh_file(entry.path())) meshes.push_back(entry.path());
  }
  std::sort(meshes.begin(), meshes.end());
  if (meshes.empty()) throw_input(dir, "no mesh files (.obj, .stl, .ply, .gltf, .glb) to import");
  const recognition::OfflineRecognizer recognizer(recognition::load_examples(recognition::default_examples()));
  std::string csv = "id,name,category,subset,mesh";
  for (const auto& c : properties::csv_columns()) csv += "," + c;
  csv += ",outer_material,inner_material,confidence\n";
  for (const auto& mesh_file : meshes) {
    std::string name = mesh_file.stem().string();
    std::replace_if(name.begin(), name.end(), [](char c) { return c == '_' || c == '-'; }, ' ');
    const geometry::TriangleMesh mesh = geometry::load_mesh(mesh_file);
    Eigen::Vector3d extent = mesh.bounds().extents() * 100.0;  // cm, longest first
    std::sort(extent.data(), extent.data() + 3, std::greater<>());
    recognition::ObjectDescription object(name, extent[0], extent[1], extent[2]);
    object.shape = shape_evidence(mesh, mesh_file.string());
    const auto r = recognizer.recognize(object);
    const std::string head = recognition::parse_name(name).head;
    csv += csv_escape(mesh_file.stem().string()) + "," + csv_escape(name) + "," + csv_escape(head.empty() ? "object" : head) + "," +
           subset + "," + csv_escape(mesh_file.filename().string());
    csv += "," + properties::to_csv_cells(r.properties);
    csv += "," + r.properties.outer_material + "," + r.properties.inner_material + "," + format_number(r.confidence, 2) + "\n";
  }
  fs::path labels = fs::path(out);
  labels.replace_extension(".labels.csv");
  write_text_file_atomic(labels, csv);
  std::printf("labelled %zu meshes with the offline recogniser: %s (review and pass it as --properties to change them)\n",
              meshes.size(), labels.c_str());
  return labels.string();
}

int cmd_catalog_import(const std::string& ycb, const std::string& dir, std::string properties_csv, std::string out, bool force,
                       const std::string& subset) {
  if (ycb.empty() == dir.empty()) throw_usage("give exactly one of --ycb DIR or --dir DIR");
  if (out.empty()) out = (catalog::data_home() / "catalogs" / (ycb.empty() ? "imported.json" : "ycb.json")).string();
  if (!properties_csv.empty()) check_output(out, {properties_csv});
  if (fs::exists(out) && !force) {
    // Re-importing into the data home replaces opapack's own earlier import; elsewhere, ask.
    const bool own = fs::path(out).parent_path() == catalog::data_home() / "catalogs";
    if (!own) throw_usage("output " + out + " exists; pass --force to replace it");
  }
  catalog::Catalog imported;
  if (!ycb.empty()) {
    if (properties_csv.empty()) properties_csv = catalog::default_ycb_properties().string();
    imported = catalog::import_ycb(ycb, properties_csv);
  } else {
    if (properties_csv.empty()) {
      if (subset.empty()) throw_usage("--dir without --properties labels the meshes with the recogniser and needs --subset");
      properties_csv = label_meshes(dir, subset, out);
    }
    imported = catalog::import_folder(dir, properties_csv);
  }
  catalog::save_catalog_json(imported, out);
  std::size_t warnings = 0;
  for (const auto& o : imported.objects()) warnings += o.warnings.size();
  
  std::printf("imported %zu objects into %s (%zu warnings; see 'opapack catalog show ID')\n", imported.size(), out.c_str(), warnings);
  return 0;
}

int cmd_catalog_export(const CommonOptions& common, const std::string& id, const std::string& format, const std::string& out) {
  const auto cat = load_catalog(common);
  if (format == "glb") {
    geometry::save_glb(cat.at(id).mesh, out, id);
  } else {
    geometry::save_obj(cat.at(id).mesh, out);
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

struct RecognizeScoring {
  std::string split;       ///< only rows whose "split" column holds this; empty: every row
  std::string score_json;  ///< where to write the score against the input's labels; empty: none
};

// Prints the score of a labelled run, one property per column as docs/recognition.md shows it.
void print_recognition_score(const recognition::RecognitionScore& score) {
  std::printf("%zu objects:", score.objects);
  for (std::size_t f = 0; f < properties::kAllFlags.size(); ++f) {
    std::printf(" %s %.1f%%", std::string(properties::flag_name(properties::kAllFlags[f])).c_str(), 100.0 * score.flags[f].accuracy());
  }
  const double n = static_cast<double>(std::max<std::size_t>(score.objects, 1));
  std::printf("; density exact %.1f%%, within one %.1f%%; all fields right %.1f%%\n", 100.0 * static_cast<double>(score.density_exact) / n,
              100.0 * static_cast<double>(score.density_within_one) / n, 100.0 * static_cast<double>(score.all_correct) / n);
}

int cmd_recognize(const std::string& in, const std::string& out, const std::string& backend, bool explain,
                  const recognition::OfflineOptions& options, recognition::VlmConfig vlm, const RecognizeScoring& scoring) {
  const auto started = std::chrono::steady_clock::now();
  require_one_of(backend, {"offline", "vlm"}, "recogniser backend");
  check_output(out, {in});
  if (!scoring.score_json.empty()) check_output(scoring.score_json, {in, out});
  const CsvTable table = CsvTable::read_file(in);
  table.require_columns({"name", "length_cm", "width_cm", "height_cm"});
  if (!scoring.split.empty()) table.require_columns({"split"});
  std::vector<recognition::LabelledExample> truth;
  std::vector<recognition::Recognition> answers;
  if (!scoring.score_json.empty()) {
    std::vector<std::string> labels = {"outer_material", "inner_material"};
    for (const auto& c : properties::csv_columns()) labels.push_back(c);
    table.require_columns(labels);
  }
  auto examples = recognition::load_examples(recognition::default_examples());
  std::unique_ptr<recognition::Recognizer> recognizer;
  if (backend == "vlm") {
    if (vlm.cache_dir.empty()) vlm.cache_dir = catalog::data_home() / "cache" / "vlm";
    recognizer = std::make_unique<recognition::VlmRecognizer>(vlm, std::move(examples));
  } else {
    recognizer = std::make_unique<recognition::OfflineRecognizer>(std::move(examples), options);
  }
  std::string csv = "name";
  for (const auto& c : properties::csv_columns()) csv += "," + c;
  csv += ",outer_material,inner_material,confidence";
  if (explain) csv += ",rationale";
  csv += "\n";
  std::size_t done = 0;
  try {
    for (const auto& row : table.rows()) {
      if (!scoring.split.empty() && row.required("split") != scoring.split) continue;
      recognition::ObjectDescription object(row.required("name"), row.number("length_cm"), row.number("width_cm"),
                                            row.number("height_cm"));
      // A mesh (relative to the CSV's folder) and a weighed mass are evidence when given.
      if (!row.text_or("mesh", "").empty()) {
        const fs::path mesh_path = fs::path(in).parent_path() / row.text("mesh");
        object.shape = shape_evidence(geometry::load_mesh(mesh_path), mesh_path.string());
      }
      if (!row.text_or("mass_kg", "").empty()) {
        const double mass = row.number("mass_kg");
        if (!(mass > 0)) throw_input(row.where(), "column 'mass_kg' value '" + row.text("mass_kg") + "' is not a positive mass");
        object.mass_kg = mass;
      }
      if (!scoring.score_json.empty()) truth.push_back({object.name, properties::from_csv_row(row, true)});
      const auto r = recognizer->recognize(object);
      if (!scoring.score_json.empty()) answers.push_back(r);
      const auto& p = r.properties;
      csv += csv_escape(object.name);
      csv += "," + properties::to_csv_cells(p);
      csv += "," + p.outer_material + "," + p.inner_material + "," + format_number(r.confidence, 2);
      if (explain) csv += "," + csv_escape(r.rationale);
      csv += "\n";
      ++done;
    }
  } catch (const Error&) {
    // Keep what was labelled before the bad row, then report it.
    write_text_file_atomic(out, csv);
    throw;
  }
  write_text_file_atomic(out, csv);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("labelled %zu objects into %s in %.2f s (%.1f ms per object, start-up included)\n", done, out.c_str(), seconds,
              1000.0 * seconds / static_cast<double>(std::max<std::size_t>(done, 1)));
  if (!scoring.score_json.empty()) {
    const auto score = recognition::score_recognitions(truth, answers);
    print_recognition_score(score);
    nlohmann::json report = recognition::to_json(score);
    report["input"] = in;
    report["split"] = scoring.split.empty() ? "all" : scoring.split;
    report["backend"] = backend;
    report["retrieval"] = options.retrieval;
    report["materials_first"] = options.materials_first;
    report["commit"] = git_commit();
    report["seconds"] = seconds;
    write_json_file(scoring.score_json, report);
    std::printf("wrote %s\n", scoring.score_json.c_str());
  }
  return 0;
}

struct PackOutputs {
  std::string json, html, gltf, png;
};

int cmd_pack(const CommonOptions& common, eval::RunConfig run, const std::string& method, const PackOutputs& outputs) {
  apply_container(common, run);
  check_output(outputs.json, inputs_of(common, run));
  for (const auto* file : {&outputs.html, &outputs.gltf, &outputs.png}) check_output(*file, inputs_of(common, run));
  const auto cat = load_catalog(common);
  const auto result = eval::run_pack(cat, run, method);
  const std::string& out = outputs.json;
  if (!out.empty()) write_json_file(out, eval::pack_json(cat, result));
  const auto scene = viz::packed_scene(*result.model, result.boxes, run.metrics);  // boxes side by side
  if (!outputs.html.empty()) {
    const std::string title = method + " on " + run.subset + ", seed " + std::to_string(run.seed) + " (" +
                              (run.physics == "none" ? std::string("no physics") : run.physics) + ")";
    viz::write_viewer_html(viz::viewer_scene(scene, eval::metrics_json(result.metrics), method, title), outputs.html);
  }
  if (!outputs.gltf.empty()) viz::write_glb(scene, method, eval::metrics_json(result.metrics), outputs.gltf);
  if (!outputs.png.empty()) viz::write_png(scene, outputs.png);
  const auto& m = result.metrics;
  std::printf("%s on %s (seed %llu): packed %d of %d, compactness %.3f, avoidance %s (%d close pairs), "
              "pressure on fragile %s kg, %.3f ms per decision\n",
              method.c_str(), run.subset.c_str(), static_cast<unsigned long long>(run.seed), m.objects_packed,
              m.sequence_length, m.compactness, m.avoidance_ok ? "ok" : "violated", m.close_avoidance_pairs,
              std::isnan(m.pressure_fragile_kg) ? "n/a" : format_number(m.pressure_fragile_kg, 2).c_str(), m.decision_ms);
  if (run.physics != "none") {
    std::printf("physics %s: %d fell out, %d moved more than 2 cm, contact pressure on fragile %s kg\n", run.physics.c_str(),
                m.fallen, m.moved,
                std::isnan(m.pressure_fragile_contact_kg) ? "n/a" : format_number(m.pressure_fragile_contact_kg, 2).c_str());
  }
  if (run.several_boxes()) {
    std::printf("%d boxes used, compactness of the closed boxes %s\n", m.boxes_used,
                std::isnan(m.compactness_closed) ? "n/a (one box)" : format_number(m.compactness_closed, 3).c_str());
  }
  if (run.safety == "hard") {
    std::string ids;
    for (const auto& id : m.set_aside_ids) ids += (ids.empty() ? "" : ", ") + id;
    std::printf("hard safety: %zu set aside%s\n", m.set_aside_ids.size(), ids.empty() ? "" : (" (" + ids + ")").c_str());
  }
  if (!out.empty()) std::printf("wrote %s\n", out.c_str());
  for (const auto* file : {&outputs.html, &outputs.gltf, &outputs.png}) {
    if (!file->empty()) std::printf("wrote %s\n", file->c_str());
  }
  return 0;
}

int cmd_eval(const CommonOptions& common, eval::EvalConfig config, const std::string& methods, const std::string& out) {
  apply_container(common, config.run);
  check_output(out, inputs_of(common, config.run));
  config.methods.clear();
  std::stringstream list(methods);
  for (std::string m; std::getline(list, m, ',');) {
    if (!m.empty()) config.methods.push_back(m);
  }
  const auto cat = load_catalog(common);
  const auto report = eval::run_evaluation(cat, config);
  std::printf("%zu sequences of %zu objects from '%s', seed %llu, physics %s, %.1f s\n", config.sequences,
              config.run.sequence_length, config.run.subset.c_str(), static_cast<unsigned long long>(config.run.seed),
              config.run.physics.c_str(), report.wall_s);
  std::fputs(eval::format_table(report).c_str(), stdout);
  if (!out.empty()) {
    write_json_file(out, eval::report_json(report));
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

int cmd_experiment(const CommonOptions& common, eval::ExperimentConfig config) {
  apply_container(common, config.run);
  const auto cat = load_catalog(common);
  const auto result = eval::run_experiment(cat, config);
  eval::write_experiment(result);
  std::fputs(eval::experiment_markdown(result).c_str(), stdout);
  const auto base = config.out / config.name;
  std::printf("\n%s in %.1f s (%zu sequence results read back from an earlier run)\nwrote %s.{md,csv,json,svg,png}\n",
              config.name.c_str(), result.wall_s, result.resumed_sequences, base.string().c_str());
  return 0;
}

struct TrainOptions {
  std::string method = "opa";
  double theta = std::numeric_limits<double>::quiet_NaN(), lambda = theta, beta = theta;
};

int cmd_train(const CommonOptions& common, learning::TrainConfig config, const TrainOptions& options, int argc, char** argv) {
  learning::TrainConfig preset = learning::make_train_config(options.method);
  config.method = preset.method;
  config.net = preset.net;
  config.reward = preset.reward;
  if (!std::isnan(options.theta)) config.reward.theta = options.theta;
  if (!std::isnan(options.lambda)) config.reward.lambda = options.lambda;
  if (!std::isnan(options.beta)) config.reward.beta = options.beta;
  eval::RunConfig run;
  apply_container(common, run);
  config.container = run.container;
  config.cache_dir = run.cache_dir;
  for (int i = 0; i < argc; ++i) config.command += (i ? " " : "") + std::string(argv[i]);
  const auto cat = load_catalog(common);
  const auto summary = learning::train(cat, config);
  std::printf("trained %s for %.1f min in total (this run %.1f min): %llu environment steps (%.1f/s), %llu learning steps "
              "(%.2f/s), %llu episodes; last 100 episodes: return %.3f, compactness %.3f, avoidance ok %.1f%%\n",
              config.method.c_str(), summary.elapsed_s / 60.0, summary.run_s / 60.0,
              static_cast<unsigned long long>(summary.env_steps), summary.env_steps_per_s,
              static_cast<unsigned long long>(summary.learn_steps), summary.learn_steps_per_s,
              static_cast<unsigned long long>(summary.episodes), summary.recent_return, summary.recent_compactness,
              100.0 * summary.recent_avoidance_ok);
  std::printf("wrote %s\n", (config.out / "model.pt").string().c_str());
  return 0;
}

int cmd_plot_training(const std::vector<std::string>& runs, const std::string& out) {
  std::vector<std::pair<std::string, fs::path>> labelled;
  for (const auto& run : runs) {
    const auto eq = run.find('=');
    if (eq != std::string::npos) {
      labelled.emplace_back(run.substr(0, eq), run.substr(eq + 1));
    } else {
      labelled.emplace_back(fs::path(run).filename().string(), run);
    }
  }
  write_text_file_atomic(out, viz::svg_panels(viz::training_panels(labelled), 2, "Training curves"));
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"opapack: object-property-aware robotic bin packing"};
  app.set_version_flag("--version", std::string(version()) + " (" + git_commit() + ")");
  app.require_subcommand(1);
  // One line, like every other error (CLI11's default adds a second "Run with --help" line).
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return "opapack: error: " + std::string(e.what()) + " (see --help)\n"; });
  app.footer("Exit codes: 0 success, 1 internal error, 2 usage error, 3 bad input, 4 output not written.");
  CommonOptions common;

  eval::RunConfig pack_run;
  std::string pack_method = "hm";
  PackOutputs pack_outputs;
  auto* pack = app.add_subcommand("pack", "Pack one sequence with one method and write the placements");
  add_run_options(*pack, common, pack_run);
  pack->add_option("--method", pack_method, "A heuristic (firstfit, dbl, minz, hm), a learned method (irbpp, opa, ...) or name=model.pt")->capture_default_str();
  pack->add_option("--out", pack_outputs.json, "Result JSON file");
  pack->add_option("--html", pack_outputs.html, "Viewer page: one self-contained HTML file (docs/viewer.md)");
  pack->add_option("--gltf", pack_outputs.gltf, "The packed scene as binary glTF (.glb), names and properties in extras");
  pack->add_option("--png", pack_outputs.png, "An offscreen rendering of the packed scene (PNG, 1200 x 900)");

  eval::EvalConfig eval_config;
  std::string eval_methods = "firstfit,dbl,minz,hm", eval_out;
  auto* evaluate = app.add_subcommand("eval", "Evaluate methods on the same seeded sequences");
  add_run_options(*evaluate, common, eval_config.run);
  evaluate->add_option("--methods", eval_methods, "Comma-separated methods")->capture_default_str();
  evaluate->add_option("--sequences", eval_config.sequences, "Number of sequences")->capture_default_str();
  evaluate->add_option("--workers", eval_config.workers, "Threads (0: one per core)")->capture_default_str();
  evaluate->add_option("--out", eval_out, "Report JSON file");
  evaluate->add_flag("--audit-avoidance", eval_config.audit_avoidance,
                     "Class each placement that breaks an avoidance pair as avoidable or forced (no safe candidate)");

  eval::ExperimentConfig experiment_config;
  std::string experiment_names;
  for (const auto& e : eval::experiments()) experiment_names += (experiment_names.empty() ? "" : ", ") + e.name;
  auto* experiment = app.add_subcommand("experiment", "Run one of the paper's experiments (resumable) and write its table and plots");
  experiment->add_option("name", experiment_config.name, "Experiment: " + experiment_names)->required();
  add_catalog_option(*experiment, common);
  experiment->add_option("--sequences", experiment_config.sequences, "Sequences per subset")->capture_default_str();
  experiment->add_option("--seed", experiment_config.seed, "Seed of the sequence generator")->capture_default_str();
  experiment->add_option("--out", experiment_config.out, "Folder for records, tables and plots (a killed run resumes from it)")->required();
  experiment->add_option("--workers", experiment_config.workers, "Threads (0: one per core)")->capture_default_str();
  experiment->add_option("--methods", experiment_config.methods, "Methods instead of the experiment's own (comma-separated)")
      ->delimiter(',');
  experiment->add_option("--physics", experiment_config.physics,
                         "none or bullet instead of the experiment's own (table2, table5, physics and timing: bullet)");
  experiment->add_option("--friction", experiment_config.run.physics_parameters.friction, "Coulomb friction in physics mode")
      ->capture_default_str();
  experiment->add_option("--restitution", experiment_config.run.physics_parameters.restitution, "Restitution in physics mode, 0..1")
      ->capture_default_str();
  experiment->add_option("--settle", experiment_config.run.physics_parameters.settle, "Physics settling: fast or full")
      ->capture_default_str();
  experiment->add_option("--sequence-length", experiment_config.run.sequence_length, "Objects per sequence")->capture_default_str();
  experiment->add_option("--buffer", experiment_config.run.episode.buffer_size, "Objects visible at once (k)")->capture_default_str();
  experiment->add_option("--container-cm", common.container_cm, "Container inner size W,L,H in cm")
      ->delimiter(',')->expected(3)->capture_default_str();
  experiment->add_option("--cell-cm", common.cell_cm, "Heightmap cell side in cm")->capture_default_str();
  experiment->add_option("--models", experiment_config.run.models_dir, "Folder of the learned methods' models")
      ->default_str(learning::default_models_dir().string());
  add_safety_options(*experiment, experiment_config.run);

  learning::TrainConfig train_config;
  TrainOptions train_options;
  std::string train_out;
  auto* trainer = app.add_subcommand("train", "Train a learned method (DQN) and write its model, checkpoints and curves");
  add_catalog_option(*trainer, common);
  std::string learned_names;
  for (const auto& m : learning::learned_methods()) learned_names += (learned_names.empty() ? "" : ", ") + m.name;
  trainer->add_option("--method", train_options.method, learned_names)->capture_default_str();
  trainer->add_option("--subset", train_config.subset, "Catalog subset the sequences are drawn from")->capture_default_str();
  trainer->add_option("--hours", train_config.hours, "Total training time, resumed runs included")->capture_default_str();
  trainer->add_option("--max-steps", train_config.max_env_steps, "Stop after this many environment steps (0: no limit)")
      ->capture_default_str();
  trainer->add_option("--out", train_config.out, "Output folder (model.pt, checkpoint.pt, metrics.csv, train.json)")->required();
  trainer->add_flag("--resume", train_config.resume, "Continue the run in --out from its last checkpoint");
  trainer->add_option("--init-from", train_config.init_from,
                      "Start from this model.pt (e.g. a trained irbpp for opa) instead of random weights");
  trainer->add_option("--seed", train_config.seed, "Seed of sequences, exploration and initial weights")->capture_default_str();
  trainer->add_option("--physics", train_config.physics, "none (default, fast) or bullet")->capture_default_str();
  auto& dr = train_config.randomization;
  const auto range_option = [&](const char* name, double& lo, double& hi, const char* what) {
    trainer->add_option_function<std::vector<double>>(name, [&lo, &hi](const std::vector<double>& v) { lo = v[0]; hi = v[1]; }, what)
        ->delimiter(',')->expected(2);
  };
  range_option("--dr-friction", dr.friction_min, dr.friction_max, "Physics randomisation: friction range LO,HI per episode");
  range_option("--dr-restitution", dr.restitution_min, dr.restitution_max, "Physics randomisation: restitution range LO,HI per episode");
  range_option("--dr-mass", dr.mass_scale_min, dr.mass_scale_max, "Physics randomisation: mass scale range LO,HI per object");
  trainer->add_option("--envs", train_config.envs, "Environments stepped in parallel")->capture_default_str();
  trainer->add_option("--workers", train_config.workers, "Threads (0: one per core)")->capture_default_str();
  trainer->add_option("--lr", train_config.learning_rate, "Adam learning rate")->capture_default_str();
  trainer->add_option("--batch", train_config.batch_size, "Batch size")->capture_default_str();
  trainer->add_option("--gamma", train_config.gamma, "Discount")->capture_default_str();
  trainer->add_option("--n-step", train_config.n_step, "Steps of the n-step return")->capture_default_str();
  trainer->add_option("--replay", train_config.replay_capacity, "Replay memory capacity (transitions)")->capture_default_str();
  trainer->add_option("--warmup", train_config.warmup, "Transitions collected before learning")->capture_default_str();
  trainer->add_option("--epsilon-decay", train_config.epsilon_decay_steps, "Environment steps of the epsilon decay")
      ->capture_default_str();
  trainer->add_option("--epsilon-start", train_config.epsilon_start, "Initial epsilon")->capture_default_str();
  trainer->add_option("--epsilon-end", train_config.epsilon_end, "Final epsilon")->capture_default_str();
  trainer->add_option("--target-update", train_config.target_update, "Learning steps between target copies")->capture_default_str();
  trainer->add_option("--learn-steps", train_config.learn_steps_per_iteration, "Learning steps per parallel environment step")
      ->capture_default_str();
  trainer->add_option("--checkpoint-minutes", train_config.checkpoint_minutes, "Minutes between checkpoints")->capture_default_str();
  trainer->add_option("--log-seconds", train_config.log_seconds, "Seconds between metrics rows")->capture_default_str();
  trainer->add_option("--theta", train_options.theta, "Reward weight of compactness (default: the method's)");
  trainer->add_option("--lambda", train_options.lambda, "Reward weight of the fragility term (default: the method's)");
  trainer->add_option("--beta", train_options.beta, "Reward weight of the avoidance term (default: the method's)");
  trainer->add_option("--sequence-length", train_config.sequence_length, "Objects per sequence")->capture_default_str();
  trainer->add_option("--container-cm", common.container_cm, "Container inner size W,L,H in cm")
      ->delimiter(',')->expected(3)->capture_default_str();
  trainer->add_option("--cell-cm", common.cell_cm, "Heightmap cell side in cm")->capture_default_str();
  trainer->add_option("--close-cm", train_config.metrics.close_distance_m, "d_close of the reward and avoidance features, in cm")
      ->transform(centimetres_to_metres, "", "")
      ->default_str("1");

  std::vector<std::string> plot_runs;
  std::string plot_out;
  auto* plot_training = app.add_subcommand("plot-training", "Plot training curves (metrics.csv of train folders) as SVG");
  plot_training->add_option("runs", plot_runs, "Train folders, optionally label=folder")->required();
  plot_training->add_option("--out", plot_out, "SVG file to write")->required();

  auto* cat = app.add_subcommand("catalog", "List, inspect, import and export catalog objects");
  cat->require_subcommand(1);
  std::string list_subset, show_id, export_id, export_out, export_format = "obj";
  auto* list = cat->add_subcommand("list", "List objects");
  add_catalog_option(*list, common);
  list->add_option("--subset", list_subset, "Only this subset");
  list->add_flag("--json", common.json_output, "JSON output");
  auto* show = cat->add_subcommand("show", "Show one object's properties and geometry");
  add_catalog_option(*show, common);
  show->add_option("id", show_id, "Object id")->required();
  show->add_flag("--json", common.json_output, "JSON output");
  auto* stats = cat->add_subcommand("stats", "Counts, property rates and ranges per subset");
  add_catalog_option(*stats, common);
  stats->add_flag("--json", common.json_output, "JSON output");
  std::string import_ycb, import_dir, import_properties, import_out;
  bool import_force = false;
  auto* import = cat->add_subcommand("import", "Import a folder of meshes with a property CSV, or the YCB scans");
  import->add_option("--ycb", import_ycb, "YCB folder (index.json and <id>/mesh.obj, hull_<k>.obj)");
  import->add_option("--dir", import_dir, "Folder of mesh files (paths in the CSV are relative to it)");
  import->add_option("--properties", import_properties,
                     "Property CSV (default for --ycb: the project's data/ycb_properties.csv; without it, --dir meshes are labelled by the recogniser)");
  import->add_option("--out", import_out, "Catalog JSON to write (default: <data home>/catalogs/<name>.json)");
  import->add_flag("--force", import_force, "Replace an existing output file");
  std::string import_subset;
  import->add_option("--subset", import_subset, "With --dir and no --properties: the subset of the labelled meshes");
  auto* exporter = cat->add_subcommand("export", "Write an object's mesh");
  add_catalog_option(*exporter, common);
  exporter->add_option("--id", export_id, "Object id")->required();
  exporter->add_option("--format", export_format, "obj or glb")->check(CLI::IsMember({"obj", "glb"}))->capture_default_str();
  exporter->add_option("--out", export_out, "Output file")->required();

  std::string recognize_in, recognize_out, recognize_backend = "offline";
  bool recognize_explain = false, no_retrieval = false, no_materials_first = false;
  auto* recognize = app.add_subcommand("recognize", "Label objects' properties from their names and sizes");
  recognize->add_option("--in", recognize_in, "CSV with name,length_cm,width_cm,height_cm")->required();
  recognize->add_option("--out", recognize_out, "Labels CSV to write")->required();
  recognize->add_option("--backend", recognize_backend, "offline or vlm")->capture_default_str();
  recognition::VlmConfig vlm;
  recognize->add_option("--endpoint", vlm.endpoint, "vlm: OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1");
  recognize->add_option("--model", vlm.model, "vlm: model name");
  recognize->add_option("--api-key-env", vlm.api_key_env, "vlm: environment variable with the API key")->capture_default_str();
  recognize->add_option("--timeout-s", vlm.timeout_s, "vlm: seconds per request")->capture_default_str();
  recognize->add_option("--retries", vlm.retries, "vlm: extra attempts on timeouts and HTTP 5xx")->capture_default_str();
  recognize->add_flag("--explain", recognize_explain, "Add each answer's rationale");
  recognize->add_flag("--no-retrieval", no_retrieval, "Ablation: ignore the labelled examples");
  recognize->add_flag("--no-materials-first", no_materials_first, "Ablation: no fragility and density from the materials");
  RecognizeScoring recognize_scoring;
  recognize->add_option("--split", recognize_scoring.split, "Only rows whose split column holds this value (dev, test, ...)");
  recognize->add_option("--score", recognize_scoring.score_json,
                        "Score the answers against the input's label columns and write the score as JSON");

  try {
    app.parse(argc, argv);
    if (*recognize) {
      return cmd_recognize(recognize_in, recognize_out, recognize_backend, recognize_explain, {!no_retrieval, !no_materials_first}, vlm,
                           recognize_scoring);
    }
    if (*pack) return cmd_pack(common, pack_run, pack_method, pack_outputs);
    if (*evaluate) return cmd_eval(common, eval_config, eval_methods, eval_out);
    if (*experiment) return cmd_experiment(common, experiment_config);
    if (*trainer) return cmd_train(common, train_config, train_options, argc, argv);
    if (*plot_training) return cmd_plot_training(plot_runs, plot_out);
    if (*list) return cmd_catalog_list(common, list_subset);
    if (*show) return cmd_catalog_show(common, show_id);
    if (*stats) return cmd_catalog_stats(common);
    if (*import) return cmd_catalog_import(import_ycb, import_dir, import_properties, import_out, import_force, import_subset);
    if (*exporter) return cmd_catalog_export(common, export_id, export_format, export_out);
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
