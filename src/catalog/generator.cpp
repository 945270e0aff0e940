// The generated built-in catalog. Each category fixes its shape family, its size ranges (cm),
// the labels the category implies, and a list of variants (name, outer and inner material,
// which of the two dominates the mass, extra labels). Instances cycle through the variants and
// draw their sizes from a generator seeded per instance, so the output does not depend on the
// thread count. Fragility follows the materials (glass, ceramic, wax, bread, biscuit, fruit),
// density the dominant material's level, both from the material table.
#include "opapack/catalog/generator.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <fmt/format.h>

#include "generator_shapes.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/parallel.hpp"

namespace opapack::catalog {
namespace {

using families::Pieces;
namespace f = families;
constexpr double cm = 0.01;

struct Variant {
  const char* name;   ///< "{vol}" becomes the volume ("330 ml", "1.5 L")
  const char* outer;
  const char* inner;
  char dominant;      ///< 'o' or 'i': which material dominates the mass
  const char* flags;  ///< labels this variant adds to the category's
  int level = -1;     ///< explicit density level (air-filled objects), else the dominant material's
};

/// Draws sizes in centimetres.
struct Draw {
  Rng& rng;
  double operator()(double lo, double hi) { return rng.uniform(lo, hi) * cm; }
};

struct Category {
  const char* slug;  ///< the category, with '_' for spaces; ids are <slug>_<nn>
  const char* subset;
  int count;
  const char* flags;  ///< labels every instance of the category has
  std::vector<Variant> variants;
  std::function<Pieces(Draw&, Rng&)> shape;
};

const char* K = kSubsets[0];
const char* H = kSubsets[1];
const char* D = kSubsets[2];

// Short builders for the table below.
auto box_of(double l0, double l1, double w0, double w1, double h0, double h1) {
  return [=](Draw& d, Rng&) { return f::box(d(l0, l1), d(w0, w1), d(h0, h1)); };
}
auto cyl_of(double r0, double r1, double h0, double h1) {
  return [=](Draw& d, Rng&) { return f::cylinder(d(r0, r1), d(h0, h1)); };
}
auto bottle_of(double r0, double r1, double h0, double h1) {
  return [=](Draw& d, Rng&) {
    const double r = d(r0, r1);
    return f::bottle(r, d(h0, h1), std::max(0.35 * r, 0.009), d(4, 8));
  };
}
auto jar_of(double r0, double r1, double h0, double h1) {
  return [=](Draw& d, Rng&) { return f::jar(d(r0, r1), d(h0, h1), d(1, 2)); };
}
auto produce_of(double r0, double r1, double elong0, double elong1, double noise) {
  return [=](Draw& d, Rng& rng) {
    const double r = d(r0, r1), e = rng.uniform(elong0, elong1);
    return f::produce(r, r * rng.uniform(0.9, 1.0), r * e, noise, rng);
  };
}
auto frustum_of(double rb0, double rb1, double rt0, double rt1, double h0, double h1) {
  return [=](Draw& d, Rng&) { return Pieces{shapes::frustum(d(rb0, rb1), d(rt0, rt1), d(h0, h1), 0, 32)}; };
}
auto tool_of(double hl0, double hl1, double hw, double hh, double headl0, double headl1, double headw, double headh) {
  return [=](Draw& d, Rng&) {
    return f::tool(d(hl0, hl1), d(0.9 * hw, 1.1 * hw), d(0.9 * hh, 1.1 * hh), d(headl0, headl1), d(0.9 * headw, 1.1 * headw),
                   d(0.9 * headh, 1.1 * headh));
  };
}
auto rod_of(double hr, double hl0, double hl1, double sr, double sl0, double sl1) {
  return [=](Draw& d, Rng&) { return f::rod_tool(d(0.9 * hr, 1.1 * hr), d(hl0, hl1), d(0.9 * sr, 1.1 * sr), d(sl0, sl1)); };
}

// The material-first labels of a variant: fragility and density from the material table.
properties::Properties label(const Category& c, const Variant& v) {
  properties::Properties p;
  for (const char* flags : {c.flags, v.flags}) {
    std::istringstream words(flags);
    for (std::string w; words >> w;) {
      const auto flag = properties::flag_from_name(w);
      if (!flag) throw_internal(std::string("generator: unknown flag '") + w + "' in " + c.slug);
      p.set(*flag, true);
    }
  }
  p.outer_material = v.outer;
  p.inner_material = v.inner;
  const auto* outer = properties::find_material(v.outer);
  const auto* inner = properties::find_material(v.inner);
  if (outer == nullptr || inner == nullptr) throw_internal(std::string("generator: unknown material in ") + c.slug);
  // A fragile shell breaks; fragile contents spoil only inside a soft wrapper (crackers in a
  // box, not peaches in a can).
  const bool soft_wrapper = outer->density_level <= 2 && !outer->fragile && std::string(v.outer) != "steel";
  p.fragile = p.fragile || outer->fragile || (inner->fragile && soft_wrapper);
  // A hollow object (inner air: a pan, a mug, a grater) has the effective density of a thin
  // shell around air, like the guide's inflated ball: its shell's level, at most 2.
  const int dominant_level = (v.dominant == 'o' ? outer : inner)->density_level;
  const bool hollow = std::string(v.inner) == "air";
  p.density_level = v.level >= 0 ? v.level : (hollow ? std::min(dominant_level, 2) : dominant_level);
  return p;
}

std::string volume_words(double volume_m3) {
  const double ml = volume_m3 * 1e6;
  if (ml >= 950) return fmt::format("{:.1f} L", std::round(ml / 100) / 10);
  return fmt::format("{:.0f} ml", std::max(10.0, std::round(ml / 10) * 10));
}

const std::vector<Category>& categories() {
  static const std::vector<Category> table = {
      // ---------------------------------------------------------------- kitchen: cans and tins
      {"soup_can", K, 9, "edible", {{"can of tomato soup", "steel", "water", 'i', ""}, {"can of chicken soup", "steel", "water", 'i', ""}, {"can of lentil soup", "steel", "water", 'i', ""}}, cyl_of(3.2, 3.8, 9, 12)},
      {"bean_can", K, 8, "edible", {{"can of baked beans", "steel", "water", 'i', ""}, {"can of chickpeas", "steel", "water", 'i', ""}, {"can of kidney beans", "steel", "water", 'i', ""}}, cyl_of(3.6, 4.2, 10, 12)},
      {"tuna_can", K, 7, "edible", {{"can of tuna", "steel", "water", 'i', ""}, {"can of salmon", "steel", "water", 'i', ""}}, cyl_of(4.0, 4.6, 3.2, 4.5)},
      {"tomato_can", K, 7, "edible", {{"can of chopped tomatoes", "steel", "water", 'i', ""}, {"can of sweetcorn", "steel", "water", 'i', ""}}, cyl_of(3.6, 4.3, 10.5, 12)},
      {"soda_can", K, 8, "edible", {{"{vol} can of cola", "steel", "water", 'i', ""}, {"{vol} can of lemonade", "steel", "water", 'i', ""}, {"{vol} can of sparkling water", "steel", "water", 'i', ""}}, cyl_of(3.1, 3.4, 11, 16)},
      {"beer_can", K, 6, "edible flammable", {{"{vol} can of beer", "steel", "water", 'i', ""}, {"{vol} can of cider", "steel", "water", 'i', ""}}, cyl_of(3.2, 3.4, 12, 16.5)},
      {"coffee_tin", K, 6, "edible", {{"tin of ground coffee", "steel", "biscuit", 'i', ""}, {"tin of instant coffee", "steel", "biscuit", 'i', ""}}, cyl_of(5, 7, 10, 16)},
      {"cookie_tin", K, 6, "edible", {{"tin of butter cookies", "steel", "biscuit", 'i', ""}, {"tin of shortbread", "steel", "biscuit", 'i', ""}}, cyl_of(8, 11, 5, 9)},
      {"sardine_tin", K, 6, "edible", {{"tin of sardines", "steel", "water", 'i', ""}, {"tin of mackerel", "steel", "water", 'i', ""}}, box_of(10, 12, 6, 8, 2.2, 3)},
      {"pet_food_can", K, 6, "", {{"can of dog food", "steel", "water", 'i', ""}, {"can of cat food", "steel", "water", 'i', ""}}, cyl_of(3.5, 4.2, 4, 11)},
      // ---------------------------------------------------------------- kitchen: jars
      {"jam_jar", K, 8, "edible", {{"glass jar of strawberry jam", "glass", "fruits", 'i', ""}, {"glass jar of honey", "glass", "water", 'i', ""}, {"plastic jar of honey", "plastic", "water", 'i', ""}}, jar_of(3.2, 4.2, 8, 12)},
      {"pickle_jar", K, 7, "edible", {{"glass jar of pickles", "glass", "water", 'i', ""}, {"glass jar of olives", "glass", "water", 'i', ""}}, jar_of(4, 5.5, 12, 18)},
      {"sauce_jar", K, 7, "edible", {{"glass jar of pasta sauce", "glass", "water", 'i', ""}, {"glass jar of curry sauce", "glass", "water", 'i', ""}, {"glass jar of pesto", "glass", "water", 'i', ""}}, jar_of(3.5, 4.5, 9, 15)},
      {"peanut_butter", K, 6, "edible", {{"plastic jar of peanut butter", "plastic", "water", 'i', ""}, {"glass jar of almond butter", "glass", "water", 'i', ""}}, jar_of(4, 5, 10, 14)},
      {"baby_food_jar", K, 6, "edible", {{"jar of baby food", "glass", "fruits", 'i', ""}}, jar_of(2.8, 3.4, 6, 8)},
      {"spice_jar", K, 9, "edible", {{"glass jar of paprika", "glass", "biscuit", 'o', ""}, {"glass jar of cinnamon", "glass", "biscuit", 'o', ""}, {"plastic jar of oregano", "plastic", "biscuit", 'o', ""}}, jar_of(2, 2.6, 8, 11)},
      {"mustard_jar", K, 6, "edible", {{"glass jar of mustard", "glass", "water", 'i', ""}, {"squeeze bottle of mustard", "plastic", "water", 'i', ""}}, jar_of(2.8, 3.6, 9, 13)},
      // ---------------------------------------------------------------- kitchen: bottles
      {"olive_oil", K, 7, "edible flammable", {{"{vol} glass bottle of olive oil", "glass", "water", 'i', ""}, {"{vol} plastic bottle of sunflower oil", "plastic", "water", 'i', ""}}, bottle_of(3, 4.2, 16, 22)},
      {"vinegar", K, 6, "edible", {{"glass bottle of vinegar", "glass", "water", 'i', ""}, {"plastic bottle of vinegar", "plastic", "water", 'i', ""}}, bottle_of(2.8, 3.6, 14, 20)},
      {"wine_bottle", K, 7, "edible flammable", {{"{vol} bottle of red wine", "glass", "water", 'i', ""}, {"{vol} bottle of white wine", "glass", "water", 'i', ""}}, bottle_of(3.6, 4, 17, 20)},
      {"spirits_bottle", K, 5, "edible flammable", {{"bottle of vodka", "glass", "water", 'i', ""}, {"bottle of whisky", "glass", "water", 'i', ""}}, bottle_of(3.5, 4.5, 14, 19)},
      {"beer_bottle", K, 6, "edible flammable", {{"{vol} bottle of beer", "glass", "water", 'i', ""}}, bottle_of(2.8, 3.2, 13, 16)},
      {"water_bottle", K, 8, "edible", {{"{vol} bottle of water", "plastic", "water", 'i', ""}, {"{vol} bottle of sparkling water", "plastic", "water", 'i', ""}}, bottle_of(3, 4.5, 14, 22)},
      {"soda_bottle", K, 7, "edible", {{"{vol} bottle of cola", "plastic", "water", 'i', ""}, {"{vol} bottle of orange soda", "plastic", "water", 'i', ""}}, bottle_of(3.8, 5, 18, 23)},
      {"ketchup", K, 7, "edible", {{"squeeze bottle of ketchup", "plastic", "water", 'i', ""}, {"glass bottle of ketchup", "glass", "water", 'i', ""}, {"bottle of barbecue sauce", "plastic", "water", 'i', ""}}, bottle_of(2.8, 3.6, 12, 16)},
      {"soy_sauce", K, 6, "edible", {{"glass bottle of soy sauce", "glass", "water", 'i', ""}, {"bottle of hot sauce", "glass", "water", 'i', ""}}, bottle_of(2, 2.8, 10, 15)},
      {"syrup", K, 5, "edible", {{"bottle of maple syrup", "glass", "water", 'i', ""}, {"bottle of chocolate syrup", "plastic", "water", 'i', ""}}, bottle_of(2.8, 3.4, 12, 16)},
      {"juice_bottle", K, 7, "edible", {{"{vol} bottle of orange juice", "plastic", "water", 'i', ""}, {"{vol} glass bottle of apple juice", "glass", "water", 'i', ""}}, bottle_of(3.2, 4.5, 14, 21)},
      {"milk_bottle", K, 5, "edible", {{"{vol} glass bottle of milk", "glass", "water", 'i', ""}, {"{vol} plastic bottle of milk", "plastic", "water", 'i', ""}}, bottle_of(3.5, 4.5, 15, 20)},
      // ---------------------------------------------------------------- kitchen: cartons and boxes
      {"milk_carton", K, 8, "edible", {{"{vol} carton of milk", "paper", "water", 'i', ""}, {"{vol} carton of oat milk", "paper", "water", 'i', ""}}, box_of(6.5, 9.5, 6.5, 9.5, 12, 24)},
      {"juice_carton", K, 7, "edible", {{"{vol} carton of orange juice", "paper", "water", 'i', ""}, {"{vol} carton of apple juice", "paper", "water", 'i', ""}}, box_of(5, 9.5, 4, 6.5, 10, 24)},
      {"broth_carton", K, 5, "edible", {{"carton of vegetable broth", "paper", "water", 'i', ""}, {"carton of cream", "paper", "water", 'i', ""}}, box_of(6, 9, 4, 6, 10, 20)},
      {"egg_carton", K, 8, "fragile edible", {{"carton of six eggs", "cardboard", "water", 'i', ""}, {"carton of twelve eggs", "cardboard", "water", 'i', ""}, {"plastic box of quail eggs", "plastic", "water", 'i', ""}}, box_of(15, 30, 10, 11, 6, 7.5)},
      {"cereal_box", K, 9, "edible", {{"box of corn flakes", "cardboard", "biscuit", 'i', ""}, {"box of muesli", "cardboard", "biscuit", 'i', ""}, {"box of granola", "cardboard", "biscuit", 'i', ""}}, box_of(17, 24, 5, 8, 22, 29)},
      {"cracker_box", K, 8, "edible", {{"box of crackers", "cardboard", "biscuit", 'i', ""}, {"box of crispbread", "cardboard", "biscuit", 'i', ""}, {"box of wafers", "cardboard", "biscuit", 'i', ""}}, box_of(12, 20, 5, 8, 14, 22)},
      {"cookie_box", K, 7, "edible", {{"box of chocolate cookies", "cardboard", "biscuit", 'i', ""}, {"pack of digestive biscuits", "paper", "biscuit", 'i', ""}}, box_of(15, 22, 6, 8, 5, 7)},
      {"pasta_box", K, 7, "edible", {{"box of spaghetti", "cardboard", "paper", 'i', ""}, {"box of penne", "cardboard", "paper", 'i', ""}, {"bag of fusilli", "plastic", "paper", 'i', ""}}, box_of(18, 28, 5, 9, 3, 7)},
      {"rice_box", K, 6, "edible", {{"box of rice", "cardboard", "paper", 'i', ""}, {"box of couscous", "cardboard", "paper", 'i', ""}}, box_of(12, 18, 6, 9, 16, 22)},
      {"tea_box", K, 7, "edible", {{"box of black tea", "cardboard", "paper", 'i', ""}, {"box of green tea", "cardboard", "paper", 'i', ""}, {"box of herbal tea", "cardboard", "paper", 'i', ""}}, box_of(12, 16, 6, 8, 6, 8)},
      {"sugar_box", K, 6, "edible", {{"box of sugar", "cardboard", "water", 'i', ""}, {"box of salt", "cardboard", "water", 'i', ""}}, box_of(9, 12, 5, 7, 14, 19)},
      {"cake_mix", K, 6, "edible", {{"box of cake mix", "cardboard", "paper", 'i', ""}, {"box of pancake mix", "cardboard", "paper", 'i', ""}}, box_of(15, 20, 4, 6, 18, 24)},
      {"chocolate_bar", K, 8, "edible", {{"bar of dark chocolate", "paper", "water", 'i', ""}, {"bar of milk chocolate", "paper", "water", 'i', ""}}, box_of(14, 20, 7, 9, 0.8, 1.5)},
      {"butter", K, 6, "edible", {{"block of butter", "paper", "water", 'i', ""}, {"block of cheddar", "plastic", "water", 'i', ""}, {"tub of margarine", "plastic", "water", 'i', ""}}, box_of(9, 13, 6, 8, 4, 7)},
      {"yogurt", K, 7, "edible", {{"cup of yogurt", "plastic", "water", 'i', ""}, {"pot of cream cheese", "plastic", "water", 'i', ""}}, frustum_of(3, 3.6, 3.6, 4.4, 6, 9)},
      {"chips_bag", K, 7, "soft edible", {{"bag of potato chips", "plastic", "biscuit", 'i', ""}, {"bag of tortilla chips", "plastic", "biscuit", 'i', ""}}, [](Draw& d, Rng& r) { return f::produce(d(9, 13), d(4, 5), d(12, 15), 0.03, r); }},
      {"coffee_bag", K, 6, "edible", {{"bag of coffee beans", "plastic", "biscuit", 'i', ""}, {"bag of ground coffee", "paper", "biscuit", 'i', ""}}, box_of(8, 12, 5, 8, 15, 22)},
      // ---------------------------------------------------------------- kitchen: fresh food
      {"apple", K, 8, "soft edible", {{"red apple", "fruits", "fruits", 'i', ""}, {"green apple", "fruits", "fruits", 'i', ""}}, produce_of(3.5, 4.5, 0.85, 1.0, 0.04)},
      {"citrus", K, 8, "soft edible", {{"orange", "fruits", "fruits", 'i', ""}, {"lemon", "fruits", "fruits", 'i', ""}, {"grapefruit", "fruits", "fruits", 'i', ""}, {"lime", "fruits", "fruits", 'i', ""}}, produce_of(2.8, 5, 0.9, 1.15, 0.03)},
      {"stone_fruit", K, 7, "soft edible", {{"peach", "fruits", "fruits", 'i', ""}, {"plum", "fruits", "fruits", 'i', ""}, {"nectarine", "fruits", "fruits", 'i', ""}}, produce_of(2.5, 3.8, 0.9, 1.05, 0.04)},
      {"pear", K, 6, "soft edible", {{"pear", "fruits", "fruits", 'i', ""}}, produce_of(3.2, 3.8, 1.3, 1.6, 0.05)},
      {"tropical_fruit", K, 7, "soft edible", {{"mango", "fruits", "fruits", 'i', ""}, {"avocado", "fruits", "fruits", 'i', ""}, {"papaya", "fruits", "fruits", 'i', ""}}, produce_of(3.5, 5, 1.2, 1.6, 0.05)},
      {"banana", K, 6, "soft edible", {{"banana", "fruits", "fruits", 'i', ""}}, [](Draw& d, Rng& r) { return f::produce(d(9, 11), d(1.7, 2.1), d(1.7, 2.1), 0.04, r); }},
      {"berries", K, 6, "soft edible", {{"punnet of strawberries", "plastic", "fruits", 'i', ""}, {"punnet of blueberries", "plastic", "fruits", 'i', ""}}, box_of(11, 15, 8, 11, 5, 7)},
      {"tomato", K, 7, "soft edible", {{"tomato", "fruits", "fruits", 'i', ""}, {"bell pepper", "fruits", "fruits", 'i', ""}}, produce_of(3, 4.5, 0.8, 1.0, 0.06)},
      {"root_vegetable", K, 8, "soft edible", {{"potato", "fruits", "fruits", 'i', ""}, {"onion", "fruits", "fruits", 'i', ""}, {"sweet potato", "fruits", "fruits", 'i', ""}}, produce_of(3, 4.5, 0.9, 1.6, 0.08)},
      {"long_vegetable", K, 7, "soft edible", {{"cucumber", "fruits", "fruits", 'i', ""}, {"courgette", "fruits", "fruits", 'i', ""}, {"carrot", "fruits", "fruits", 'i', ""}, {"leek", "fruits", "fruits", 'i', ""}}, [](Draw& d, Rng& r) { return f::produce(d(8, 14), d(1.5, 2.8), d(1.5, 2.8), 0.04, r); }},
      {"melon", K, 5, "soft edible", {{"cantaloupe melon", "fruits", "fruits", 'i', ""}, {"honeydew melon", "fruits", "fruits", 'i', ""}}, produce_of(6.5, 8, 0.9, 1.1, 0.03)},
      {"bread_loaf", K, 8, "soft edible", {{"loaf of white bread", "bread", "bread", 'i', ""}, {"loaf of rye bread", "bread", "bread", 'i', ""}, {"loaf of sourdough", "bread", "bread", 'i', ""}}, [](Draw& d, Rng&) { return f::loaf(d(18, 26), d(10, 12), d(6, 8), d(3, 5)); }},
      {"baguette", K, 5, "soft edible", {{"baguette", "bread", "bread", 'i', ""}, {"ciabatta", "bread", "bread", 'i', ""}}, [](Draw& d, Rng&) { return f::loaf(d(24, 29), d(6, 8), d(2, 3), d(3, 4)); }},
      {"bread_roll", K, 7, "soft edible", {{"bread roll", "bread", "bread", 'i', ""}, {"croissant", "bread", "bread", 'i', ""}, {"muffin", "bread", "bread", 'i', ""}, {"bagel", "bread", "bread", 'i', ""}}, [](Draw& d, Rng& r) { return f::produce(d(4, 6), d(4, 5.5), d(2.5, 3.5), 0.05, r); }},
      {"cake_box", K, 5, "soft edible", {{"boxed sponge cake", "cardboard", "bread", 'i', ""}, {"boxed cheesecake", "cardboard", "bread", 'i', ""}}, box_of(15, 22, 15, 22, 7, 11)},
      // ---------------------------------------------------------------- kitchen: tableware
      {"mug", K, 8, "", {{"ceramic mug", "ceramic", "air", 'o', ""}, {"porcelain coffee cup", "ceramic", "air", 'o', ""}, {"enamel camping mug", "steel", "air", 'o', ""}, {"plastic travel mug", "plastic", "air", 'o', ""}}, [](Draw& d, Rng&) { return f::mug(d(3.5, 4.5), d(8, 11), d(2, 3)); }},
      {"drinking_glass", K, 8, "", {{"drinking glass", "glass", "air", 'o', ""}, {"tumbler", "glass", "air", 'o', ""}, {"plastic tumbler", "plastic", "air", 'o', ""}}, frustum_of(2.8, 3.4, 3.4, 4.2, 9, 14)},
      {"wine_glass", K, 6, "", {{"wine glass", "glass", "air", 'o', ""}, {"champagne flute", "glass", "air", 'o', ""}}, [](Draw& d, Rng&) { return f::stemmed_glass(d(3, 4), d(6, 9), d(3.2, 4.5), d(8, 11)); }},
      {"plate", K, 8, "", {{"porcelain dinner plate", "ceramic", "ceramic", 'o', ""}, {"stoneware side plate", "clay", "clay", 'o', ""}, {"melamine plate", "plastic", "plastic", 'o', ""}, {"pack of paper plates", "paper", "paper", 'o', ""}}, [](Draw& d, Rng&) { const double r = d(8.5, 13.5); return Pieces{shapes::frustum(0.7 * r, r, d(1.5, 2.8), 0, 32)}; }},
      {"bowl", K, 8, "", {{"ceramic bowl", "ceramic", "air", 'o', ""}, {"glass mixing bowl", "glass", "air", 'o', ""}, {"plastic bowl", "plastic", "air", 'o', ""}}, frustum_of(3, 5, 6.5, 10, 5, 9)},
      {"teapot", K, 5, "", {{"ceramic teapot", "ceramic", "air", 'o', ""}, {"glass teapot", "glass", "air", 'o', ""}, {"steel teapot", "steel", "air", 'o', ""}}, [](Draw& d, Rng& r) { return f::produce(d(7, 9), d(7, 9), d(6, 8), 0.0, r); }},
      {"food_container", K, 7, "", {{"plastic food container", "plastic", "air", 'o', ""}, {"glass food container", "glass", "air", 'o', ""}}, box_of(12, 20, 9, 14, 5, 9)},
      // ---------------------------------------------------------------- kitchen: utensils
      {"kitchen_knife", K, 9, "sharp", {{"chef's knife", "steel", "steel", 'o', ""}, {"bread knife", "steel", "steel", 'o', ""}, {"paring knife", "steel", "steel", 'o', ""}, {"santoku knife", "steel", "steel", 'o', ""}}, tool_of(9, 12, 2.2, 1.6, 8, 18, 3.5, 0.25)},
      {"fork", K, 7, "sharp", {{"steel table fork", "steel", "steel", 'o', ""}, {"carving fork", "steel", "steel", 'o', ""}}, tool_of(10, 13, 1.2, 0.35, 5, 7, 2.4, 0.35)},
      {"spoon", K, 7, "", {{"steel tablespoon", "steel", "steel", 'o', ""}, {"wooden spoon", "wood", "wood", 'o', ""}, {"steel ladle", "steel", "steel", 'o', ""}}, tool_of(12, 22, 1.4, 0.5, 4, 7, 4, 1.5)},
      {"spatula", K, 6, "", {{"silicone spatula", "synthetic", "synthetic", 'o', ""}, {"steel turner", "steel", "steel", 'o', ""}}, tool_of(14, 20, 1.8, 1.0, 7, 10, 6, 0.3)},
      {"grater", K, 6, "sharp", {{"steel box grater", "steel", "air", 'o', ""}, {"flat steel grater", "steel", "air", 'o', ""}}, frustum_of(5, 6, 3.5, 4.5, 18, 24)},
      {"peeler", K, 6, "sharp", {{"vegetable peeler", "steel", "plastic", 'o', ""}, {"pizza cutter", "steel", "plastic", 'o', ""}, {"can opener", "steel", "steel", 'o', ""}}, tool_of(9, 12, 2.2, 1.5, 5, 7, 4.5, 1.0)},
      {"skewers", K, 5, "sharp", {{"pack of bamboo skewers", "wood", "wood", 'o', ""}, {"set of steel skewers", "steel", "steel", 'o', ""}}, box_of(20, 28, 2.5, 4, 1.5, 2.5)},
      {"rolling_pin", K, 5, "", {{"wooden rolling pin", "wood", "wood", 'o', ""}, {"marble rolling pin", "clay", "clay", 'o', ""}}, [](Draw& d, Rng&) { return f::rod_tool(d(2.5, 3), d(22, 28), d(1.2, 1.5), d(0.5, 1)); }},
      {"cutting_board", K, 6, "", {{"wooden cutting board", "wood", "wood", 'o', ""}, {"plastic cutting board", "plastic", "plastic", 'o', ""}, {"bamboo cutting board", "wood", "wood", 'o', ""}}, box_of(20, 30, 14, 22, 1.2, 2.5)},
      {"frying_pan", K, 6, "", {{"steel frying pan", "steel", "air", 'o', ""}, {"cast iron skillet", "steel", "air", 'o', "", 3}}, [](Draw& d, Rng&) { return f::pan(d(8, 11), d(3.5, 5), d(7, 9)); }},
      {"saucepan", K, 6, "", {{"steel saucepan", "steel", "air", 'o', ""}, {"enamel milk pan", "steel", "air", 'o', ""}}, [](Draw& d, Rng&) { return f::pan(d(6.5, 8.5), d(7, 11), d(6, 9)); }},
      {"baking_tray", K, 5, "", {{"steel baking tray", "steel", "air", 'o', ""}, {"muffin tin", "steel", "air", 'o', ""}, {"glass baking dish", "glass", "air", 'o', ""}}, box_of(22, 30, 16, 24, 1.5, 5)},
      {"salt_shaker", K, 6, "edible", {{"glass salt shaker", "glass", "water", 'o', ""}, {"plastic pepper grinder", "plastic", "biscuit", 'o', ""}, {"wooden pepper mill", "wood", "biscuit", 'o', ""}}, cyl_of(2, 2.8, 8, 16)},
      {"foil_roll", K, 6, "", {{"roll of aluminium foil", "cardboard", "steel", 'i', "", 2}, {"roll of cling film", "cardboard", "plastic", 'i', ""}, {"roll of baking paper", "cardboard", "paper", 'i', ""}}, box_of(28, 30, 4, 5, 4, 5)},
      {"paper_towels", K, 5, "soft", {{"roll of paper towels", "paper", "air", 'o', "", 1}}, cyl_of(5.5, 6.5, 20, 28)},
      // Kitchen orders also hold cleaning products, matches and a few remedies.
      {"oven_cleaner", K, 5, "household_chemical", {{"spray can of oven cleaner", "steel", "water", 'i', ""}, {"bottle of descaler", "plastic", "water", 'i', ""}}, bottle_of(3.2, 4, 14, 19)},
      {"kitchen_matches", K, 5, "ignition flammable", {{"box of kitchen matches", "cardboard", "wood", 'i', ""}}, box_of(10, 12, 5, 6.5, 2, 3)},
      {"gas_lighter", K, 5, "ignition", {{"gas stove lighter", "plastic", "steel", 'o', ""}, {"long-reach candle lighter", "plastic", "steel", 'o', ""}}, tool_of(10, 14, 2.2, 1.5, 8, 12, 1.0, 1.0)},
      {"antacid", K, 5, "medicine", {{"roll of antacid tablets", "paper", "plastic", 'o', ""}, {"box of throat lozenges", "cardboard", "plastic", 'o', ""}}, box_of(6, 9, 2, 3, 2, 3)},
      // ---------------------------------------------------------------- hardware: tools
      {"claw_hammer", H, 9, "sharp", {{"claw hammer", "steel", "wood", 'o', ""}, {"ball-peen hammer", "steel", "wood", 'o', ""}, {"steel framing hammer", "steel", "steel", 'o', ""}}, tool_of(22, 29, 2.8, 2.2, 2.8, 3.5, 10, 2.8)},
      {"mallet", H, 6, "sharp", {{"rubber mallet", "synthetic", "wood", 'o', ""}, {"wooden mallet", "wood", "wood", 'o', ""}}, [](Draw& d, Rng&) { return f::tool(d(20, 26), 2.6 * cm, 2.6 * cm, d(5, 7), d(8, 11), d(5, 7)); }},
      {"screwdriver", H, 9, "sharp", {{"flat-head screwdriver", "steel", "plastic", 'o', ""}, {"Phillips screwdriver", "steel", "plastic", 'o', ""}, {"stubby screwdriver", "steel", "plastic", 'o', ""}}, rod_of(1.5, 7, 11, 0.35, 4, 15)},
      {"screwdriver_set", H, 6, "sharp", {{"precision screwdriver set", "plastic", "steel", 'i', "", 2}, {"bit set in a case", "plastic", "steel", 'i', "", 2}}, box_of(12, 20, 7, 11, 2.5, 4)},
      {"cordless_drill", H, 7, "sharp", {{"cordless drill", "plastic", "steel", 'o', ""}, {"impact driver", "plastic", "steel", 'o', ""}, {"hammer drill", "plastic", "steel", 'o', ""}}, [](Draw&, Rng& r) { return f::drill(r.uniform(0.8, 0.98)); }},
      {"drill_bits", H, 6, "sharp", {{"case of drill bits", "plastic", "steel", 'i', "", 2}, {"set of wood drill bits", "plastic", "steel", 'i', "", 2}}, box_of(12, 20, 5, 9, 1.8, 3)},
      {"wrench", H, 8, "", {{"combination wrench", "steel", "steel", 'o', ""}, {"adjustable wrench", "steel", "steel", 'o', ""}, {"pipe wrench", "steel", "steel", 'o', ""}}, tool_of(12, 22, 2, 0.8, 3, 5, 4, 1.2)},
      {"socket_set", H, 5, "", {{"socket set in a case", "plastic", "steel", 'i', "", 3}, {"hex key set", "plastic", "steel", 'i', "", 3}}, box_of(18, 28, 10, 16, 4, 7)},
      {"pliers", H, 7, "", {{"combination pliers", "steel", "steel", 'o', ""}, {"needle-nose pliers", "steel", "steel", 'o', ""}, {"locking pliers", "steel", "steel", 'o', ""}}, tool_of(10, 13, 4, 1.2, 5, 7, 1.8, 1.0)},
      {"wire_cutters", H, 6, "sharp", {{"wire cutters", "steel", "steel", 'o', ""}, {"tin snips", "steel", "steel", 'o', ""}}, tool_of(10, 14, 4, 1.2, 4, 6, 2, 0.8)},
      {"c_clamp", H, 7, "", {{"steel C-clamp", "steel", "steel", 'o', ""}, {"cast iron G-clamp", "steel", "steel", 'o', ""}}, [](Draw& d, Rng&) { return f::clamp(d(8, 15), d(1.2, 1.8)); }},
      {"spring_clamp", H, 6, "", {{"plastic spring clamp", "plastic", "steel", 'o', ""}, {"quick-grip bar clamp", "plastic", "steel", 'o', ""}}, [](Draw& d, Rng&) { return f::clamp(d(9, 16), d(1.5, 2.2)); }},
      {"utility_knife", H, 6, "sharp", {{"utility knife", "plastic", "steel", 'o', ""}, {"box cutter", "plastic", "steel", 'o', ""}}, tool_of(10, 13, 2.2, 1.4, 2, 3, 1.6, 0.4)},
      {"hand_saw", H, 5, "sharp", {{"hand saw", "steel", "steel", 'o', ""}, {"hacksaw", "steel", "steel", 'o', ""}, {"coping saw", "steel", "steel", 'o', ""}}, tool_of(10, 12, 3, 2.5, 15, 18, 10, 0.2)},
      {"chisel", H, 6, "sharp", {{"wood chisel", "steel", "wood", 'o', ""}, {"cold chisel", "steel", "steel", 'o', ""}, {"awl", "steel", "wood", 'o', ""}}, rod_of(1.4, 9, 12, 0.6, 8, 13)},
      {"tape_measure", H, 6, "", {{"5 m tape measure", "plastic", "steel", 'o', ""}, {"8 m tape measure", "plastic", "steel", 'o', ""}}, box_of(6.5, 8, 3.5, 4.5, 6.5, 8)},
      {"spirit_level", H, 5, "", {{"spirit level", "steel", "air", 'o', ""}, {"torpedo level", "plastic", "air", 'o', ""}}, box_of(20, 29, 2, 3, 4, 6)},
      {"flashlight", H, 6, "", {{"LED flashlight", "steel", "steel", 'o', "", 3}, {"plastic torch", "plastic", "steel", 'o', ""}}, bottle_of(1.5, 2.5, 12, 18)},
      {"extension_cord", H, 5, "", {{"coiled extension cord", "plastic", "steel", 'o', ""}, {"power strip", "plastic", "steel", 'o', ""}}, box_of(14, 22, 5, 7, 4, 6)},
      {"work_gloves", H, 6, "soft", {{"pair of work gloves", "synthetic", "air", 'o', "", 1}, {"pair of rubber gloves", "synthetic", "air", 'o', "", 1}}, box_of(20, 26, 10, 13, 2, 4)},
      {"safety_glasses", H, 5, "", {{"safety glasses", "plastic", "air", 'o', ""}, {"ear defenders", "plastic", "synthetic", 'o', ""}}, box_of(14, 17, 5, 7, 4, 7)},
      // ---------------------------------------------------------------- hardware: fasteners and supplies
      {"screw_box", H, 8, "sharp", {{"box of steel screws", "cardboard", "steel", 'i', "", 3}, {"box of wood screws", "cardboard", "steel", 'i', "", 3}, {"tub of drywall screws", "plastic", "steel", 'i', "", 3}}, box_of(7, 12, 4.5, 7, 3, 5)},
      {"nail_box", H, 7, "sharp", {{"box of nails", "cardboard", "steel", 'i', "", 3}, {"box of panel pins", "cardboard", "steel", 'i', "", 3}}, box_of(7, 12, 4.5, 7, 3, 5)},
      {"bolt_box", H, 6, "", {{"box of bolts and nuts", "cardboard", "steel", 'i', "", 3}, {"box of washers", "cardboard", "steel", 'i', "", 3}}, box_of(7, 12, 4.5, 7, 3, 5)},
      {"duct_tape", H, 7, "", {{"roll of duct tape", "plastic", "paper", 'o', ""}, {"roll of masking tape", "paper", "paper", 'o', ""}, {"roll of electrical tape", "plastic", "paper", 'o', ""}}, cyl_of(4, 6, 1.8, 5)},
      {"glue_bottle", H, 7, "household_chemical", {{"bottle of wood glue", "plastic", "water", 'i', ""}, {"bottle of PVA glue", "plastic", "water", 'i', ""}, {"tube of construction adhesive", "plastic", "water", 'i', ""}}, bottle_of(2.2, 3, 10, 15)},
      {"super_glue", H, 6, "household_chemical", {{"tube of super glue", "plastic", "water", 'i', ""}, {"tube of epoxy", "plastic", "water", 'i', ""}, {"tube of silicone sealant", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::tube(d(7, 20), d(2, 4.5), d(1.5, 3.5)); }},
      {"paint_tin", H, 7, "household_chemical", {{"{vol} tin of wall paint", "steel", "water", 'i', ""}, {"{vol} tin of wood varnish", "steel", "water", 'i', "flammable"}, {"{vol} tin of gloss paint", "steel", "water", 'i', ""}}, cyl_of(5.5, 9, 7, 13)},
      {"spray_paint", H, 6, "household_chemical flammable", {{"can of spray paint", "steel", "water", 'i', ""}, {"can of primer spray", "steel", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::aerosol(d(2.8, 3.3), d(16, 21)); }},
      {"lubricant", H, 6, "household_chemical flammable", {{"can of penetrating oil", "steel", "water", 'i', ""}, {"can of silicone lubricant", "steel", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::aerosol(d(2.2, 3), d(14, 20)); }},
      {"solvent", H, 5, "household_chemical flammable", {{"bottle of white spirit", "plastic", "water", 'i', ""}, {"bottle of paint thinner", "plastic", "water", 'i', ""}, {"bottle of acetone", "plastic", "water", 'i', ""}}, bottle_of(3.5, 4.5, 15, 21)},
      {"paint_brush", H, 6, "", {{"paint brush", "wood", "synthetic", 'o', ""}, {"set of paint brushes", "wood", "synthetic", 'o', ""}}, tool_of(12, 16, 1.5, 1.2, 4, 6, 5, 1.5)},
      {"paint_roller", H, 5, "", {{"paint roller", "plastic", "synthetic", 'o', ""}, {"paint tray", "plastic", "plastic", 'o', ""}}, box_of(20, 28, 10, 18, 3, 6)},
      {"sandpaper", H, 5, "", {{"pack of sandpaper", "paper", "paper", 'o', ""}, {"sanding block", "synthetic", "synthetic", 'o', "", 1}}, box_of(11, 23, 9, 14, 0.5, 3)},
      {"light_bulb", H, 8, "", {{"incandescent light bulb", "glass", "air", 'o', ""}, {"halogen bulb", "glass", "air", 'o', ""}, {"LED bulb", "glass", "plastic", 'o', ""}}, [](Draw& d, Rng&) { return f::bulb(d(2.6, 3.2), d(1.2, 1.4), d(2, 2.8)); }},
      {"fluorescent_tube", H, 5, "fragile", {{"boxed fluorescent tube", "cardboard", "glass", 'i', ""}, {"boxed LED strip", "cardboard", "plastic", 'i', ""}}, box_of(24, 29, 3, 4, 3, 4)},
      // ---------------------------------------------------------------- stationery
      {"stapler", H, 6, "", {{"desk stapler", "steel", "steel", 'o', "", 3}, {"plastic stapler", "plastic", "steel", 'o', ""}}, box_of(12, 17, 3.5, 4.5, 5, 7)},
      {"staples", H, 5, "sharp", {{"box of staples", "cardboard", "steel", 'i', ""}, {"box of push pins", "plastic", "steel", 'i', ""}}, box_of(5, 8, 3, 5, 1.5, 2.5)},
      {"paper_clips", H, 5, "", {{"box of paper clips", "cardboard", "steel", 'i', ""}, {"box of binder clips", "cardboard", "steel", 'i', ""}}, box_of(5, 8, 3, 5, 1.5, 3)},
      {"scissors", H, 7, "sharp", {{"pair of office scissors", "steel", "plastic", 'o', ""}, {"pair of kitchen shears", "steel", "plastic", 'o', ""}, {"pair of craft scissors", "steel", "plastic", 'o', ""}}, [](Draw& d, Rng&) { return f::scissors(d(15, 24)); }},
      {"marker", H, 7, "", {{"permanent marker", "plastic", "plastic", 'o', ""}, {"whiteboard marker", "plastic", "plastic", 'o', ""}, {"highlighter", "plastic", "plastic", 'o', ""}}, cyl_of(0.8, 1.2, 11, 14)},
      {"pencils", H, 7, "sharp", {{"pack of sharpened pencils", "cardboard", "wood", 'i', ""}, {"box of coloured pencils", "cardboard", "wood", 'i', ""}}, box_of(17, 19, 4, 9, 0.8, 2)},
      {"pens", H, 6, "", {{"pack of ballpoint pens", "plastic", "plastic", 'o', ""}, {"fountain pen in a case", "plastic", "steel", 'o', ""}}, box_of(14, 17, 3, 6, 1.2, 2.5)},
      {"pencil_case", H, 5, "soft", {{"fabric pencil case", "synthetic", "plastic", 'o', ""}}, box_of(18, 22, 6, 9, 3, 6)},
      {"ruler", H, 5, "", {{"steel ruler", "steel", "steel", 'o', ""}, {"plastic ruler", "plastic", "plastic", 'o', ""}, {"wooden ruler", "wood", "wood", 'o', ""}}, box_of(20, 30, 2.5, 4, 0.2, 0.4)},
      {"eraser", H, 5, "", {{"eraser", "synthetic", "synthetic", 'o', ""}, {"pencil sharpener", "plastic", "steel", 'o', ""}}, box_of(4, 6, 2, 3, 1, 2)},
      {"notebook", H, 8, "", {{"A5 notebook", "paper", "paper", 'o', ""}, {"A4 notebook", "paper", "paper", 'o', ""}, {"spiral notepad", "paper", "paper", 'o', ""}}, box_of(14, 29.7, 10, 21, 0.6, 2)},
      {"sticky_notes", H, 5, "", {{"pad of sticky notes", "paper", "paper", 'o', ""}, {"pack of index cards", "paper", "paper", 'o', ""}}, box_of(7.6, 12.7, 7.6, 7.6, 1, 3)},
      {"envelopes", H, 5, "", {{"pack of envelopes", "paper", "paper", 'o', ""}, {"pack of greeting cards", "paper", "paper", 'o', ""}}, box_of(16, 23, 11, 16, 1, 3)},
      {"paper_ream", H, 5, "", {{"ream of printer paper", "paper", "paper", 'o', ""}, {"pad of drawing paper", "paper", "paper", 'o', ""}}, box_of(21, 29.7, 14.8, 21, 2, 5)},
      {"binder", H, 5, "", {{"ring binder", "cardboard", "paper", 'o', ""}, {"document folder", "plastic", "paper", 'o', ""}}, box_of(26, 29.7, 21, 24, 2, 6)},
      {"calculator", H, 5, "fragile", {{"pocket calculator", "plastic", "plastic", 'o', ""}, {"scientific calculator", "plastic", "plastic", 'o', ""}}, box_of(12, 17, 7, 9, 1, 2)},
      {"drawing_compass", H, 5, "sharp", {{"drawing compass in a case", "plastic", "steel", 'i', ""}, {"geometry set", "plastic", "steel", 'i', ""}}, box_of(12, 18, 5, 9, 1.5, 2.5)},
      {"hole_punch", H, 5, "", {{"two-hole punch", "steel", "steel", 'o', "", 3}, {"tape dispenser", "plastic", "steel", 'i', ""}}, box_of(10, 14, 5, 7, 5, 8)},
      {"usb_drive", H, 5, "fragile", {{"boxed USB drive", "plastic", "plastic", 'o', ""}, {"boxed computer mouse", "cardboard", "plastic", 'i', ""}}, box_of(8, 13, 6, 10, 3, 5)},
      // Hardware orders also hold rags, a first aid kit, a torch lighter and checkout snacks.
      {"cleaning_cloths", H, 5, "soft", {{"pack of microfibre cloths", "synthetic", "air", 'o', "", 1}, {"bag of cotton rags", "synthetic", "air", 'o', "", 1}}, box_of(15, 22, 12, 16, 3, 6)},
      {"workshop_first_aid", H, 5, "medicine", {{"workshop first aid kit", "plastic", "synthetic", 'o', ""}, {"eye wash bottle", "plastic", "water", 'i', ""}}, box_of(14, 20, 9, 13, 4, 7)},
      {"blowtorch", H, 5, "ignition flammable", {{"butane blowtorch", "steel", "water", 'i', ""}, {"soldering torch", "steel", "water", 'i', ""}}, bottle_of(2.8, 3.4, 13, 18)},
      {"mints", H, 5, "edible", {{"tin of mints", "steel", "biscuit", 'i', ""}, {"pack of chewing gum", "paper", "biscuit", 'i', ""}}, box_of(6, 9, 4, 6, 1.5, 2.5)},
      // ---------------------------------------------------------------- daily: cleaning
      {"detergent_jug", D, 8, "household_chemical", {{"{vol} jug of laundry detergent", "plastic", "water", 'i', ""}, {"{vol} jug of fabric softener", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::jug(d(11, 15), d(7, 10), d(18, 24)); }},
      {"bleach_jug", D, 8, "household_chemical", {{"{vol} bottle of bleach", "plastic", "water", 'i', ""}, {"{vol} bottle of drain cleaner", "plastic", "water", 'i', ""}, {"{vol} bottle of toilet cleaner", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::jug(d(9, 12), d(6, 8), d(16, 23)); }},
      {"dish_soap", D, 6, "household_chemical", {{"bottle of dish soap", "plastic", "water", 'i', ""}, {"bottle of dishwasher rinse aid", "plastic", "water", 'i', ""}}, box_of(6, 8, 3.5, 5, 18, 23)},
      {"cleaner_spray", D, 8, "household_chemical", {{"spray bottle of glass cleaner", "plastic", "water", 'i', ""}, {"spray bottle of all-purpose cleaner", "plastic", "water", 'i', ""}, {"spray bottle of disinfectant", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::spray(d(3.5, 4.5), d(16, 20), d(7, 9)); }},
      {"insecticide", D, 5, "household_chemical flammable", {{"can of insect spray", "steel", "water", 'i', ""}, {"can of fly killer", "steel", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::aerosol(d(3, 3.5), d(18, 23)); }},
      {"air_freshener", D, 5, "flammable", {{"can of air freshener", "steel", "water", 'i', ""}, {"can of furniture polish", "steel", "water", 'i', "household_chemical"}}, [](Draw& d, Rng&) { return f::aerosol(d(2.8, 3.4), d(17, 22)); }},
      {"disinfectant_wipes", D, 5, "household_chemical", {{"tub of disinfectant wipes", "plastic", "water", 'i', ""}, {"pack of cleaning wipes", "plastic", "water", 'i', ""}}, cyl_of(4, 5, 14, 19)},
      {"laundry_pods", D, 5, "household_chemical", {{"tub of laundry pods", "plastic", "water", 'i', ""}, {"box of washing powder", "cardboard", "water", 'i', ""}}, box_of(14, 20, 10, 14, 10, 16)},
      {"sponge", D, 7, "soft", {{"kitchen sponge", "synthetic", "air", 'o', "", 1}, {"pack of scouring sponges", "synthetic", "air", 'o', "", 1}, {"car sponge", "synthetic", "air", 'o', "", 1}}, box_of(9, 16, 6, 10, 3, 6)},
      {"scrub_brush", D, 5, "", {{"scrubbing brush", "plastic", "synthetic", 'o', ""}, {"dish brush", "plastic", "synthetic", 'o', ""}}, tool_of(10, 15, 2.5, 1.5, 6, 9, 5, 4)},
      {"trash_bags", D, 5, "", {{"roll of bin bags", "cardboard", "plastic", 'i', ""}, {"box of freezer bags", "cardboard", "plastic", 'i', ""}}, box_of(12, 26, 5, 7, 5, 7)},
      {"charcoal", D, 5, "flammable", {{"bag of charcoal briquettes", "paper", "wood", 'i', ""}, {"box of fire lighters", "cardboard", "wood", 'i', "ignition"}}, box_of(18, 28, 10, 16, 6, 12)},
      {"lighter_fluid", D, 5, "flammable household_chemical", {{"can of lighter fluid", "steel", "water", 'i', ""}, {"bottle of lamp oil", "plastic", "water", 'i', ""}}, bottle_of(2.6, 3.2, 12, 17)},
      // ---------------------------------------------------------------- daily: personal care
      {"bar_soap", D, 6, "", {{"bar of soap", "plastic", "water", 'i', ""}, {"boxed bar of soap", "cardboard", "water", 'i', ""}}, box_of(8, 10, 5, 6.5, 2.5, 3.5)},
      {"hand_soap", D, 6, "", {{"pump bottle of hand soap", "plastic", "water", 'i', ""}, {"bottle of body wash", "plastic", "water", 'i', ""}}, bottle_of(3, 4, 12, 17)},
      {"shampoo", D, 8, "", {{"bottle of shampoo", "plastic", "water", 'i', ""}, {"bottle of conditioner", "plastic", "water", 'i', ""}, {"bottle of shower gel", "plastic", "water", 'i', ""}}, box_of(6, 8, 3.5, 5, 16, 22)},
      {"toothpaste", D, 6, "", {{"tube of toothpaste", "plastic", "water", 'i', ""}, {"tube of hand cream", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::tube(d(15, 20), d(3.5, 5), d(2.5, 3.5)); }},
      {"toothbrush", D, 5, "", {{"toothbrush", "plastic", "plastic", 'o', ""}, {"electric toothbrush head pack", "plastic", "plastic", 'o', ""}}, tool_of(13, 15, 1.2, 1.0, 3, 4, 1.3, 1.8)},
      {"mouthwash", D, 5, "flammable", {{"bottle of mouthwash", "plastic", "water", 'i', ""}}, box_of(7, 9, 5, 7, 18, 24)},
      {"razor", D, 5, "sharp", {{"pack of disposable razors", "plastic", "steel", 'o', ""}, {"safety razor", "steel", "steel", 'o', ""}}, tool_of(9, 11, 1.3, 1.0, 1.2, 2, 4.2, 1.2)},
      {"deodorant", D, 6, "flammable", {{"can of deodorant spray", "steel", "water", 'i', ""}, {"can of hairspray", "steel", "water", 'i', ""}, {"can of shaving foam", "steel", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::aerosol(d(2.3, 3.2), d(14, 21)); }},
      {"nail_polish_remover", D, 5, "flammable household_chemical", {{"bottle of nail polish remover", "plastic", "water", 'i', ""}}, bottle_of(2.5, 3.2, 9, 13)},
      {"perfume", D, 5, "flammable", {{"glass bottle of perfume", "glass", "water", 'o', ""}, {"bottle of aftershave", "glass", "water", 'o', ""}}, box_of(5, 8, 3, 5, 8, 13)},
      {"lotion", D, 6, "", {{"bottle of body lotion", "plastic", "water", 'i', ""}, {"bottle of sunscreen", "plastic", "water", 'i', ""}, {"jar of face cream", "glass", "water", 'i', ""}}, bottle_of(2.8, 3.8, 11, 17)},
      {"towel", D, 6, "soft", {{"folded bath towel", "synthetic", "air", 'o', "", 1}, {"folded hand towel", "synthetic", "air", 'o', "", 1}, {"pack of washcloths", "synthetic", "air", 'o', "", 1}}, box_of(18, 28, 12, 20, 4, 9)},
      {"toilet_paper", D, 5, "soft", {{"pack of four toilet rolls", "paper", "air", 'o', "", 1}, {"single toilet roll", "paper", "air", 'o', "", 1}}, box_of(10, 22, 10, 11, 10, 11)},
      {"tissues", D, 5, "soft", {{"box of tissues", "cardboard", "paper", 'o', "", 1}, {"bag of cotton balls", "plastic", "synthetic", 'o', "", 1}}, box_of(12, 24, 11, 12, 6, 10)},
      // ---------------------------------------------------------------- daily: medicine
      {"pill_bottle", D, 8, "medicine", {{"bottle of ibuprofen tablets", "plastic", "plastic", 'o', ""}, {"bottle of vitamin C", "plastic", "plastic", 'o', ""}, {"bottle of fish oil capsules", "plastic", "plastic", 'o', ""}}, cyl_of(2, 3, 6, 11)},
      {"medicine_box", D, 8, "medicine", {{"box of cold medicine", "cardboard", "plastic", 'o', ""}, {"box of antihistamines", "cardboard", "plastic", 'o', ""}, {"box of paracetamol", "cardboard", "plastic", 'o', ""}}, box_of(9, 14, 4, 7, 2, 4)},
      {"cough_syrup", D, 6, "medicine", {{"glass bottle of cough syrup", "glass", "water", 'o', ""}, {"plastic bottle of cough syrup", "plastic", "water", 'i', ""}}, bottle_of(2.5, 3.3, 9, 13)},
      {"eye_drops", D, 5, "medicine", {{"boxed eye drops", "cardboard", "plastic", 'o', ""}, {"boxed nasal spray", "cardboard", "plastic", 'o', ""}}, box_of(3, 4.5, 2.5, 3.5, 8, 11)},
      {"ointment", D, 5, "medicine", {{"tube of antiseptic cream", "plastic", "water", 'i', ""}, {"tube of ointment", "plastic", "water", 'i', ""}}, [](Draw& d, Rng&) { return f::tube(d(10, 15), d(2.5, 4), d(2, 3)); }},
      {"bandages", D, 6, "medicine", {{"box of adhesive bandages", "cardboard", "synthetic", 'o', ""}, {"roll of gauze bandage", "synthetic", "air", 'o', "soft", 1}}, box_of(8, 11, 6, 8, 2.5, 4)},
      {"first_aid_kit", D, 5, "medicine", {{"first aid kit", "plastic", "synthetic", 'o', ""}, {"travel first aid pouch", "synthetic", "synthetic", 'o', "soft"}}, box_of(16, 22, 11, 15, 5, 8)},
      {"thermometer", D, 5, "medicine fragile", {{"boxed digital thermometer", "cardboard", "plastic", 'o', ""}, {"glass thermometer in a case", "plastic", "glass", 'o', ""}}, box_of(12, 16, 3, 5, 2, 3)},
      {"vitamins", D, 5, "medicine", {{"tub of vitamin gummies", "plastic", "plastic", 'o', ""}, {"tube of effervescent vitamins", "plastic", "plastic", 'o', ""}}, cyl_of(2.2, 4, 8, 13)},
      {"rubbing_alcohol", D, 5, "medicine flammable", {{"bottle of rubbing alcohol", "plastic", "water", 'i', ""}, {"bottle of hand sanitiser", "plastic", "water", 'i', ""}}, bottle_of(3, 3.8, 12, 17)},
      // ---------------------------------------------------------------- daily: fire
      {"pillar_candle", D, 7, "soft ignition flammable", {{"pillar candle", "wax", "wax", 'o', ""}, {"scented pillar candle", "wax", "wax", 'o', ""}}, cyl_of(3, 4.5, 7, 15)},
      {"jar_candle", D, 6, "ignition flammable", {{"candle in a glass jar", "glass", "wax", 'i', ""}, {"candle in a tin", "steel", "wax", 'i', ""}}, jar_of(3.5, 5, 7, 11)},
      {"tealights", D, 5, "ignition flammable", {{"bag of tealights", "plastic", "wax", 'i', ""}, {"box of birthday candles", "cardboard", "wax", 'i', ""}}, box_of(10, 16, 8, 12, 2, 4)},
      {"lighter", D, 6, "ignition", {{"disposable lighter", "plastic", "plastic", 'o', ""}, {"refillable lighter", "steel", "steel", 'o', ""}, {"utility lighter", "plastic", "plastic", 'o', ""}}, box_of(2.3, 3.8, 1.1, 1.6, 6, 9)},
      {"matches", D, 6, "ignition flammable", {{"box of matches", "cardboard", "wood", 'i', ""}, {"box of long matches", "cardboard", "wood", 'i', ""}}, box_of(5, 11, 3.5, 5, 1.5, 2.5)},
      // ---------------------------------------------------------------- daily: toys and batteries
      {"plush_toy", D, 6, "soft", {{"plush teddy bear", "synthetic", "air", 'o', "", 1}, {"plush rabbit", "synthetic", "air", 'o', "", 1}}, [](Draw& d, Rng& r) { return f::produce(d(6, 9), d(5, 7), d(8, 12), 0.08, r); }},
      {"toy_ball", D, 6, "soft", {{"inflated toy ball", "plastic", "air", 'o', "", 1}, {"tennis ball", "synthetic", "air", 'o', "", 1}, {"foam ball", "synthetic", "air", 'o', "", 1}}, produce_of(3.3, 8, 1.0, 1.0, 0.0)},
      {"rubber_duck", D, 5, "soft", {{"rubber duck", "synthetic", "air", 'o', "", 1}, {"squeaky toy", "synthetic", "air", 'o', "", 1}}, produce_of(4, 5.5, 0.8, 1.0, 0.06)},
      {"toy_car", D, 5, "", {{"die-cast toy car", "steel", "plastic", 'o', "", 3}, {"plastic toy truck", "plastic", "plastic", 'o', ""}}, box_of(8, 16, 3.5, 7, 3, 6)},
      {"building_blocks", D, 5, "", {{"box of building bricks", "cardboard", "plastic", 'i', ""}, {"wooden blocks", "wood", "wood", 'o', ""}}, box_of(14, 28, 10, 20, 5, 10)},
      {"board_game", D, 5, "", {{"boxed board game", "cardboard", "paper", 'o', ""}, {"jigsaw puzzle", "cardboard", "paper", 'o', ""}}, box_of(22, 29, 16, 26, 4, 7)},
      {"batteries", D, 6, "", {{"pack of AA batteries", "steel", "steel", 'o', "", 3}, {"pack of AAA batteries", "steel", "steel", 'o', "", 3}, {"pack of button cells", "plastic", "steel", 'i', "", 3}}, box_of(4, 10, 1.5, 3, 8, 12)},
      {"phone_charger", D, 5, "fragile", {{"boxed phone charger", "cardboard", "plastic", 'i', ""}, {"boxed earphones", "cardboard", "plastic", 'i', ""}}, box_of(8, 13, 6, 10, 3, 6)},
      // Daily-necessities orders also hold snacks, drinks and small sharp tools.
      {"snack_bar", D, 6, "edible", {{"box of cereal bars", "cardboard", "biscuit", 'i', "fragile"}, {"bag of dried fruit", "plastic", "fruits", 'i', ""}}, box_of(12, 18, 5, 8, 3, 6)},
      {"bottled_drink", D, 6, "edible", {{"{vol} bottle of water", "plastic", "water", 'i', ""}, {"{vol} bottle of iced tea", "plastic", "water", 'i', ""}}, bottle_of(3, 4, 14, 20)},
      {"sewing_kit", D, 5, "sharp", {{"sewing kit", "plastic", "steel", 'o', ""}, {"box of safety pins", "cardboard", "steel", 'i', "", 3}}, box_of(9, 14, 6, 9, 2, 3)},
      {"nail_clippers", D, 5, "sharp", {{"nail clippers", "steel", "steel", 'o', ""}, {"pair of tweezers", "steel", "steel", 'o', ""}, {"manicure set", "synthetic", "steel", 'o', "", 2}}, box_of(6, 11, 2, 5, 1, 2)},
  };
  return table;
}

std::string category_name(const Category& c) {
  std::string name = c.slug;
  for (char& ch : name) ch = ch == '_' ? ' ' : ch;
  return name;
}

}  // namespace

std::vector<CategoryInfo> generator_categories() {
  std::vector<CategoryInfo> out;
  for (const auto& c : categories()) out.push_back({category_name(c), c.subset, c.count});
  return out;
}

std::vector<CatalogObject> generate_objects(std::size_t workers) {
  struct Job {
    const Category* category;
    int instance;
    std::uint64_t stream;
  };
  std::vector<Job> jobs;
  std::uint64_t stream = 0;
  for (const auto& c : categories()) {
    for (int i = 0; i < c.count; ++i) jobs.push_back({&c, i, stream++});
  }
  std::vector<CatalogObject> objects(jobs.size());
  parallel_for(jobs.size(), workers, [&](std::size_t k, std::size_t) {
    const Job& job = jobs[k];
    const Category& c = *job.category;
    const Variant& v = c.variants[static_cast<std::size_t>(job.instance) % c.variants.size()];
    Rng rng(Rng::derive_seed(kGeneratorSeed, job.stream));
    Draw draw{rng};
    CatalogObject& o = objects[k];
    o.id = fmt::format("{}_{:02}", c.slug, job.instance + 1);
    o.category = category_name(c);
    o.subset = c.subset;
    o.source = "builtin";
    o.properties = label(c, v);
    o.convex_parts = c.shape(draw, rng);
    for (const auto& part : o.convex_parts) o.mesh.append(part);
    o.decomposition = Decomposition::kConstructed;
    finalize_object(o);
    std::string name = v.name;
    if (const auto at = name.find("{vol}"); at != std::string::npos) name.replace(at, 5, volume_words(o.mass.volume_m3));
    o.name = name;
  });
  return objects;
}

}  // namespace opapack::catalog
