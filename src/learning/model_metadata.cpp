#include "model_metadata.hpp"

#include <cmath>

#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::learning {

ModelMetadata parse_model_metadata(const std::string& text, const std::string& source) {
  ModelMetadata out;
  try {
    out.json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw_input(source, std::string("model metadata is not JSON: ") + e.what());
  }
  const nlohmann::json& j = out.json;
  if (!j.is_object() || j.value("format", nlohmann::json()) != kModelFormat) throw_input(source, "not an opapack model (format field)");
  if (j.value("format_version", nlohmann::json()) != kModelFormatVersion) {
    throw_input(source, fmt::format("model format_version {} is not {}", j.value("format_version", nlohmann::json()).dump(), kModelFormatVersion));
  }
  out.net = net_config_from_json(json_member(j, "net", source, ""), source);
  const nlohmann::json& grid = json_member(j, "grid", source, "");
  for (const auto& [key, cells] : {std::pair{"nx", &out.nx}, std::pair{"ny", &out.ny}}) {
    const nlohmann::json& value = json_member(grid, key, source, "grid");
    const auto whole = json_whole_number(value, 1, 1024);
    if (!whole) throw_input(source, fmt::format("field 'grid.{}' is {}, not a whole number of cells in 1..1024", key, value.dump()));
    *cells = static_cast<int>(*whole);
  }
  if (const auto it = j.find("method"); it != j.end()) {
    if (!it->is_string()) throw_input(source, "field 'method' is " + it->dump() + ", not a method name");
    out.method = it->get<std::string>();
  }
  if (const auto it = j.find("container"); it != j.end()) {
    out.container = json_input_errors(source, [&] { return packing::container_from_json(*it); });
  }
  if (const auto it = j.find("close_distance_m"); it != j.end()) {
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() <= 0) {
      throw_input(source, "field 'close_distance_m' is " + it->dump() + ", not a positive distance in metres");
    }
    out.close_distance_m = it->get<double>();
  }
  return out;
}

}  // namespace opapack::learning
