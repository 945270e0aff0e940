#pragma once
/// @file
/// Properties in the project's file formats: the CSV columns shared by catalog property files,
/// the recogniser's example sets and `opapack recognize` output, and the JSON object of catalog
/// files and reports.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/core/csv.hpp"
#include "opapack/properties/properties.hpp"

namespace opapack::properties {

/// The 9 property columns in file order: soft, sharp, fragile, density_level, medicine, edible,
/// household_chemical, ignition, flammable.
const std::vector<std::string>& csv_columns();

/// The 9 property cells of `p` in csv_columns() order, comma-separated (0/1 and the level).
std::string to_csv_cells(const Properties& p);

/// Reads the 9 property columns and outer_material / inner_material from a row. Materials are
/// optional unless `require_materials`.
/// @throws Error(kInput) naming "<file>:<line>", the column and the value at fault.
Properties from_csv_row(const CsvRow& row, bool require_materials);

/// {"soft": false, ..., "density_level": 2, "outer_material": "...", "inner_material": "..."}.
nlohmann::json to_json(const Properties& p);
/// The properties to_json wrote (materials optional), validated. `path` names the object in
/// messages ("objects[3].properties"). @throws Error(kInput) naming `source`, the field and its
/// value.
Properties from_json(const nlohmann::json& j, const std::string& source, const std::string& path);

}  // namespace opapack::properties
