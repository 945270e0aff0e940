// opapack catalog list, show, stats, import and export.
#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/eval/catalog_stats.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/properties/properties.hpp"
#include "opapack/recognition/labelling.hpp"
#include "opapack/viz/gltf.hpp"

namespace opapack::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

int run_list(const CommonOptions& common, const std::string& subset) {
  const auto cat = load_catalog(common);
  std::vector<std::size_t> indices;
  if (subset.empty()) {
    for (std::size_t i = 0; i < cat.size(); ++i) indices.push_back(i);
  } else {
    indices = cat.subset_indices(subset);
  }
  if (common.json_output) {
    json list = json::array();
    for (auto i : indices) list.push_back(catalog::object_summary_json(cat.objects()[i]));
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

int run_show(const CommonOptions& common, const std::string& id) {
  const auto cat = load_catalog(common);
  const json j = catalog::object_detail_json(cat.at(id));
  if (common.json_output) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << j["id"].get<std::string>() << ": " << j["name"].get<std::string>() << "\n";
  for (const auto& key : {"category", "subset", "source", "decomposition", "mass_method"}) {
    std::cout << "  " << key << ": " << j[key].get<std::string>() << "\n";
  }
  std::cout << "  volume: " << fmt::format("{:.1f}", j["volume_m3"].get<double>() * 1e6) << " cm^3, weight: "
            << fmt::format("{:.3f}", j["weight_kg"].get<double>()) << " kg, watertight: " << (j["watertight"].get<bool>() ? "yes" : "no")
            << ", convex parts: " << j["convex_parts"] << ", stable poses: " << j["stable_poses"].size() << "\n";
  std::cout << "  properties:";
  for (const auto& [key, value] : j["properties"].items()) std::cout << " " << key << "=" << (value.is_string() ? value.get<std::string>() : value.dump());
  std::cout << "\n";
  for (const auto& w : j["warnings"]) std::cout << "  warning: " << w.get<std::string>() << "\n";
  return 0;
}

int run_stats(const CommonOptions& common) {
  const json stats = eval::catalog_stats(load_catalog(common));
  if (common.json_output) {
    std::cout << stats.dump(2) << "\n";
    return 0;
  }
  std::printf("%zu objects, %zu categories\n", stats["objects"].get<std::size_t>(), stats["categories"].size());
  std::printf("%-20s %7s %5s", "subset", "objects", "cats");
  for (auto flag : properties::kAllFlags) std::printf(" %6.6s", std::string(properties::flag_name(flag)).c_str());
  std::printf(" %11s %9s %11s %10s\n", "weight_kg", "volume_L", "seq_avoid", "seq_frag3");
  for (const auto& [name, s] : stats["subsets"].items()) {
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

struct ImportOptions {
  std::string ycb, dir, properties_csv, out, subset;
  bool force = false;
};

// Labels the meshes of a --dir import with the offline recogniser into a CSV the user can review:
// <out without .json>.labels.csv.
std::string write_folder_labels(const std::string& dir, const std::string& subset, const std::string& out) {
  const recognition::OfflineRecognizer recognizer(recognition::load_examples(recognition::default_examples()));
  const auto labels = recognition::label_mesh_folder(dir, subset, recognizer);
  fs::path file = fs::path(out);
  file.replace_extension(".labels.csv");
  write_text_file_atomic(file, labels.csv);
  std::printf("labelled %zu meshes with the offline recogniser: %s (review and pass it as --properties to change them)\n",
              labels.meshes, file.c_str());
  return file.string();
}

int run_import(ImportOptions options) {
  if (options.ycb.empty() == options.dir.empty()) throw_usage("give exactly one of --ycb DIR or --dir DIR");
  auto& out = options.out;
  if (out.empty()) out = (catalog::data_home() / "catalogs" / (options.ycb.empty() ? "imported.json" : "ycb.json")).string();
  if (!options.properties_csv.empty()) check_output(out, {options.properties_csv});
  if (fs::exists(out) && !options.force) throw_usage("output " + out + " exists; pass --force to replace it");
  catalog::Catalog imported;
  if (!options.ycb.empty()) {
    if (options.properties_csv.empty()) options.properties_csv = catalog::default_ycb_properties().string();
    imported = catalog::import_ycb(options.ycb, options.properties_csv);
  } else {
    if (options.properties_csv.empty()) {
      if (options.subset.empty()) throw_usage("--dir without --properties labels the meshes with the recogniser and needs --subset");
      options.properties_csv = write_folder_labels(options.dir, options.subset, out);
    }
    imported = catalog::import_folder(options.dir, options.properties_csv);
  }
  catalog::check_import_ids(imported, out);
  catalog::save_catalog_json(imported, out);
  std::size_t warnings = 0;
  for (const auto& o : imported.objects()) warnings += o.warnings.size();
  std::printf("imported %zu objects into %s (%zu warnings; see 'opapack catalog show ID')\n", imported.size(), out.c_str(), warnings);
  return 0;
}

struct ExportOptions {
  std::string id, format = "obj", out;
};

int run_export(const CommonOptions& common, const ExportOptions& options) {
  const auto cat = load_catalog(common);
  if (options.format == "glb") {
    viz::write_mesh_glb(cat.at(options.id).mesh, options.out, options.id);
  } else {
    geometry::save_obj(cat.at(options.id).mesh, options.out);
  }
  std::printf("wrote %s\n", options.out.c_str());
  return 0;
}

}  // namespace

std::vector<Command> add_catalog_commands(CLI::App& app, CommonOptions& common) {
  auto* cat = app.add_subcommand("catalog", "List, inspect, import and export catalog objects");
  cat->require_subcommand(1);
  std::vector<Command> commands;

  auto list_subset = std::make_shared<std::string>();
  auto* list = cat->add_subcommand("list", "List objects");
  add_catalog_option(*list, common);
  list->add_option("--subset", *list_subset, "Only this subset");
  list->add_flag("--json", common.json_output, "JSON output");
  commands.push_back({list, [&common, list_subset] { return run_list(common, *list_subset); }});

  auto show_id = std::make_shared<std::string>();
  auto* show = cat->add_subcommand("show", "Show one object's properties and geometry");
  add_catalog_option(*show, common);
  show->add_option("id", *show_id, "Object id")->required();
  show->add_flag("--json", common.json_output, "JSON output");
  commands.push_back({show, [&common, show_id] { return run_show(common, *show_id); }});

  auto* stats = cat->add_subcommand("stats", "Counts, property rates and ranges per subset");
  add_catalog_option(*stats, common);
  stats->add_flag("--json", common.json_output, "JSON output");
  commands.push_back({stats, [&common] { return run_stats(common); }});

  auto import_options = std::make_shared<ImportOptions>();
  auto* import = cat->add_subcommand("import", "Import a folder of meshes with a property CSV, or the YCB scans");
  import->add_option("--ycb", import_options->ycb, "YCB folder (index.json and <id>/mesh.obj, hull_<k>.obj)");
  import->add_option("--dir", import_options->dir, "Folder of mesh files (paths in the CSV are relative to it)");
  import->add_option("--properties", import_options->properties_csv,
                     "Property CSV (default for --ycb: the project's data/ycb_properties.csv; without it, --dir meshes are labelled by the recogniser)");
  import->add_option("--out", import_options->out, "Catalog JSON to write (default: <data home>/catalogs/<name>.json)");
  import->add_flag("--force", import_options->force, "Replace an existing output file");
  import->add_option("--subset", import_options->subset, "With --dir and no --properties: the subset of the labelled meshes");
  commands.push_back({import, [import_options] { return run_import(*import_options); }});

  auto export_options = std::make_shared<ExportOptions>();
  auto* exporter = cat->add_subcommand("export", "Write an object's mesh");
  add_catalog_option(*exporter, common);
  exporter->add_option("--id", export_options->id, "Object id")->required();
  exporter->add_option("--format", export_options->format, "obj or glb")->check(CLI::IsMember({"obj", "glb"}))->capture_default_str();
  exporter->add_option("--out", export_options->out, "Output file")->required();
  commands.push_back({exporter, [&common, export_options] { return run_export(common, *export_options); }});
  return commands;
}

}  // namespace opapack::cli
