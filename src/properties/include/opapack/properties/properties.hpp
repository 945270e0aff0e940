#pragma once
/// @file
/// The object property schema (9 properties plus outer and inner material), the material table,
/// density levels and weights, and the four avoidance rules as data. Definitions follow the
/// labelling guide in docs/properties.md.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace opapack::properties {

/// The boolean properties, in the order of the CSV/JSON schema.
enum class Flag { kSoft, kSharp, kFragile, kMedicine, kEdible, kHouseholdChemical, kIgnition, kFlammable };
inline constexpr std::array<Flag, 8> kAllFlags = {Flag::kSoft,   Flag::kSharp,             Flag::kFragile,
                                                  Flag::kMedicine, Flag::kEdible, Flag::kHouseholdChemical,
                                                  Flag::kIgnition, Flag::kFlammable};
/// Schema name: "soft", "sharp", "fragile", "medicine", "edible", "household_chemical", "ignition", "flammable".
std::string_view flag_name(Flag flag);
std::optional<Flag> flag_from_name(std::string_view name);

inline constexpr int kMaxDensityLevel = 5;

struct Properties {
  bool soft = false;
  bool sharp = false;
  bool fragile = false;
  int density_level = 2;  ///< 0..5, the level of the material that dominates the mass
  bool medicine = false;
  bool edible = false;
  bool household_chemical = false;
  bool ignition = false;
  bool flammable = false;
  std::string outer_material;  ///< a name from the material table, or empty when unknown
  std::string inner_material;

  bool get(Flag flag) const;
  void set(Flag flag, bool value);
  bool operator==(const Properties&) const = default;
};

struct Material {
  std::string_view name;
  int density_level;
  double density_g_cm3;
  bool fragile;
};

/// The material table (OPA-Pack, Table I): air, bread, biscuit, wood, cardboard, wax, water,
/// fruits, synthetic, paper, plastic, glass, clay, ceramic, steel.
const std::vector<Material>& material_table();
/// Looks a material up by name ("synthetic (nylon)" also answers to "synthetic" and "nylon").
const Material* find_material(std::string_view name);

/// A material name outside the table resolved to the table entry that gives it a density level
/// and fragility.
struct MaterialMatch {
  const Material* material = nullptr;  ///< null when nothing resolves the name
  std::string via;                     ///< how: "table", "synonym <word>", "word <word>"
};
/// Any material name: a table entry as find_material does; else, case and spaces aside, a word
/// of the documented synonym table (docs/properties.md: aluminium -> steel, rubber -> synthetic,
/// liquid -> water, porcelain -> ceramic, ...), singular or plural; else the last word of a
/// multi-word name that resolves ("stainless steel" -> steel, "silicone rubber" -> synthetic).
MaterialMatch resolve_material(std::string_view name);
/// The synonym table: (word, table material), in the documented order.
const std::vector<std::pair<std::string_view, std::string_view>>& material_synonyms();

/// Mean density of a level's materials in kg/m^3: 0, 425, 1100, 2800, 4200, 7800.
/// @throws Error(kInput) when level is outside 0..5.
double mean_density_kg_m3(int level);
/// Weight used by rewards and metrics: volume x mean density of the level, kg.
double weight_kg(double volume_m3, int density_level);

/// Material names are open: any name is kept as given. Those outside the table and its synonyms
/// carry no density or fragility of their own (the object's density_level and flags decide).
/// @throws Error(kInput) "<source>: density_level <v> is outside 0..5", or a material name longer
/// than 64 characters or holding a control character.
void validate(const Properties& p, const std::string& source);

/// One avoidance relation: objects a and b must not be close when a has `first` and b has
/// `second`, or the other way round.
struct AvoidanceRule {
  std::string_view name;
  Flag first;
  Flag second;
};
/// sharp/soft (puncture), medicine/edible and household_chemical/edible (contamination),
/// ignition/flammable (fire hazard).
const std::array<AvoidanceRule, 4>& avoidance_rules();
/// True when any rule relates the two objects. Symmetric. An object is never tested against
/// itself here; two distinct candles (ignition and flammable) do relate.
bool must_avoid(const Properties& a, const Properties& b);
/// Bit r set when rule r relates the two objects.
unsigned avoidance_mask(const Properties& a, const Properties& b);

}  // namespace opapack::properties
