#pragma once
/// @file
/// Packing rules: which pairs of objects must be kept apart, and which objects may carry no or
/// a limited load. The defaults are the four avoidance rules of the paper (properties module);
/// a user's rules file (`--rules FILE`, schema in docs/cli.md) adds to or replaces them:
///
///   {"format": "opapack-rules", "version": 1, "replace_defaults": false,
///    "avoid": [{"a": {"property": "soft"}, "b": {"property": "household_chemical"}}],
///    "max_fragile_load_kg": 1.0,
///    "nothing_on_top_of": [{"property": "fragile"}]}
///
/// A selector is {"property": P} (a flag of the property schema), {"category": C} or {"id": I}.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/catalog/object.hpp"

namespace opapack::packing {

/// Which catalog objects a rule names.
struct ObjectSelector {
  enum class Kind { kProperty, kCategory, kId };
  Kind kind = Kind::kProperty;
  std::string value;  ///< the property's schema name, the category or the object id
  bool matches(const catalog::CatalogObject& object) const;
  /// "property soft", "category raw_meat", "id mug_1".
  std::string describe() const;
  bool operator==(const ObjectSelector&) const = default;
};

/// Objects matching `a` must be kept apart from objects matching `b` (and the other way round).
struct AvoidRule {
  std::string name;  ///< "sharp_soft" for the defaults, "<a value>_<b value>" otherwise
  ObjectSelector a, b;
};

/// At most this many avoid rules, so that a close pair's rules fit one bit mask.
inline constexpr std::size_t kMaxAvoidRules = 32;

struct PackingRules {
  std::vector<AvoidRule> avoid;
  /// The load (kg) any fragile object may carry from the objects above it; none by default.
  std::optional<double> max_fragile_load_kg;
  /// Objects nothing may rest on.
  std::vector<ObjectSelector> nothing_on_top_of;
  /// Whether the user's rules replaced the four default pairs (recorded in reports).
  bool replaced_defaults = false;
};

/// The four avoidance rules of properties::avoidance_rules(), as property selectors, in order.
PackingRules default_rules();

/// Rules from the JSON of a rules file; `source` names it in errors.
/// @throws Error(kInput) "<source>: field 'avoid[1].b.property': unknown property 'sofft' (known:
/// ...)" and likewise for a wrong format or version, a malformed pair or selector, a negative
/// or non-finite limit, an unknown field, or more than kMaxAvoidRules pairs.
PackingRules parse_rules(const nlohmann::json& json, const std::string& source);
/// parse_rules of a file. @throws Error(kInput) naming the file when it cannot be read or parsed.
PackingRules load_rules(const std::filesystem::path& path);
/// The rules in the file format (replace_defaults true, so it reads back to the same rules).
nlohmann::json rules_json(const PackingRules& rules);

}  // namespace opapack::packing
