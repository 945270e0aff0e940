#include "opapack/catalog/catalog_io.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/core/progress.hpp"
#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/properties/properties_io.hpp"

namespace opapack::catalog {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

geometry::TriangleMesh load_convex_part(const fs::path& file) {
  // Parts from files may be slightly non-convex (CoACD pieces): take each one's hull.
  return geometry::convex_hull(geometry::load_mesh(file).vertices, file.string()).mesh;
}

std::string text_field(const json& j, const char* key, const std::string& source, const std::string& path) {
  const json& value = json_member(j, key, source, path);
  if (!value.is_string() || value.get<std::string>().empty()) {
    throw_input(source, "field '" + path + "." + key + "' value " + value.dump() + " is not a non-empty string");
  }
  return value.get<std::string>();
}

// Finishes the objects (decomposition, mass, poses) on every core, with a progress bar when it
// takes a while, and adds them in their file order. The first failing object in that order is
// the one reported, whichever thread met it first.
Catalog finalize_all(std::vector<CatalogObject> objects, const std::string& source) {
  std::vector<std::exception_ptr> errors(objects.size());
  ProgressBar progress(objects.size(), "import " + fs::path(source).filename().string(), objects.size() >= 8 && ProgressBar::stderr_is_terminal());
  std::mutex progress_mutex;
  parallel_for(objects.size(), 0, [&](std::size_t i, std::size_t) {
    try {
      finalize_object(objects[i]);
    } catch (...) {
      errors[i] = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress.tick();
  });
  progress.finish();
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  Catalog catalog;
  for (auto& object : objects) catalog.add(std::move(object));
  return catalog;
}

// Imported objects may form subsets of their own ("garage"), named like ids; "all" is the
// paper's union and cannot be one.
void check_subset(const std::string& subset, const std::string& where) {
  if (subset == "all") throw_input(where, "subset 'all' is the union of the paper's subsets; give imported objects another name");
  try {
    check_object_id(subset, where);
  } catch (const Error&) {
    throw_input(where, "subset '" + subset + "' must be 1 to 128 of A-Z a-z 0-9 _ - ., starting with a letter or a digit");
  }
}

}  // namespace

Catalog load_catalog_file(const fs::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".json") return load_catalog_json(path);
  if (extension == ".csv") return load_catalog_csv(path);
  throw_input(path.string(), "unknown catalog format '" + extension + "' (use .json or .csv)");
}

namespace {

Catalog parse_catalog_json(const fs::path& path) {
  const std::string source = path.string();
  const json root = read_json_file(path);
  if (!root.is_object() || root.value("format", "") != "opapack-catalog") {
    throw_input(source, "not an opapack catalog (field 'format' must be \"opapack-catalog\")");
  }
  const json& objects = json_member(root, "objects", source, "");
  if (!objects.is_array()) throw_input(source, "field 'objects' is not a list");
  const fs::path folder = path.parent_path();
  Catalog catalog;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "]";
    const json& j = objects[i];
    CatalogObject object;
    object.id = text_field(j, "id", source, where);
    check_object_id(object.id, source + " (" + where + ".id)");
    object.name = text_field(j, "name", source, where);
    object.category = text_field(j, "category", source, where);
    object.subset = text_field(j, "subset", source, where);
    check_subset(object.subset, source + " (" + where + ".subset)");
    object.properties = properties::from_json(json_member(j, "properties", source, where), source, where + ".properties");
    const fs::path mesh_file = folder / text_field(j, "mesh", source, where);
    object.source = mesh_file.string();
    object.mesh = geometry::load_mesh(mesh_file);
    if (j.contains("parts")) {
      if (!j["parts"].is_array()) throw_input(source, "field '" + where + ".parts' is not a list");
      for (const auto& part : j["parts"]) {
        if (!part.is_string()) throw_input(source, "field '" + where + ".parts' holds a non-string " + part.dump());
        object.convex_parts.push_back(load_convex_part(folder / part.get<std::string>()));
      }
      object.decomposition = Decomposition::kProvided;
      if (j.contains("decomposition")) {
        const auto d = j["decomposition"].is_string() ? decomposition_from_string(j["decomposition"].get<std::string>()) : std::nullopt;
        if (!d) throw_input(source, "field '" + where + ".decomposition' value " + j["decomposition"].dump() + " is unknown");
        object.decomposition = *d;
      }
    }
    if (j.contains("mass_kg") && !j["mass_kg"].is_null()) {
      if (!j["mass_kg"].is_number() || j["mass_kg"].get<double>() <= 0) {
        throw_input(source, "field '" + where + ".mass_kg' value " + j["mass_kg"].dump() + " is not a positive number");
      }
      object.measured_mass_kg = j["mass_kg"].get<double>();
    }
    finalize_object(object);
    catalog.add(std::move(object));
  }
  return catalog;
}

}  // namespace

