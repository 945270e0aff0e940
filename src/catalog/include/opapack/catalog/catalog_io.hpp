#pragma once
/// @file
/// Catalog files a user can write by hand, and imports.
///
/// JSON (`*.json`):
///   {"format": "opapack-catalog", "version": 1, "objects": [
///     {"id": "mug_1", "name": "ceramic mug", "category": "mug", "subset": "kitchen",
///      "mesh": "meshes/mug.obj", "parts": ["meshes/mug_0.obj"], "decomposition": "provided",
///      "mass_kg": 0.3, "properties": {"soft": false, ..., "density_level": 4,
///      "outer_material": "ceramic", "inner_material": "air"}}]}
/// `parts`, `decomposition` and `mass_kg` are optional. Paths are relative to the file's folder.
///
/// CSV (`*.csv`), one object a row, meshes beside it:
///   id,name,category,subset,mesh,soft,sharp,fragile,density_level,medicine,edible,
///   household_chemical,ignition,flammable,outer_material,inner_material[,parts][,mass_kg]
/// `parts` is a ';'-separated list of convex part files.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "opapack/catalog/catalog.hpp"

namespace opapack::catalog {

/// Loads a catalog file by extension (.json or .csv).
/// @throws Error(kInput) naming the file, the row or JSON path, the field and the value at fault.
Catalog load_catalog_file(const std::filesystem::path& path);
Catalog load_catalog_json(const std::filesystem::path& path);
Catalog load_catalog_csv(const std::filesystem::path& path);

/// Writes a catalog as JSON. Each object's mesh and convex parts are written as OBJ files in
/// `<folder of path>/<stem>_meshes/<id>/`, so the decomposition is computed once. Replacing a
/// catalog never mixes old and new files, even when killed: the meshes go to a folder of their
/// own (`<stem>_meshes_2/`, ... while the old one is in use), the JSON is switched last, and only
/// then is the folder the old JSON used removed.
/// @throws Error(kOutput).
void save_catalog_json(const Catalog& catalog, const std::filesystem::path& path);

/// Imports a folder of meshes with a property CSV (mesh paths relative to `mesh_folder`).
/// Meshes without parts are decomposed.
Catalog import_folder(const std::filesystem::path& mesh_folder, const std::filesystem::path& properties_csv);

/// Imports the YCB scans: <folder>/index.json plus <id>/mesh.obj and <id>/hull_<k>.obj, with
/// labels from `properties_csv` (columns id plus the property columns). Subset `ycb`.
/// @throws Error(kInput) when the folder, index or a labelled object is missing.
Catalog import_ycb(const std::filesystem::path& folder, const std::filesystem::path& properties_csv);

/// The YCB property file kept in the project (data/ycb_properties.csv).
std::filesystem::path default_ycb_properties();

/// One object as `catalog list --json` shows it: id, name, category, subset, properties,
/// volume_m3, weight_kg and extent_m [x, y, z] (of the mesh's bounding box, object frame).
nlohmann::json object_summary_json(const CatalogObject& object);
/// The summary plus what `catalog show` adds: source, triangles, watertight, mass_method,
/// center_of_mass_m (object frame), convex_parts, decomposition, stable_poses [{probability,
/// hull_facet}], warnings and, when weighed, measured_mass_kg.
nlohmann::json object_detail_json(const CatalogObject& object);

}  // namespace opapack::catalog
