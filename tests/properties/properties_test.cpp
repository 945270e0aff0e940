#include <gtest/gtest.h>

#include "opapack/core/error.hpp"
#include "opapack/properties/properties.hpp"
#include "test_support.hpp"

namespace opapack::properties {
namespace {

TEST(Properties, MeanDensitiesPerLevel) {
  const double expected[] = {0, 425, 1100, 2800, 4200, 7800};
  for (int level = 0; level <= 5; ++level) EXPECT_DOUBLE_EQ(mean_density_kg_m3(level), expected[level]);
  EXPECT_THROW(mean_density_kg_m3(6), Error);
  EXPECT_THROW(mean_density_kg_m3(-1), Error);
  // A 1 L steel object weighs 7.8 kg; a 1 L liquid jug 1.1 kg.
  EXPECT_NEAR(weight_kg(0.001, 5), 7.8, 1e-12);
  EXPECT_NEAR(weight_kg(0.001, 2), 1.1, 1e-12);
}

TEST(Properties, MaterialTableMatchesTheGuide) {
  EXPECT_EQ(material_table().size(), 15u);
  EXPECT_EQ(find_material("glass")->density_level, 3);
  EXPECT_TRUE(find_material("glass")->fragile);
  EXPECT_FALSE(find_material("steel")->fragile);
  EXPECT_EQ(find_material("synthetic (nylon)"), find_material("nylon"));
  EXPECT_EQ(find_material("unobtainium"), nullptr);
  // Each level's mean density is the mean of its materials' densities.
  for (int level = 0; level <= 5; ++level) {
    double sum = 0;
    int n = 0;
    for (const auto& m : material_table()) {
      if (m.density_level == level) sum += m.density_g_cm3, ++n;
    }
    EXPECT_NEAR(sum / n * 1000, mean_density_kg_m3(level), 1e-9) << level;
  }
}

TEST(Properties, FourAvoidanceRulesSymmetric) {
  const Properties knife = test::with_flags({Flag::kSharp}), bread = test::with_flags({Flag::kSoft, Flag::kFragile, Flag::kEdible});
  const Properties pills = test::with_flags({Flag::kMedicine}), bleach = test::with_flags({Flag::kHouseholdChemical});
  const Properties lighter = test::with_flags({Flag::kIgnition}), spray = test::with_flags({Flag::kFlammable});
  const Properties candle = test::with_flags({Flag::kIgnition, Flag::kFlammable, Flag::kSoft});
  EXPECT_EQ(avoidance_mask(knife, bread), 1u);
  EXPECT_EQ(avoidance_mask(bread, knife), 1u);
  EXPECT_EQ(avoidance_mask(pills, bread), 2u);
  EXPECT_EQ(avoidance_mask(bleach, bread), 4u);
  EXPECT_EQ(avoidance_mask(lighter, spray), 8u);
  EXPECT_TRUE(must_avoid(candle, candle));  // two distinct candles
  EXPECT_TRUE(must_avoid(knife, candle));   // a candle is soft
  EXPECT_FALSE(must_avoid(knife, pills));
  EXPECT_FALSE(must_avoid(bleach, pills));
  EXPECT_EQ(avoidance_rules().size(), 4u);
}

TEST(Properties, ValidationNamesTheValue) {
  Properties p;
  p.density_level = 9;
  try {
    validate(p, "labels.csv:4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "labels.csv:4: density_level 9 is outside 0..5");
  }
  p.density_level = 2;
  p.outer_material = "adamantium";  // material names are open
  EXPECT_NO_THROW(validate(p, "x"));
  p.outer_material = "line\nbreak";
  try {
    validate(p, "labels.csv:5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "labels.csv:5: material name 'line?break' must be at most 64 printable characters");
  }
  p.outer_material = std::string(65, 'x');
  EXPECT_THROW(validate(p, "x"), Error);
}

// A material outside the table takes a table entry's level and fragility: the table itself,
// the synonym table in either number and any case, or a word of a longer name; unknown stays
// unresolved.
TEST(Properties, OpenMaterialNamesResolveToTheTable) {
  const auto level = [](std::string_view name) {
    const auto m = resolve_material(name);
    return m.material == nullptr ? -1 : m.material->density_level;
  };
  EXPECT_EQ(resolve_material("glass").via, "table");
  EXPECT_EQ(level("Aluminium"), 5);
  EXPECT_EQ(resolve_material("aluminium").via, "synonym aluminium");
  EXPECT_EQ(level("cast iron"), 5);
  EXPECT_EQ(resolve_material("cast iron").via, "word iron");
  EXPECT_EQ(level("stainless steel"), 5);
  EXPECT_EQ(level("rubber"), 2);
  EXPECT_FALSE(resolve_material("rubber").material->fragile);
  EXPECT_EQ(level("liquid"), 2);
  EXPECT_EQ(level("soap"), 2);
  EXPECT_EQ(level("porcelain"), 4);
  EXPECT_TRUE(resolve_material("porcelain").material->fragile);
  EXPECT_EQ(level("  Crystal "), 3);
  EXPECT_EQ(level("metals"), 5);
  EXPECT_EQ(level("food"), 2);
  EXPECT_EQ(level("kryptonite"), -1);
  EXPECT_EQ(level(""), -1);
  for (const auto& [word, material] : material_synonyms()) EXPECT_NE(find_material(material), nullptr) << word;
}

TEST(Properties, FlagNamesRoundTrip) {
  for (Flag f : kAllFlags) EXPECT_EQ(flag_from_name(flag_name(f)), f);
  EXPECT_FALSE(flag_from_name("spiky").has_value());
}

}  // namespace
}  // namespace opapack::properties