Catalog load_catalog_json(const fs::path& path) {
  return json_input_errors(path.string(), [&] { return parse_catalog_json(path); });
}

Catalog load_catalog_csv(const fs::path& path) { return import_folder(path.parent_path(), path); }

Catalog import_folder(const fs::path& mesh_folder, const fs::path& properties_csv) {
  const CsvTable table = CsvTable::read_file(properties_csv.string());
  std::vector<std::string> required = {"id", "name", "category", "subset", "mesh"};
  for (const auto& c : properties::csv_columns()) required.push_back(c);
  table.require_columns(required);
  std::vector<CatalogObject> objects;
  for (const CsvRow& row : table.rows()) {
    CatalogObject& object = objects.emplace_back();
    object.id = row.required("id");
    check_object_id(object.id, row.where() + ": column 'id'");
    object.name = row.required("name");
    object.category = row.required("category");
    object.subset = row.required("subset");
    check_subset(object.subset, row.where() + ": column 'subset'");
    object.properties = properties::from_csv_row(row, false);
    const fs::path mesh_file = mesh_folder / row.required("mesh");
    object.source = mesh_file.string();
    object.mesh = geometry::load_mesh(mesh_file);
    if (row.has("parts")) {
      std::istringstream parts(row.text("parts"));
      for (std::string part; std::getline(parts, part, ';');) {
        if (!part.empty()) object.convex_parts.push_back(load_convex_part(mesh_folder / part));
      }
      object.decomposition = Decomposition::kProvided;
    }
    if (row.has("mass_kg")) {
      const double mass = row.number("mass_kg");
      if (mass <= 0) throw_input(row.where(), "column 'mass_kg' value '" + row.text("mass_kg") + "' is not positive");
      object.measured_mass_kg = mass;
    }
  }
  return finalize_all(std::move(objects), properties_csv.string());
}

namespace {

// The mesh folders an existing catalog file uses (first components of its mesh paths), when it
// parses; nothing otherwise.
std::vector<fs::path> mesh_folders_of(const fs::path& catalog_file) {
  std::vector<fs::path> folders;
  try {
    const json j = read_json_file(catalog_file);
    for (const auto& o : j.at("objects")) {
      const fs::path first = *fs::path(o.at("mesh").get<std::string>()).begin();
      if (std::find(folders.begin(), folders.end(), first) == folders.end()) folders.push_back(first);
    }
  } catch (const std::exception&) {
    folders.clear();  // not ours to clean up
  }
  return folders;
}

}  // namespace

void save_catalog_json(const Catalog& catalog, const fs::path& path) {
  const fs::path folder = path.parent_path();
  const std::string stem = path.stem().string() + "_meshes";
  std::string mesh_dir = stem;
  for (int generation = 2; fs::exists(folder / mesh_dir); ++generation) mesh_dir = stem + "_" + std::to_string(generation);
  const std::vector<fs::path> replaced = fs::exists(path) ? mesh_folders_of(path) : std::vector<fs::path>{};
  json objects = json::array();
  for (const auto& o : catalog.objects()) {
    const fs::path relative = fs::path(mesh_dir) / o.id;
    geometry::save_obj(o.mesh, folder / relative / "mesh.obj");
    json parts = json::array();
    for (std::size_t k = 0; k < o.convex_parts.size(); ++k) {
      const fs::path part = relative / ("part_" + std::to_string(k) + ".obj");
      geometry::save_obj(o.convex_parts[k], folder / part);
      parts.push_back(part.generic_string());
    }
    json entry = {{"id", o.id},           {"name", o.name},   {"category", o.category},
                  {"subset", o.subset},   {"mesh", (relative / "mesh.obj").generic_string()},
                  {"parts", parts},       {"decomposition", to_string(o.decomposition)},
                  {"properties", properties::to_json(o.properties)}};
    if (o.measured_mass_kg) entry["mass_kg"] = *o.measured_mass_kg;
    objects.push_back(entry);
  }
  write_json_file(path, {{"format", "opapack-catalog"}, {"version", 1}, {"objects", objects}});
  // The old catalog's meshes, now unused; only folders named after this catalog are removed.
  for (const auto& old : replaced) {
    const std::string name = old.string();
    if (name != mesh_dir && name.rfind(stem, 0) == 0) {  // a first path component: never a nested path
      std::error_code ec;
      fs::remove_all(folder / old, ec);
    }
  }
}

