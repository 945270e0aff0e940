#include "opapack/properties/properties.hpp"

#include <algorithm>
#include <cctype>

#include "opapack/core/error.hpp"
#include "opapack/core/text.hpp"
#include "opapack/core/units.hpp"

namespace opapack::properties {

std::string_view flag_name(Flag flag) {
  switch (flag) {
    case Flag::kSoft: return "soft";
    case Flag::kSharp: return "sharp";
    case Flag::kFragile: return "fragile";
    case Flag::kMedicine: return "medicine";
    case Flag::kEdible: return "edible";
    case Flag::kHouseholdChemical: return "household_chemical";
    case Flag::kIgnition: return "ignition";
    case Flag::kFlammable: return "flammable";
  }
  return "?";
}

std::optional<Flag> flag_from_name(std::string_view name) {
  for (Flag f : kAllFlags) {
    if (flag_name(f) == name) return f;
  }
  return std::nullopt;
}

bool Properties::get(Flag flag) const {
  switch (flag) {
    case Flag::kSoft: return soft;
    case Flag::kSharp: return sharp;
    case Flag::kFragile: return fragile;
    case Flag::kMedicine: return medicine;
    case Flag::kEdible: return edible;
    case Flag::kHouseholdChemical: return household_chemical;
    case Flag::kIgnition: return ignition;
    case Flag::kFlammable: return flammable;
  }
  return false;
}

void Properties::set(Flag flag, bool value) {
  switch (flag) {
    case Flag::kSoft: soft = value; break;
    case Flag::kSharp: sharp = value; break;
    case Flag::kFragile: fragile = value; break;
    case Flag::kMedicine: medicine = value; break;
    case Flag::kEdible: edible = value; break;
    case Flag::kHouseholdChemical: household_chemical = value; break;
    case Flag::kIgnition: ignition = value; break;
    case Flag::kFlammable: flammable = value; break;
  }
}

const std::vector<Material>& material_table() {
  static const std::vector<Material> table = {
      {"air", 0, 0.0, false},       {"bread", 1, 0.3, true},     {"biscuit", 1, 0.4, true},
      {"wood", 1, 0.4, false},      {"cardboard", 1, 0.6, false}, {"wax", 2, 0.9, true},
      {"water", 2, 1.0, false},     {"fruits", 2, 1.0, true},    {"synthetic", 2, 1.1, false},
      {"paper", 2, 1.2, false},     {"plastic", 2, 1.4, false},  {"glass", 3, 2.5, true},
      {"clay", 3, 3.1, true},       {"ceramic", 4, 4.2, true},   {"steel", 5, 7.8, false},
  };
  return table;
}

const Material* find_material(std::string_view name) {
  if (name == "synthetic (nylon)" || name == "nylon") name = "synthetic";
  if (name == "fruit") name = "fruits";
  for (const auto& m : material_table()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const std::vector<std::pair<std::string_view, std::string_view>>& material_synonyms() {
  // Each word goes to the table entry with its density level and fragility (docs/properties.md).
  static const std::vector<std::pair<std::string_view, std::string_view>> table = {
      {"metal", "steel"},        {"iron", "steel"},         {"aluminium", "steel"},    {"aluminum", "steel"},
      {"tin", "steel"},          {"copper", "steel"},       {"brass", "steel"},        {"bronze", "steel"},
      {"chrome", "steel"},       {"zinc", "steel"},         {"nickel", "steel"},       {"lead", "steel"},
      {"metallic", "steel"},     {"alloy", "steel"},        {"pewter", "steel"},       {"silver", "steel"},
      {"porcelain", "ceramic"},  {"stoneware", "ceramic"},  {"earthenware", "ceramic"}, {"china", "ceramic"},
      {"terracotta", "clay"},    {"pottery", "clay"},       {"crystal", "glass"},      {"pyrex", "glass"},
      {"rubber", "synthetic"},   {"silicone", "synthetic"}, {"latex", "synthetic"},    {"foam", "synthetic"},
      {"polyester", "synthetic"}, {"fabric", "synthetic"},   {"cloth", "synthetic"},    {"textile", "synthetic"},
      {"cotton", "synthetic"},   {"wool", "synthetic"},     {"leather", "synthetic"},  {"felt", "synthetic"},
      {"sponge", "synthetic"},   {"silk", "synthetic"},     {"linen", "synthetic"},    {"denim", "synthetic"},
      {"fleece", "synthetic"},   {"microfibre", "synthetic"}, {"microfiber", "synthetic"}, {"polystyrene", "plastic"},
      {"polyethylene", "plastic"}, {"polypropylene", "plastic"}, {"pvc", "plastic"},        {"acrylic", "plastic"},
      {"melamine", "plastic"},   {"vinyl", "plastic"},      {"nylon", "synthetic"},    {"liquid", "water"},
      {"juice", "water"},        {"milk", "water"},         {"soap", "water"},         {"gel", "water"},
      {"cream", "water"},        {"oil", "water"},          {"syrup", "water"},        {"food", "fruits"},
      {"fruit", "fruits"},       {"vegetable", "fruits"},   {"meat", "fruits"},        {"cheese", "fruits"},
      {"paraffin", "wax"},       {"carton", "cardboard"},   {"paperboard", "cardboard"}, {"bamboo", "wood"},
      {"cork", "wood"},          {"timber", "wood"},        {"plywood", "wood"},       {"wicker", "wood"},
      {"rattan", "wood"},        {"straw", "wood"},         {"cake", "bread"},         {"pastry", "bread"},
      {"cracker", "biscuit"},    {"cookie", "biscuit"},     {"tissue", "paper"},       {"ceramics", "ceramic"},
  };
  return table;
}

MaterialMatch resolve_material(std::string_view name) {
  std::string key = ascii_lower(name);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  while (!key.empty() && key.front() == ' ') key.erase(key.begin());
  if (key.empty()) return {};
  if (const Material* m = find_material(key)) return {m, "table"};
  const auto synonym = [](const std::string& word) -> MaterialMatch {
    for (const std::string& form : {word, word.size() > 1 && word.back() == 's' ? word.substr(0, word.size() - 1) : word}) {
      if (const Material* m = find_material(form)) return {m, "table"};
      for (const auto& [synonym_word, material] : material_synonyms()) {
        if (synonym_word == form) return {find_material(material), "synonym " + form};
      }
    }
    return {};
  };
  if (auto match = synonym(key); match.material != nullptr) return match;
  // A multi-word name: its last word is the material ("stainless steel", "silicone rubber"),
  // else its first ("glass bottle"-style names written into a material column).
  const auto space = key.rfind(' ');
  if (space == std::string::npos) return {};
  if (auto match = synonym(key.substr(space + 1)); match.material != nullptr) return {match.material, "word " + key.substr(space + 1)};
  const std::string first = key.substr(0, key.find(' '));
  if (auto match = synonym(first); match.material != nullptr) return {match.material, "word " + first};
  return {};
}

double mean_density_kg_m3(int level) {
  static constexpr double kMeans[] = {0.0, 0.425, 1.1, 2.8, 4.2, 7.8};  // g/cm^3, the guide's figures
  if (level < 0 || level > kMaxDensityLevel) {
    throw_input("", "density_level " + std::to_string(level) + " is outside 0..5");
  }
  return kMeans[level] * kGramPerCm3;
}

double weight_kg(double volume_m3, int density_level) { return volume_m3 * mean_density_kg_m3(density_level); }

void validate(const Properties& p, const std::string& source) {
  if (p.density_level < 0 || p.density_level > kMaxDensityLevel) {
    throw_input(source, "density_level " + std::to_string(p.density_level) + " is outside 0..5");
  }
  for (const std::string* material : {&p.outer_material, &p.inner_material}) {
    const bool control = std::any_of(material->begin(), material->end(), [](char c) { return std::iscntrl(static_cast<unsigned char>(c)) != 0; });
    if (material->size() > 64 || control) {
      std::string shown = material->substr(0, 64);
      for (char& c : shown) c = std::iscntrl(static_cast<unsigned char>(c)) != 0 ? '?' : c;  // keep the error one line
      throw_input(source, "material name '" + shown + (material->size() > 64 ? "...'" : "'") + " must be at most 64 printable characters");
    }
  }
}

const std::array<AvoidanceRule, 4>& avoidance_rules() {
  static constexpr std::array<AvoidanceRule, 4> rules = {{
      {"sharp_soft", Flag::kSharp, Flag::kSoft},
      {"medicine_edible", Flag::kMedicine, Flag::kEdible},
      {"chemical_edible", Flag::kHouseholdChemical, Flag::kEdible},
      {"ignition_flammable", Flag::kIgnition, Flag::kFlammable},
  }};
  return rules;
}

unsigned avoidance_mask(const Properties& a, const Properties& b) {
  unsigned mask = 0;
  const auto& rules = avoidance_rules();
  for (std::size_t r = 0; r < rules.size(); ++r) {
    const auto& rule = rules[r];
    if ((a.get(rule.first) && b.get(rule.second)) || (a.get(rule.second) && b.get(rule.first))) mask |= 1u << r;
  }
  return mask;
}

bool must_avoid(const Properties& a, const Properties& b) { return avoidance_mask(a, b) != 0; }

}  // namespace opapack::properties
