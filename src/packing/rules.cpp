#include "opapack/packing/rules.hpp"

#include <cmath>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::packing {
namespace {

using nlohmann::json;

std::string known_flags() {
  std::string out;
  for (const auto flag : properties::kAllFlags) out += (out.empty() ? "" : ", ") + std::string(properties::flag_name(flag));
  return out;
}

ObjectSelector parse_selector(const json& j, const std::string& source, const std::string& path) {
  if (!j.is_object() || j.size() != 1) {
    throw_input(source, "field '" + path + "': a selector is one of {\"property\": P}, {\"category\": C}, {\"id\": I}, not " + j.dump());
  }
  // The object's one member. (Binding to *j.items().begin() kept a reference into a temporary
  // iterator: a use after scope that ASan found under fuzzing.)
  const auto member = j.begin();
  const std::string key = member.key();
  const json& value = member.value();
  if (!value.is_string() || value.get<std::string>().empty()) {
    throw_input(source, "field '" + path + "." + key + "' is not a non-empty string: " + value.dump());
  }
  ObjectSelector s;
  s.value = value.get<std::string>();
  if (key == "property") {
    s.kind = ObjectSelector::Kind::kProperty;
    if (!properties::flag_from_name(s.value)) {
      throw_input(source, "field '" + path + ".property': unknown property '" + s.value + "' (known: " + known_flags() + ")");
    }
  } else if (key == "category") {
    s.kind = ObjectSelector::Kind::kCategory;
  } else if (key == "id") {
    s.kind = ObjectSelector::Kind::kId;
  } else {
    throw_input(source, "field '" + path + "': unknown selector '" + key + "' (known: property, category, id)");
  }
  return s;
}

json selector_json(const ObjectSelector& s) {
  switch (s.kind) {
    case ObjectSelector::Kind::kProperty: return {{"property", s.value}};
    case ObjectSelector::Kind::kCategory: return {{"category", s.value}};
    case ObjectSelector::Kind::kId: return {{"id", s.value}};
  }
  return {};
}

const json& array_member(const json& j, const char* key, const std::string& source) {
  const auto& v = j.at(key);
  if (!v.is_array()) throw_input(source, std::string("field '") + key + "' is not an array: " + v.dump());
  return v;
}

}  // namespace

bool ObjectSelector::matches(const catalog::CatalogObject& object) const {
  switch (kind) {
    case Kind::kProperty: return object.properties.get(*properties::flag_from_name(value));
    case Kind::kCategory: return object.category == value;
    case Kind::kId: return object.id == value;
  }
  return false;
}

std::string ObjectSelector::describe() const {
  switch (kind) {
    case Kind::kProperty: return "property " + value;
    case Kind::kCategory: return "category " + value;
    case Kind::kId: return "id " + value;
  }
  return value;
}

PackingRules default_rules() {
  PackingRules rules;
  for (const auto& rule : properties::avoidance_rules()) {
    rules.avoid.push_back({std::string(rule.name),
                           {ObjectSelector::Kind::kProperty, std::string(properties::flag_name(rule.first))},
                           {ObjectSelector::Kind::kProperty, std::string(properties::flag_name(rule.second))}});
  }
  return rules;
}

PackingRules parse_rules(const json& j, const std::string& source) {
  if (!j.is_object()) throw_input(source, "a rules file is a JSON object, not " + std::string(j.type_name()));
  const auto& format = json_member(j, "format", source, "");
  if (format != "opapack-rules") throw_input(source, "field 'format' is " + format.dump() + ", expected \"opapack-rules\"");
  const auto& version = json_member(j, "version", source, "");
  if (version != 1) throw_input(source, "field 'version' is " + version.dump() + ", this opapack reads version 1");
  for (const auto& [key, value] : j.items()) {
    if (key != "format" && key != "version" && key != "replace_defaults" && key != "avoid" && key != "max_fragile_load_kg" &&
        key != "nothing_on_top_of") {
      throw_input(source, "unknown field '" + key + "' (known: format, version, replace_defaults, avoid, max_fragile_load_kg, nothing_on_top_of)");
    }
  }
  bool replace = false;
  if (j.contains("replace_defaults")) {
    if (!j["replace_defaults"].is_boolean()) throw_input(source, "field 'replace_defaults' is not true or false: " + j["replace_defaults"].dump());
    replace = j["replace_defaults"].get<bool>();
  }
  PackingRules rules = replace ? PackingRules{} : default_rules();
  rules.replaced_defaults = replace;
  if (j.contains("avoid")) {
    const auto& avoid = array_member(j, "avoid", source);
    for (std::size_t k = 0; k < avoid.size(); ++k) {
      const std::string path = "avoid[" + std::to_string(k) + "]";
      const auto& pair = avoid[k];
      if (!pair.is_object() || pair.size() != 2 || !pair.contains("a") || !pair.contains("b")) {
        throw_input(source, "field '" + path + "': a pair is {\"a\": selector, \"b\": selector}, not " + pair.dump());
      }
      AvoidRule rule{"", parse_selector(pair["a"], source, path + ".a"), parse_selector(pair["b"], source, path + ".b")};
      rule.name = rule.a.value + "_" + rule.b.value;
      rules.avoid.push_back(std::move(rule));
    }
  }
  if (rules.avoid.size() > kMaxAvoidRules) {
    throw_input(source, "field 'avoid': " + std::to_string(rules.avoid.size()) + " pairs in all, at most " + std::to_string(kMaxAvoidRules));
  }
  if (j.contains("max_fragile_load_kg")) {
    const auto& limit = j["max_fragile_load_kg"];
    if (!limit.is_null()) {
      if (!limit.is_number() || !std::isfinite(limit.get<double>()) || limit.get<double>() < 0) {
        throw_input(source, "field 'max_fragile_load_kg' must be a number >= 0 (kg), not " + limit.dump());
      }
      rules.max_fragile_load_kg = limit.get<double>();
    }
  }
  if (j.contains("nothing_on_top_of")) {
    const auto& list = array_member(j, "nothing_on_top_of", source);
    for (std::size_t k = 0; k < list.size(); ++k) {
      rules.nothing_on_top_of.push_back(parse_selector(list[k], source, "nothing_on_top_of[" + std::to_string(k) + "]"));
    }
  }
  return rules;
}

PackingRules load_rules(const std::filesystem::path& path) {
  return json_input_errors(path.string(), [&] { return parse_rules(read_json_file(path), path.string()); });
}

json rules_json(const PackingRules& rules) {
  json avoid = json::array();
  for (const auto& rule : rules.avoid) avoid.push_back({{"a", selector_json(rule.a)}, {"b", selector_json(rule.b)}});
  json on_top = json::array();
  for (const auto& s : rules.nothing_on_top_of) on_top.push_back(selector_json(s));
  return {{"format", "opapack-rules"},
          {"version", 1},
          {"replace_defaults", true},
          {"avoid", avoid},
          {"max_fragile_load_kg", rules.max_fragile_load_kg ? json(*rules.max_fragile_load_kg) : json(nullptr)},
          {"nothing_on_top_of", on_top}};
}

}  // namespace opapack::packing
