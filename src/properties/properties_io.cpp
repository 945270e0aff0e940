#include "opapack/properties/properties_io.hpp"

namespace opapack::properties {

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> columns = {"soft",   "sharp",  "fragile",  "density_level", "medicine",
                                                   "edible", "household_chemical", "ignition", "flammable"};
  return columns;
}

std::string to_csv_cells(const Properties& p) {
  std::string out;
  for (const auto& column : csv_columns()) {
    if (!out.empty()) out += ',';
    out += column == "density_level" ? std::to_string(p.density_level) : (p.get(*flag_from_name(column)) ? "1" : "0");
  }
  return out;
}

Properties from_csv_row(const CsvRow& row, bool require_materials) {
  Properties p;
  for (Flag flag : kAllFlags) p.set(flag, row.boolean(std::string(flag_name(flag))));
  p.density_level = static_cast<int>(row.integer("density_level", 0, kMaxDensityLevel));
  p.outer_material = require_materials ? row.required("outer_material") : row.text_or("outer_material", "");
  p.inner_material = require_materials ? row.required("inner_material") : row.text_or("inner_material", "");
  validate(p, row.where());
  return p;
}

nlohmann::json to_json(const Properties& p) {
  nlohmann::json j = {{"density_level", p.density_level}, {"outer_material", p.outer_material}, {"inner_material", p.inner_material}};
  for (Flag flag : kAllFlags) j[std::string(flag_name(flag))] = p.get(flag);
  return j;
}

}  // namespace opapack::properties
