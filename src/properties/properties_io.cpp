#include "opapack/properties/properties_io.hpp"

#include <utility>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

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

Properties from_json(const nlohmann::json& j, const std::string& source, const std::string& path) {
  Properties p;
  for (auto flag : kAllFlags) {
    const std::string column(flag_name(flag));
    const nlohmann::json& value = json_member(j, column, source, path);
    if (!value.is_boolean() && !(value.is_number_integer() && (value == 0 || value == 1))) {
      throw_input(source, "field '" + path + "." + column + "' value " + value.dump() + " is not a boolean");
    }
    p.set(flag, value.is_boolean() ? value.get<bool>() : value.get<int>() == 1);
  }
  const nlohmann::json& level = json_member(j, "density_level", source, path);
  const auto density_level = json_whole_number(level, 0, kMaxDensityLevel);
  if (!density_level) throw_input(source, "field '" + path + ".density_level' value " + level.dump() + " is not an integer in 0..5");
  p.density_level = static_cast<int>(*density_level);
  for (const auto& [key, material] : {std::pair{"outer_material", &p.outer_material}, std::pair{"inner_material", &p.inner_material}}) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) continue;
    if (!it->is_string()) throw_input(source, "field '" + path + "." + key + "' value " + it->dump() + " is not a material name");
    *material = it->get<std::string>();
  }
  validate(p, source + " (" + path + ")");
  return p;
}

}  // namespace opapack::properties