fs::path default_ycb_properties() { return data_dir() / "ycb_properties.csv"; }

Catalog import_ycb(const fs::path& folder, const fs::path& properties_csv) {
  if (!fs::is_directory(folder)) throw_input(folder.string(), "YCB folder does not exist");
  const fs::path index_file = folder / "index.json";
  return json_input_errors(index_file.string(), [&] {
    const json index = read_json_file(index_file);
    if (!index.is_array()) throw_input(index_file.string(), "expected a list of objects");
    const CsvTable table = CsvTable::read_file(properties_csv.string());
    std::vector<std::string> required = {"id", "name", "category"};
    for (const auto& c : properties::csv_columns()) required.push_back(c);
    table.require_columns(required);
    std::map<std::string, const CsvRow*> labels;
    for (const auto& row : table.rows()) labels[row.required("id")] = &row;

    std::vector<CatalogObject> objects;
    for (std::size_t i = 0; i < index.size(); ++i) {
      const std::string where = "[" + std::to_string(i) + "]";
      const std::string id = text_field(index[i], "name", index_file.string(), where);
      const auto label = labels.find(id);
      if (label == labels.end()) throw_input(properties_csv.string(), "no row for YCB object '" + id + "'");
      const CsvRow& row = *label->second;
      CatalogObject& object = objects.emplace_back();
      object.id = "ycb_" + id;
      check_object_id(object.id, index_file.string() + " (" + where + ".name)");
      object.name = row.required("name");
      object.category = row.required("category");
      object.subset = "ycb";
      object.properties = properties::from_csv_row(row, false);
      const fs::path mesh_file = folder / id / "mesh.obj";
      object.source = mesh_file.string();
      object.mesh = geometry::load_mesh(mesh_file);
      const int hulls = index[i].value("num_hulls", 0);
      for (int k = 0; k < hulls; ++k) object.convex_parts.push_back(load_convex_part(folder / id / ("hull_" + std::to_string(k) + ".obj")));
      object.decomposition = object.convex_parts.empty() ? Decomposition::kSingleHull : Decomposition::kProvided;
      if (index[i].contains("mass_kg") && index[i]["mass_kg"].is_number()) object.measured_mass_kg = index[i]["mass_kg"].get<double>();
    }
    return finalize_all(std::move(objects), index_file.string());
  });
}

nlohmann::json object_summary_json(const CatalogObject& o) {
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

nlohmann::json object_detail_json(const CatalogObject& o) {
  nlohmann::json j = object_summary_json(o);
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : o.poses) poses.push_back({{"probability", p.probability}, {"hull_facet", p.facet}});
  j["source"] = o.source;
  j["triangles"] = o.mesh.faces.size();
  j["watertight"] = o.watertight;
  j["mass_method"] = geometry::to_string(o.mass.method);
  j["center_of_mass_m"] = {o.mass.center_of_mass_m.x(), o.mass.center_of_mass_m.y(), o.mass.center_of_mass_m.z()};
  j["convex_parts"] = o.convex_parts.size();
  j["decomposition"] = to_string(o.decomposition);
  j["stable_poses"] = poses;
  j["warnings"] = o.warnings;
  if (o.measured_mass_kg) j["measured_mass_kg"] = *o.measured_mass_kg;
  return j;
}

}  // namespace opapack::catalog
