#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "opapack/core/csv.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/properties/properties.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"
#include "opapack/recognition/recognizer.hpp"
#include "opapack/recognition/scoring.hpp"
#include "opapack/recognition/wordnet.hpp"

namespace opapack::recognition {
namespace {

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(NameParser, ContainerOfContents) {
  const ParsedName bleach = parse_name("1 L bottle of bleach");
  EXPECT_EQ(bleach.container, "bottle");
  EXPECT_EQ(bleach.head, "bleach");
  ASSERT_EQ(bleach.quantities.size(), 1u);
  EXPECT_DOUBLE_EQ(bleach.quantities[0].value, 1.0);
  EXPECT_EQ(bleach.quantities[0].unit, "l");

  const ParsedName screws = parse_name("Box of steel screws");
  EXPECT_EQ(screws.container, "box");
  EXPECT_EQ(screws.head, "screw");
  EXPECT_TRUE(has(screws.materials, "steel"));

  const ParsedName oil = parse_name("500ml glass bottle of olive oil");
  EXPECT_EQ(oil.container, "bottle");
  EXPECT_EQ(oil.head, "oil");
  EXPECT_EQ(oil.subject, (std::vector<std::string>{"olive", "oil"}));
  EXPECT_TRUE(has(oil.materials, "glass"));
  ASSERT_EQ(oil.quantities.size(), 1u);
  EXPECT_EQ(oil.quantities[0].unit, "ml");
}

TEST(NameParser, MaterialAndHeadNoun) {
  const ParsedName mug = parse_name("ceramic mug");
  EXPECT_TRUE(mug.container.empty());
  EXPECT_EQ(mug.head, "mug");
  EXPECT_EQ(mug.materials, std::vector<std::string>{"ceramic"});
  const ParsedName knife = parse_name("Chef's knife");
  EXPECT_EQ(knife.head, "knife");
  const ParsedName spoon = parse_name("wooden spoon");
  EXPECT_EQ(spoon.materials, std::vector<std::string>{"wood"});
  const ParsedName pack = parse_name("pack of 6 AA batteries");
  EXPECT_EQ(pack.container, "pack");
  EXPECT_EQ(pack.head, "battery");
  EXPECT_TRUE(parse_name("").tokens.empty());
  EXPECT_TRUE(parse_name("!!!").head.empty());
}

TEST(NameParser, Singulars) {
  EXPECT_EQ(singular("knives"), "knife");
  EXPECT_EQ(singular("boxes"), "box");
  EXPECT_EQ(singular("batteries"), "battery");
  EXPECT_EQ(singular("screws"), "screw");
  EXPECT_EQ(singular("glass"), "glass");
  EXPECT_EQ(singular("scissors"), "scissors");
  EXPECT_EQ(material_word("porcelain"), "ceramic");
  EXPECT_FALSE(material_word("mug").has_value());
}

TEST(WordNet, HypernymChainsAndGlosses) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const WordNet& wn = WordNet::instance();
  const auto knife = wn.senses("knife");
  ASSERT_FALSE(knife.empty());
  EXPECT_TRUE(has(knife[0].hypernyms, "edge tool")) << knife[0].gloss;
  EXPECT_FALSE(knife[0].gloss.empty());
  EXPECT_EQ(knife[0].hypernyms.back(), "entity");
  EXPECT_LT(knife[0].hypernyms.size(), 20u);
  const auto mug = wn.senses("mug");
  EXPECT_TRUE(std::any_of(mug.begin(), mug.end(), [](const NounSense& s) { return has(s.hypernyms, "drinking vessel"); }));
  EXPECT_EQ(wn.base_form("knives"), "knife");
  EXPECT_EQ(wn.base_form("olive oil"), "olive oil");
  EXPECT_TRUE(wn.senses("zzqxv").empty());
  const auto grapes = wn.senses("grapes");
  EXPECT_TRUE(std::any_of(grapes.begin(), grapes.end(), [](const NounSense& s) { return has(s.hypernyms, "edible fruit"); }));
  EXPECT_TRUE(wn.base_form("zzqxv").empty());
  // Same answers every time (the C library keeps global state).
  EXPECT_EQ(wn.senses("knife")[0].hypernyms, knife[0].hypernyms);
}


TEST(LabelledSets, ValidDisjointAndCoveringEveryProperty) {
  const std::string dir = std::string(OPAPACK_SOURCE_DIR) + "/data/recognition/";
  const auto examples = CsvTable::read_file(dir + "examples.csv");
  const auto dev = CsvTable::read_file(dir + "dev_set.csv");
  EXPECT_GE(examples.rows().size(), 40u);
  EXPECT_GE(dev.rows().size(), 80u);
  std::set<std::string> example_names;
  for (const auto& row : examples.rows()) {
    properties::from_csv_row(row, true);
    EXPECT_FALSE(row.required("rationale").empty());
    EXPECT_TRUE(example_names.insert(row.required("name")).second) << row.where();
  }
  std::map<std::string, int> positives;
  int avoidance_pairs = 0;
  std::vector<properties::Properties> dev_labels;
  for (const auto& row : dev.rows()) {
    const auto p = properties::from_csv_row(row, true);
    EXPECT_EQ(example_names.count(row.required("name")), 0u) << row.where() << ": also an example";
    for (auto flag : properties::kAllFlags) positives[std::string(properties::flag_name(flag))] += p.get(flag) ? 1 : 0;
    for (const char* column : {"length_cm", "width_cm", "height_cm"}) EXPECT_GT(row.number(column), 0) << row.where();
    dev_labels.push_back(p);
  }
  for (const auto& [flag, count] : positives) EXPECT_GE(count, 3) << flag;
  for (std::size_t a = 0; a < dev_labels.size(); ++a) {
    for (std::size_t b = a + 1; b < dev_labels.size(); ++b) avoidance_pairs += properties::must_avoid(dev_labels[a], dev_labels[b]) ? 1 : 0;
  }
  EXPECT_GT(avoidance_pairs, 100);
}

}  // namespace
}  // namespace opapack::recognition

namespace opapack::recognition {
namespace {

struct Accuracy {
  std::map<std::string, double> per_flag;
  double density_exact = 0, density_within_one = 0;
  int objects = 0;
};

Accuracy measure(const OfflineRecognizer& recognizer, const std::vector<LabelledExample>& truth, bool print) {
  Accuracy a;
  for (const auto& t : truth) {
    const Recognition r = recognizer.recognize({t.name, 0, 0, 0});
    for (auto flag : properties::kAllFlags) {
      const bool ok = r.properties.get(flag) == t.properties.get(flag);
      a.per_flag[std::string(properties::flag_name(flag))] += ok ? 1 : 0;
      if (!ok && print) std::printf("  %-36s %-18s got %d want %d | %s\n", t.name.c_str(), std::string(properties::flag_name(flag)).c_str(), r.properties.get(flag), t.properties.get(flag), r.rationale.c_str());
    }
    a.density_exact += r.properties.density_level == t.properties.density_level ? 1 : 0;
    a.density_within_one += std::abs(r.properties.density_level - t.properties.density_level) <= 1 ? 1 : 0;
    ++a.objects;
  }
  for (auto& [flag, hits] : a.per_flag) hits /= a.objects;
  a.density_exact /= a.objects;
  a.density_within_one /= a.objects;
  return a;
}

TEST(OfflineRecognizer, DevelopmentSetAccuracy) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const auto examples = load_examples(default_examples());
  const auto dev = load_examples(std::string(OPAPACK_SOURCE_DIR) + "/data/recognition/dev_set.csv");
  const OfflineRecognizer full(examples);
  const Accuracy a = measure(full, dev, std::getenv("OPAPACK_SHOW_ERRORS") != nullptr);
  for (const auto& [flag, acc] : a.per_flag) std::printf("%-20s %.3f\n", flag.c_str(), acc);
  std::printf("density exact %.3f, within one %.3f\n", a.density_exact, a.density_within_one);
  for (const auto& [flag, acc] : a.per_flag) EXPECT_GE(acc, 0.8) << flag;
  EXPECT_GE(a.density_within_one, 0.8);
}

}  // namespace
}  // namespace opapack::recognition

#include "opapack/catalog/catalog.hpp"

namespace opapack::recognition {
namespace {

TEST(OfflineRecognizer, SeparatesEveryAvoidanceClassAndExplains) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const OfflineRecognizer r(load_examples(default_examples()));
  auto labels = [&](const std::string& name) { return r.recognize({name, 10, 10, 10}).properties; };
  EXPECT_EQ(properties::avoidance_mask(labels("kitchen knife"), labels("loaf of bread")), 1u);
  EXPECT_EQ(properties::avoidance_mask(labels("bottle of aspirin tablets"), labels("can of vegetable soup")), 2u);
  EXPECT_EQ(properties::avoidance_mask(labels("bottle of bleach"), labels("apple")) & 4u, 4u);
  EXPECT_EQ(properties::avoidance_mask(labels("box of matches"), labels("bottle of vodka")) & 8u, 8u);
  const Recognition knife = r.recognize({"steel carving knife", 30, 4, 2});
  EXPECT_NE(knife.rationale.find("(artifact: knife > edge tool)"), std::string::npos) << knife.rationale;
  EXPECT_NE(knife.rationale.find("outer steel (named)"), std::string::npos) << knife.rationale;
  EXPECT_NE(knife.rationale.find("sharp yes (named 'knife')"), std::string::npos) << knife.rationale;
  // One clause per property, each yes or no.
  for (auto flag : properties::kAllFlags) {
    const std::string name(properties::flag_name(flag));
    EXPECT_TRUE(knife.rationale.find("; " + name + " yes") != std::string::npos ||
                knife.rationale.find("; " + name + " no") != std::string::npos) << name;
  }
  EXPECT_EQ(knife.properties.density_level, 5);
  EXPECT_GE(knife.confidence, 0.5);
  // Same answer every time.
  EXPECT_EQ(r.recognize({"steel carving knife", 30, 4, 2}).rationale, knife.rationale);
  // Unknown words still get an answer, marked low-confidence.
  const Recognition unknown = r.recognize({"zorblax thingamajig", 5, 5, 5});
  EXPECT_LT(unknown.confidence, 0.5);
  EXPECT_NE(unknown.rationale.find("low confidence"), std::string::npos);
  EXPECT_NO_THROW(properties::validate(unknown.properties, "unknown"));
}

// The built-in catalog's names and labels as a second, larger measure.
TEST(OfflineRecognizer, BuiltinCatalogAccuracy) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const OfflineRecognizer recognizer(load_examples(default_examples()));
  std::vector<LabelledExample> truth;
  const catalog::Catalog builtin = catalog::builtin_catalog();
  for (const auto& o : builtin.objects()) truth.push_back({o.name, o.properties});
  const Accuracy a = measure(recognizer, truth, false);
  for (const auto& [flag, acc] : a.per_flag) std::printf("%-20s %.3f\n", flag.c_str(), acc);
  std::printf("density exact %.3f, within one %.3f (%d objects)\n", a.density_exact, a.density_within_one, a.objects);
  for (const auto& [flag, acc] : a.per_flag) EXPECT_GE(acc, 0.7) << flag;
}

}  // namespace
}  // namespace opapack::recognition

namespace opapack::recognition {
namespace {

TEST(NameParser, PrepositionsContainerAdjectivesAndHyphens) {
  const ParsedName candle = parse_name("citronella candle in a tin");
  EXPECT_EQ(candle.head, "candle");
  EXPECT_EQ(candle.container, "tin");
  const ParsedName jar = parse_name("candle in a glass jar");
  EXPECT_EQ(jar.container, "jar");
  EXPECT_EQ(jar.materials, std::vector<std::string>{"glass"});
  EXPECT_TRUE(jar.material_on_container);
  const ParsedName drops = parse_name("bottle of flea drops for cats");
  EXPECT_EQ(drops.container, "bottle");
  EXPECT_EQ(drops.head, "drop");
  EXPECT_EQ(parse_name("boxed birthday cake").container, "box");
  const ParsedName punnet = parse_name("cherry tomatoes punnet");
  EXPECT_EQ(punnet.container, "punnet");
  EXPECT_EQ(punnet.head, "tomato");
  EXPECT_TRUE(punnet.plural_head);
  EXPECT_EQ(parse_name("cast-iron skillet").materials, std::vector<std::string>{"steel"});
  // Material words among the contents describe the contents, before the container the container.
  EXPECT_FALSE(parse_name("box of steel screws").material_on_container);
  EXPECT_TRUE(parse_name("glass bottle of olive oil").material_on_container);
  // A trailing quantity does not hide that the last word is the thing itself.
  EXPECT_EQ(parse_name("crystal wine glass 500 ml").head, "glass");
}

TEST(WordNet, KnowsWordsOfEveryPartOfSpeech) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const WordNet& wordnet = WordNet::instance();
  EXPECT_TRUE(wordnet.knows("knives"));   // a noun, inflected
  EXPECT_TRUE(wordnet.knows("salted"));   // a verb's participle
  EXPECT_TRUE(wordnet.knows("chesty"));   // an adjective
  EXPECT_FALSE(wordnet.knows("duplo"));   // a brand
  EXPECT_FALSE(wordnet.knows("superglue"));
}

TEST(WordNet, SensesCarryTagCounts) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  // "lager": the wagon camp is the tagged sense, the beer is untagged.
  const auto lager = WordNet::instance().senses("lager");
  ASSERT_EQ(lager.size(), 2u);
  EXPECT_GE(lager[0].tag_count, 1);
  EXPECT_EQ(lager[1].tag_count, 0);
  EXPECT_TRUE(has(lager[1].hypernyms, "beverage"));
}

class Recognise : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  }
  properties::Properties labels(const std::string& name) const { return recognizer_.recognize({name, 10, 10, 10}).properties; }
  std::string why(const std::string& name) const { return recognizer_.recognize({name, 10, 10, 10}).rationale; }
  OfflineRecognizer recognizer_{load_examples(default_examples())};
};

// The sense that must win: context and modifiers outweigh raw frequency.
TEST_F(Recognise, SenseChoiceFollowsContextAndGloss) {
  // A can holds the beer, not the wagon camp that WordNet tags first.
  const auto lager = labels("can of lager");
  EXPECT_TRUE(lager.edible);
  EXPECT_TRUE(lager.flammable);
  EXPECT_NE(why("can of lager").find("'lager' sense 2/2 (food"), std::string::npos) << why("can of lager");
  // "metal" points to an artifact, and the tool's gloss mentions holes: no drink.
  const auto punch = labels("metal hole punch");
  EXPECT_FALSE(punch.edible);
  EXPECT_FALSE(punch.flammable);
  EXPECT_EQ(punch.density_level, 5);
  // The computer mouse, not the rodent; the vegetable, not the plant organ.
  EXPECT_TRUE(labels("wireless mouse").fragile);
  EXPECT_FALSE(labels("wireless mouse").soft);
  const auto onion = labels("red onion");
  EXPECT_TRUE(onion.edible);
  EXPECT_TRUE(onion.soft);
  EXPECT_FALSE(onion.fragile);
  // A plural counts fruit, not cherry wood.
  EXPECT_TRUE(labels("punnet of cherries").edible);
}

// Hypernyms carry the properties to names that no cue list holds.
TEST_F(Recognise, HypernymsReachUnlistedNames) {
  for (const char* spirit : {"bottle of slivovitz", "bottle of grappa", "bottle of mescal"}) {
    const auto p = labels(spirit);
    EXPECT_TRUE(p.edible) << spirit;
    EXPECT_TRUE(p.flammable) << spirit;
    EXPECT_EQ(p.outer_material, "glass") << spirit;
  }
  EXPECT_TRUE(labels("jar of chutney").edible);
  const auto kumquats = labels("bag of kumquats");
  EXPECT_TRUE(kumquats.edible);
  EXPECT_TRUE(kumquats.soft);
  EXPECT_TRUE(labels("pair of pruning shears").sharp);
  EXPECT_TRUE(labels("pair of secateurs").sharp);  // a plural-only entry
  EXPECT_TRUE(labels("tube of ointment").medicine);
  EXPECT_EQ(labels("titanium spork").density_level, 5);  // a kind of cutlery: steel
}

// "X of Y" is read by Y, the contents.
TEST_F(Recognise, ContentsDecideContainers) {
  const auto turps = labels("bottle of turpentine");
  EXPECT_TRUE(turps.household_chemical);
  EXPECT_TRUE(turps.flammable);
  EXPECT_FALSE(turps.edible);
  EXPECT_TRUE(labels("box of drywall screws").sharp);
  EXPECT_EQ(labels("box of drywall screws").density_level, 5);
  EXPECT_TRUE(labels("jar of runny honey").edible);
  EXPECT_FALSE(labels("bag of dry cat food").edible);
  EXPECT_FALSE(labels("bag of dry cat food").fragile);
  EXPECT_TRUE(labels("bottle of fabric conditioner").household_chemical);
  EXPECT_FALSE(labels("bottle of baby shampoo").household_chemical);
  // An aerosol can of a non-food burns; a can of food does not.
  EXPECT_TRUE(labels("can of furniture polish").flammable);
  EXPECT_FALSE(labels("can of chickpeas").flammable);
  // Medicine is never food, however sweet.
  const auto gummies = labels("jar of multivitamin gummies");
  EXPECT_TRUE(gummies.medicine);
  EXPECT_FALSE(gummies.edible);
}

// Compounds and product forms: "steel wool" is no wool, "hand sanitiser gel" is sanitiser.
TEST_F(Recognise, CompoundsAndProductFormsNameTheProduct) {
  const auto wool = labels("steel wool");
  EXPECT_FALSE(wool.soft);
  EXPECT_EQ(wool.density_level, 5);
  EXPECT_NE(why("steel wool").find("'steel wool' sense"), std::string::npos) << why("steel wool");
  const auto gel = labels("bottle of hand sanitiser gel");
  EXPECT_TRUE(gel.medicine);
  EXPECT_TRUE(gel.flammable);
  EXPECT_TRUE(labels("glue stick").household_chemical);
  // A chemical is never food, though it is alcohol.
  const auto spirit = labels("bottle of methylated spirit");
  EXPECT_TRUE(spirit.household_chemical);
  EXPECT_TRUE(spirit.flammable);
  EXPECT_FALSE(spirit.edible);
}

// WordNet's structure beyond one lookup: compound hypernyms, compounds that are not their head,
// closed compounds, unknown heads after a food word.
TEST_F(Recognise, CompoundsAndUnknownHeadsAreReadByTheirParts) {
  // A power saw is a saw (the last word of a compound hypernym), with a plastic body.
  const auto jigsaw = labels("electric jigsaw");
  EXPECT_TRUE(jigsaw.sharp) << why("electric jigsaw");
  EXPECT_EQ(jigsaw.density_level, 2);
  // A rolling pin is a kitchen utensil, not a pin; its gloss says "usually of wood".
  const auto rolling_pin = labels("rolling pin");
  EXPECT_FALSE(rolling_pin.sharp) << why("rolling pin");
  EXPECT_EQ(rolling_pin.outer_material, "wood");
  EXPECT_EQ(rolling_pin.density_level, 1);
  // A power drill is a power tool, as a drill is a tool: it stays a drill.
  EXPECT_TRUE(labels("cordless power drill").sharp) << why("cordless power drill");
  // "superglue" is not in WordNet, "glue" is.
  EXPECT_TRUE(labels("tube of superglue").household_chemical) << why("tube of superglue");
  // An unknown head after a food word is a food product; after any other word it stays itself.
  EXPECT_TRUE(labels("bag of liquorice allsorts").edible) << why("bag of liquorice allsorts");
  const auto sanitiser = labels("bottle of hand sanitiser");
  EXPECT_TRUE(sanitiser.medicine) << why("bottle of hand sanitiser");
  EXPECT_TRUE(sanitiser.flammable);
  EXPECT_FALSE(labels("milk frother").edible) << why("milk frother");  // an agent noun, not milk
  // WordNet hyphenates "hot-water bottle"; the cue's own "bottle" vetoes nothing.
  EXPECT_TRUE(labels("hot water bottle").soft) << why("hot water bottle");
  EXPECT_FALSE(labels("bottle of apple juice").soft);
  // Food in a produce container is fresh produce, though WordNet calls garlic a flavouring.
  EXPECT_TRUE(labels("bulb of garlic").soft) << why("bulb of garlic");
  // A compound named after a material is made of what its gloss says: paper clips are wire.
  EXPECT_EQ(labels("box of paper clips").density_level, 5) << why("box of paper clips");
  // A word WordNet lacks marks a product line: the dictionary's clay brick says nothing of it.
  EXPECT_FALSE(labels("Duplo building brick").fragile) << why("Duplo building brick");
  EXPECT_FALSE(labels("aerosol body spray").household_chemical);
  EXPECT_EQ(labels("aerosol body spray").density_level, 2);  // a can of liquid, not a steel block
  EXPECT_TRUE(labels("aerosol body spray").flammable);
}

// A food's synonyms and kinds do not make it a chemical or a medicine; the name's other words
// (an ailment, a cleaning purpose, a confection) say what the head's form does not.
TEST_F(Recognise, PurposeAndConfectionWordsDecideTheKindOfProduct) {
  const auto spread = labels("jar of chocolate spread");  // "spread" is also a "paste"
  EXPECT_TRUE(spread.edible) << why("jar of chocolate spread");
  EXPECT_FALSE(spread.household_chemical);
  const auto pastilles = labels("tube of fruit pastilles");  // a pastille is a kind of lozenge
  EXPECT_TRUE(pastilles.edible) << why("tube of fruit pastilles");
  EXPECT_FALSE(pastilles.medicine);
  EXPECT_FALSE(pastilles.fragile);  // candy, not fruit
  EXPECT_FALSE(labels("bag of mixed nuts").soft) << why("bag of mixed nuts");  // a nut is a fruit, and hard
  // Ailments by WordNet, in no list: acne is a disease, sickness an illness.
  EXPECT_TRUE(labels("tube of acne gel").medicine) << why("tube of acne gel");
  EXPECT_TRUE(labels("packet of travel sickness patches").medicine) << why("packet of travel sickness patches");
  EXPECT_FALSE(labels("tube of hair gel").medicine);
  // A cleaning purpose outweighs a medicine's form.
  const auto capsules = labels("tub of laundry capsules");
  EXPECT_TRUE(capsules.household_chemical) << why("tub of laundry capsules");
  EXPECT_FALSE(capsules.medicine);
  EXPECT_TRUE(labels("box of paracetamol capsules").medicine);
  // Made of chocolate: candy. Something that holds sugar is no food.
  const auto buttons = labels("bag of chocolate buttons");
  EXPECT_TRUE(buttons.edible) << why("bag of chocolate buttons");
  EXPECT_EQ(buttons.density_level, 2);
  EXPECT_FALSE(labels("sugar bowl").edible) << why("sugar bowl");
  // A portion or shape of a food is that food.
  const auto slices = labels("pack of cheddar slices");  // not the spatula called a slice
  EXPECT_TRUE(slices.edible) << why("pack of cheddar slices");
  EXPECT_EQ(slices.density_level, 2);
  EXPECT_TRUE(labels("box of lasagne sheets").edible) << why("box of lasagne sheets");
  EXPECT_FALSE(labels("bar of soap").edible);
  // Crispbread is crisp, not bread; food in a box does not give under a hand.
  EXPECT_FALSE(labels("pack of crispbread").soft) << why("pack of crispbread");
  EXPECT_FALSE(labels("box of chocolate eclairs").soft) << why("box of chocolate eclairs");
  EXPECT_TRUE(labels("chocolate eclair").soft);
  EXPECT_TRUE(labels("box of tissues").soft);  // no food: the tissues give
  EXPECT_FALSE(labels("box of cocktail sticks").edible) << why("box of cocktail sticks");  // a drink has no sticks
  // A food word favours the sense about food: salad servers are utensils, not computers.
  EXPECT_FALSE(labels("wooden salad servers").fragile) << why("wooden salad servers");
  // A pair of things is the things; a bottled cleaner is plastic whatever it is made with.
  EXPECT_TRUE(labels("pair of headphones").fragile) << why("pair of headphones");
  EXPECT_FALSE(labels("bottle of white vinegar cleaner").fragile) << why("bottle of white vinegar cleaner");
  EXPECT_TRUE(labels("bottle of balsamic vinegar").fragile);
  EXPECT_TRUE(labels("can of wood preserver").household_chemical) << why("can of wood preserver");
  EXPECT_TRUE(labels("pack of baby bibs").soft) << why("pack of baby bibs");  // household linen
  // A food's paste or powder is the food; a soft drink named after beer is no alcohol.
  const auto garlic_paste = labels("tube of garlic paste");
  EXPECT_TRUE(garlic_paste.edible) << why("tube of garlic paste");
  EXPECT_FALSE(garlic_paste.household_chemical);
  EXPECT_TRUE(labels("tub of wallpaper paste").household_chemical);
  EXPECT_FALSE(labels("can of ginger beer").flammable) << why("can of ginger beer");
  EXPECT_TRUE(labels("can of lager").flammable);
  EXPECT_TRUE(labels("bottle of vanilla extract").flammable);
  // An inflatable is a plastic skin around air; a can of a toiletry holds a liquid, not steel.
  const auto ring = labels("inflatable pool ring");
  EXPECT_TRUE(ring.soft) << why("inflatable pool ring");
  EXPECT_EQ(ring.density_level, 1);
  EXPECT_EQ(labels("can of hair mousse").density_level, 2) << why("can of hair mousse");
  // "X set" is a set of X: a socket wrench set is wrenches.
  EXPECT_EQ(labels("socket wrench set").density_level, 5) << why("socket wrench set");
  // Pet food in a tin is wet; a plush toy is fibre around air.
  EXPECT_EQ(labels("tin of cat food").density_level, 2) << why("tin of cat food");
  EXPECT_EQ(labels("bag of dry cat food").density_level, 1);
  EXPECT_EQ(labels("plush unicorn").density_level, 1) << why("plush unicorn");
}

// Words WordNet 3.0 lacks are read by what the lexicon says they mean.
TEST_F(Recognise, TheLexiconCoversWordsWordNetLacks) {
  EXPECT_TRUE(labels("pair of earbuds").fragile) << why("pair of earbuds");  // earphones
  EXPECT_NE(why("pair of earbuds").find("'earbud' (lexicon: earphone)"), std::string::npos) << why("pair of earbuds");
  EXPECT_TRUE(labels("bottle of calpol").medicine) << why("bottle of calpol");
  const auto halloumi = labels("pack of halloumi");
  EXPECT_TRUE(halloumi.edible) << why("pack of halloumi");
  const auto ciabatta = labels("ciabatta");
  EXPECT_TRUE(ciabatta.edible) << why("ciabatta");
  EXPECT_TRUE(ciabatta.soft);
  EXPECT_TRUE(labels("bottle of prosecco").flammable);
  EXPECT_TRUE(labels("pot of skyr").edible) << why("pot of skyr");  // yogurt
  EXPECT_TRUE(labels("bag of doritos").edible) << why("bag of doritos");  // tortilla chips
  const auto moisturiser = labels("tube of tinted moisturiser");
  EXPECT_FALSE(moisturiser.medicine) << why("tube of tinted moisturiser");  // a cosmetic cream
  EXPECT_FALSE(moisturiser.edible);
  EXPECT_TRUE(labels("bottle of descaler").household_chemical) << why("bottle of descaler");
}

// The lexicon holds only words WordNet lacks, and each means a word WordNet knows: an entry for
// a known word would never be read, and one that means an unknown word would read as nothing.
TEST(Lexicon, HoldsOnlyWordsWordNetLacksEachMeaningAWordItKnows) {
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const auto table = CsvTable::read_file(std::string(OPAPACK_SOURCE_DIR) + "/data/recognition/lexicon.csv");
  const WordNet& wn = WordNet::instance();
  std::set<std::string> seen;
  for (const auto& row : table.rows()) {
    const std::string word = row.required("word"), means = row.required("means");
    EXPECT_TRUE(wn.senses(word).empty()) << "'" << word << "' is in WordNet";
    EXPECT_FALSE(wn.senses(means).empty()) << "'" << word << "' means '" << means << "', which WordNet lacks";
    EXPECT_TRUE(seen.insert(word).second) << "'" << word << "' twice";
  }
  EXPECT_GE(seen.size(), 100u);
}

// Food named after its eater, forms of food that WordNet reads as no thing, produce in bunches.
TEST_F(Recognise, EatersFormsAndBunchesOfFood) {
  EXPECT_FALSE(labels("bottle of rose food").edible) << why("bottle of rose food");  // a rose is a plant
  EXPECT_FALSE(labels("tub of fish food").edible) << why("tub of fish food");
  EXPECT_TRUE(labels("jar of baby food").edible) << why("jar of baby food");  // a baby is a person
  EXPECT_TRUE(labels("bag of pork scratchings").edible) << why("bag of pork scratchings");  // not a noise
  EXPECT_TRUE(labels("tub of gravy granules").edible) << why("tub of gravy granules");
  EXPECT_FALSE(labels("milk frother").edible) << why("milk frother");  // an unknown agent noun stays itself
  const auto coriander = labels("bunch of fresh coriander");
  EXPECT_EQ(coriander.outer_material, "fruits") << why("bunch of fresh coriander");
  EXPECT_TRUE(coriander.fragile);
  EXPECT_FALSE(labels("bunch of carrots").fragile);  // sturdy produce
  EXPECT_FALSE(labels("bag of dried mango").fragile) << why("bag of dried mango");
  EXPECT_FALSE(labels("usb charging cable").fragile) << why("usb charging cable");
  EXPECT_TRUE(labels("usb flash drive").fragile);
  EXPECT_EQ(labels("bottle of nail polish").outer_material, "glass") << why("bottle of nail polish");
  EXPECT_FALSE(labels("bag of plant feed granules").edible) << why("bag of plant feed granules");  // food for plants
  EXPECT_FALSE(labels("bottle of perfume oil").edible) << why("bottle of perfume oil");
  // Electric things are devices: the kitchen machine, not the drink it shares a name with.
  EXPECT_FALSE(labels("electric hand mixer").edible) << why("electric hand mixer");
  EXPECT_TRUE(labels("electric hand mixer").fragile);
  EXPECT_TRUE(labels("bottle of tonic mixer").edible) << why("bottle of tonic mixer");
  EXPECT_TRUE(labels("box of porridge sachets").edible) << why("box of porridge sachets");  // a serving, no medicine
  EXPECT_FALSE(labels("box of porridge sachets").medicine);
  EXPECT_TRUE(labels("box of coffee pods").edible) << why("box of coffee pods");
  EXPECT_FALSE(labels("meat thermometer").medicine) << why("meat thermometer");
  EXPECT_TRUE(labels("digital thermometer").medicine);
  // A compound naming only a plant or a condition gives way to its head: ground almonds are almonds.
  EXPECT_TRUE(labels("bag of ground almonds").edible) << why("bag of ground almonds");
  EXPECT_TRUE(labels("tray of chicken breasts").edible) << why("tray of chicken breasts");
  EXPECT_TRUE(labels("bottle of rapeseed oil").edible) << why("bottle of rapeseed oil");  // a lipid, not a plant
  // A closed compound's first part vetoes like any word: hairspray is a cosmetic.
  EXPECT_FALSE(labels("bottle of hairspray").household_chemical) << why("bottle of hairspray");
  EXPECT_TRUE(labels("tin of wood filler").household_chemical) << why("tin of wood filler");
  EXPECT_TRUE(labels("squeaky rubber bone").soft) << why("squeaky rubber bone");
  EXPECT_TRUE(labels("bag of toffee popcorn").fragile) << why("bag of toffee popcorn");  // popcorn is no corn
  EXPECT_FALSE(labels("bag of potatoes").fragile);
}

// Feed is never food for people; an essential oil is no cooking oil; a cleaning word vetoes a
// medicine only in a form the two share; a material comes from the nearest hypernym's gloss when
// the sense's own names none; steel wool is steel.
TEST_F(Recognise, FeedOilsPlastersAndGlossesOfHypernyms) {
  EXPECT_FALSE(labels("bottle of lawn feed").edible) << why("bottle of lawn feed");
  EXPECT_FALSE(labels("sack of chicken feed").edible) << why("sack of chicken feed");
  const auto eucalyptus = labels("bottle of eucalyptus oil");
  EXPECT_FALSE(eucalyptus.edible) << why("bottle of eucalyptus oil");
  EXPECT_TRUE(eucalyptus.flammable);
  EXPECT_EQ(eucalyptus.outer_material, "glass");
  EXPECT_TRUE(labels("bottle of olive oil").edible);  // a cooking oil stays food
  EXPECT_TRUE(labels("pack of fabric plasters").medicine) << why("pack of fabric plasters");
  EXPECT_FALSE(labels("box of laundry capsules").medicine) << why("box of laundry capsules");
  EXPECT_EQ(labels("sewing needles").density_level, 5) << why("sewing needles");
  EXPECT_EQ(labels("box of steel wool pads").density_level, 5) << why("box of steel wool pads");
  EXPECT_EQ(labels("bottle of eau de parfum").outer_material, "glass") << why("bottle of eau de parfum");
  EXPECT_EQ(labels("bottle of pale ale").outer_material, "glass") << why("bottle of pale ale");  // a kind of beer
}

// A plant WordNet files only under one name is the food another of its names means; an example's
// fragility does not pass to a named sturdy material; wood stains burn; a medical word that
// starts a compound or qualifies salts makes a medicine; a bar of soap is no cleaning chemical;
// lamps, torches and fairy lights are plastic sources of light, and they break.
TEST_F(Recognise, SynonymFoodsSturdyMaterialsStainsSaltsSoapAndLights) {
  for (const char* name : {"bunch of pak choi", "bag of pak choi"}) {
    EXPECT_TRUE(labels(name).edible) << why(name);
    EXPECT_TRUE(labels(name).soft) << why(name);
  }
  for (const char* name : {"melamine dinner plate", "enamel dinner plate"}) EXPECT_FALSE(labels(name).fragile) << why(name);
  EXPECT_TRUE(labels("porcelain dinner plate").fragile);
  EXPECT_TRUE(labels("can of decking stain").flammable) << why("can of decking stain");
  EXPECT_TRUE(labels("can of decking stain").household_chemical);
  const auto spirit = labels("bottle of surgical spirit");
  EXPECT_TRUE(spirit.medicine) << why("bottle of surgical spirit");
  EXPECT_FALSE(spirit.household_chemical);
  EXPECT_TRUE(spirit.flammable);
  const auto salts = labels("sachets of rehydration salts");
  EXPECT_TRUE(salts.medicine) << why("sachets of rehydration salts");
  EXPECT_FALSE(salts.edible);
  EXPECT_FALSE(labels("bar of lavender soap").household_chemical) << why("bar of lavender soap");
  EXPECT_TRUE(labels("bottle of dish soap").household_chemical);
  for (const char* name : {"camping torch", "desk lamp", "string of fairy lights"}) {
    EXPECT_EQ(labels(name).outer_material, "plastic") << why(name);
    EXPECT_TRUE(labels(name).fragile) << why(name);
  }
  EXPECT_EQ(labels("box of fairy lights").inner_material, "plastic") << why("box of fairy lights");
  EXPECT_EQ(labels("box of light bulbs").inner_material, "glass") << why("box of light bulbs");
  EXPECT_TRUE(labels("box of cream horns").edible) << why("box of cream horns");  // the lexicon's pastry
}

// Plain object names: a synonym does not carry a cue word ("sieve, screen" is no screen), a clothes
// peg is no tent peg, everyday things have their usual materials where their kind says nothing,
// and an example lends its material only when it is close in words, not only in kind.
TEST_F(Recognise, PlainObjectNamesTheirUsualMaterialsAndNoSynonymCues) {
  for (const char* name : {"sieve", "cushion cover"}) EXPECT_FALSE(labels(name).fragile) << why(name);
  EXPECT_TRUE(labels("tv screen").fragile);
  EXPECT_FALSE(labels("clothes pegs").sharp) << why("clothes pegs");
  EXPECT_TRUE(labels("bag of tent pegs").sharp);
  EXPECT_EQ(labels("vacuum flask").density_level, 5) << why("vacuum flask");
  EXPECT_EQ(labels("thermos").density_level, 5) << why("thermos");  // by the entry WordNet read, not "thermo"
  const auto ashtray = labels("ashtray");
  EXPECT_EQ(ashtray.outer_material, "glass") << why("ashtray");
  EXPECT_TRUE(ashtray.fragile);
  EXPECT_EQ(labels("cricket bat").density_level, 1) << why("cricket bat");
  EXPECT_NE(labels("cushion cover").outer_material, "steel") << why("cushion cover");
  EXPECT_EQ(labels("circular saw").density_level, 2) << why("circular saw");  // a power tool keeps its kind's
  const auto jar = labels("empty jam jar");
  EXPECT_EQ(jar.outer_material, "glass") << why("empty jam jar");  // a jar's own, not a vessel's plastic
  EXPECT_TRUE(jar.fragile);
}

// A box or another cardboard pack takes a hand's pressure, whatever it holds; a plastic pack or a
// bag does not. A purpose word may start the compound WordNet reads: "washing soda" is a
// cleaning chemical, not a drink, and "toilet roll" is still no chemical.
TEST_F(Recognise, BoxesShieldSoftnessAndCompoundsCarryPurposes) {
  for (const char* name : {"box of scented candles", "box of elastic bandages", "box of iced doughnuts"}) {
    EXPECT_FALSE(labels(name).soft) << why(name);
  }
  for (const char* name : {"pack of tealight candles", "bag of bread rolls"}) EXPECT_TRUE(labels(name).soft) << why(name);
  const auto soda = labels("box of washing soda");
  EXPECT_TRUE(soda.household_chemical) << why("box of washing soda");
  EXPECT_FALSE(soda.edible);
  EXPECT_TRUE(labels("tub of bicarbonate of soda").edible);
  EXPECT_FALSE(labels("pack of toilet rolls").household_chemical) << why("pack of toilet rolls");
}

// A cue with other meanings counts only as a word of the name: a pad's synonym "tablet" makes no
// pill. Every alcoholic drink is bottled in glass; fertilisers, wood preservatives and camping
// gas are household chemicals; knitted and woollen things are loose fibre, density level 1; an
// "X of Y" name WordNet holds whole is read whole; food for animals and plants does not break.
TEST_F(Recognise, WrittenCuesLiqueursGardenChemicalsLooseFibreAndWholeOfNames) {
  EXPECT_FALSE(labels("pack of puppy training pads").medicine) << why("pack of puppy training pads");
  EXPECT_TRUE(labels("pack of sterile eye pads").medicine) << why("pack of sterile eye pads");  // a medical purpose
  for (const char* name : {"bottle of coffee liqueur", "bottle of almond liqueur"}) {
    EXPECT_EQ(labels(name).outer_material, "glass") << why(name);
    EXPECT_TRUE(labels(name).fragile);
  }
  EXPECT_EQ(labels("bottle of isopropyl alcohol").outer_material, "plastic");  // alcohol, but no drink
  for (const char* name : {"box of lawn fertiliser", "tin of creosote", "can of camping gas"}) {
    EXPECT_TRUE(labels(name).household_chemical) << why(name);
  }
  EXPECT_TRUE(labels("tin of creosote").flammable);
  EXPECT_EQ(labels("knitted scarf").density_level, 1) << why("knitted scarf");
  EXPECT_EQ(labels("ball of knitting wool").density_level, 1) << why("ball of knitting wool");
  // WordNet keeps some "X of Y" names whole.
  for (const char* name : {"bottle of milk of magnesia", "bottle of tincture of iodine"}) EXPECT_TRUE(labels(name).medicine) << why(name);
  EXPECT_NE(why("tub of cream of tartar").find("'cream of tartar' sense"), std::string::npos) << why("tub of cream of tartar");
  EXPECT_FALSE(labels("bag of plaster of paris").medicine) << why("bag of plaster of paris");  // no sticking plaster
  // Food for an animal or a plant is sturdy; baby food is people's, in breakable glass.
  for (const char* name : {"bag of guinea pig food", "bottle of rose food"}) EXPECT_FALSE(labels(name).fragile) << why(name);
  EXPECT_TRUE(labels("jar of baby food").fragile);
}

// Two things joined by "and" are both in the object; a word joined to a longer name is a shared
// modifier.
TEST_F(Recognise, ConjoinedThingsHaveBothThingsProperties) {
  const auto fixings = labels("box of wood screws and wall plugs");
  EXPECT_TRUE(fixings.sharp) << why("box of wood screws and wall plugs");
  EXPECT_EQ(fixings.density_level, 5);  // the heavier's
  EXPECT_NE(why("box of wood screws and wall plugs").find("'box of wall plugs'"), std::string::npos);
  const auto set = labels("bleach and bread");  // a careless name still gets both hazards
  EXPECT_TRUE(set.household_chemical);
  EXPECT_TRUE(set.edible);
  // Shared modifiers: one object.
  const auto crisps = labels("bag of salt and vinegar crisps");
  EXPECT_TRUE(crisps.edible);
  EXPECT_EQ(crisps.density_level, 1) << why("bag of salt and vinegar crisps");
  EXPECT_EQ(why("bag of salt and vinegar crisps").find("things, each property"), std::string::npos);
  EXPECT_TRUE(labels("box of cold and flu capsules").medicine);
  // Thousands of conjoined things are read as at most 8, in a loop: no deep recursion.
  std::string many = "box of";
  for (int i = 0; i < 5000; ++i) many += " steel screws and";
  many += " wall plugs";
  EXPECT_TRUE(labels(many).sharp);
  EXPECT_NE(why(many).find("8 things"), std::string::npos);
}

// Materials first: the named material decides fragility, the material with the mass the level.
TEST_F(Recognise, MaterialsDecideFragilityAndDensity) {
  EXPECT_EQ(labels("ceramic serving bowl").density_level, 4);
  EXPECT_TRUE(labels("ceramic serving bowl").fragile);
  EXPECT_FALSE(labels("ceramic serving bowl").edible);  // a dish of crockery, not of food
  const auto steel_bowl = labels("stainless steel mixing bowl");
  EXPECT_EQ(steel_bowl.density_level, 5);
  EXPECT_FALSE(steel_bowl.fragile);
  EXPECT_FALSE(labels("plastic tumbler").fragile);
  EXPECT_TRUE(labels("glass tumbler").fragile);
  EXPECT_EQ(labels("glass tumbler").density_level, 3);
  EXPECT_EQ(labels("cast-iron skillet").density_level, 5);
  EXPECT_EQ(labels("can of coconut milk").density_level, 2);  // the contents have the mass
  EXPECT_EQ(labels("inflated beach ball").density_level, 1);   // soft and mostly air
  EXPECT_FALSE(labels("tin of shortbread").fragile);          // a steel tin shields it
}

// The mesh settles what the name leaves open; a mass overrules only a guessed material.
TEST_F(Recognise, MeshAndMassAreEvidenceWhereTheNameIsOpen) {
  ShapeEvidence thin_cup;  // 2 mm walls around a cavity: 10% of the hull is plastic
  thin_cup.volume_cm3 = 20, thin_cup.area_cm2 = 200, thin_cup.hull_volume_cm3 = 200;
  EXPECT_DOUBLE_EQ(thin_cup.wall_thickness_mm(), 2.0);
  EXPECT_DOUBLE_EQ(thin_cup.solidity(), 0.1);
  ObjectDescription cup("plastic stacking cup", 9, 9, 10);
  EXPECT_FALSE(recognizer_.recognize(cup).properties.fragile);
  cup.shape = thin_cup;
  const Recognition measured = recognizer_.recognize(cup);
  EXPECT_TRUE(measured.properties.fragile);
  EXPECT_NE(measured.rationale.find("fragile yes (plastic walls of 2.0 mm)"), std::string::npos) << measured.rationale;
  // A thin shell is hollow even when the name reads as solid.
  ObjectDescription dinosaur("plastic toy dinosaur", 15, 6, 8);
  EXPECT_EQ(recognizer_.recognize(dinosaur).properties.inner_material, "plastic");
  dinosaur.shape = thin_cup;
  const Recognition shell = recognizer_.recognize(dinosaur);
  EXPECT_EQ(shell.properties.inner_material, "air");
  EXPECT_NE(shell.rationale.find("a hollow shell: walls 2.0 mm, 10% of its hull"), std::string::npos) << shell.rationale;
  // A solid block is no shell.
  ShapeEvidence block;
  block.volume_cm3 = 1000, block.area_cm2 = 600, block.hull_volume_cm3 = 1000;
  dinosaur.shape = block;
  EXPECT_EQ(recognizer_.recognize(dinosaur).properties.inner_material, "plastic");
  // An unknown name guesses plastic; 1 kg in 128 cm3 is steel's 7.8 g/cm3.
  ObjectDescription unknown("zorblax thingamajig", 8, 4, 4);
  block.volume_cm3 = 128, block.area_cm2 = 160, block.hull_volume_cm3 = 128;
  unknown.shape = block;
  unknown.mass_kg = 1.0;
  const Recognition weighed = recognizer_.recognize(unknown);
  EXPECT_EQ(weighed.properties.density_level, 5);
  EXPECT_NE(weighed.rationale.find("1 kg over 128 cm3 is 7.81 g/cm3"), std::string::npos) << weighed.rationale;
  // A named steel tool keeps the steel's level however light its handle makes it.
  ObjectDescription screwdriver("steel screwdriver", 20, 3, 3);
  block.volume_cm3 = 77;
  screwdriver.shape = block;
  screwdriver.mass_kg = 0.097;
  EXPECT_EQ(recognizer_.recognize(screwdriver).properties.density_level, 5);
}

TEST(MaterialsByMeaning, TableSynonymsThenWordNet) {
  EXPECT_EQ(resolve_material_by_meaning("steel").via, "table");
  EXPECT_EQ(resolve_material_by_meaning("aluminium").material->name, "steel");
  EXPECT_EQ(resolve_material_by_meaning("").material, nullptr);
  if (!WordNet::available()) GTEST_SKIP() << "WordNet database not installed";
  const auto titanium = resolve_material_by_meaning("titanium");
  ASSERT_NE(titanium.material, nullptr);
  EXPECT_EQ(titanium.material->name, "steel");
  EXPECT_EQ(titanium.via.rfind("hypernym ", 0), 0u) << titanium.via;
  ASSERT_NE(resolve_material_by_meaning("oak").material, nullptr);
  EXPECT_EQ(resolve_material_by_meaning("oak").material->name, "wood");
  EXPECT_EQ(resolve_material_by_meaning("zzqxv").material, nullptr);
}

// Property test: the case of letters, fillers and a trailing quantity never change an answer.
TEST_F(Recognise, CaseFillersAndQuantitiesDoNotMatter) {
  const auto table = CsvTable::read_file(std::string(OPAPACK_SOURCE_DIR) + "/data/recognition/eval_set.csv");
  Rng rng(17);
  for (const auto& row : table.rows()) {
    const std::string name = row.required("name");
    const auto want = labels(name);
    std::string shouted = name;
    for (char& c : shouted) {
      if (rng.uniform(0.0, 1.0) < 0.5) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    const std::vector<std::string> variants = {shouted, "a large new " + name, "new large " + name, name + " 500 ml"};
    for (const std::string& variant : variants) {
      EXPECT_EQ(labels(variant), want) << "'" << variant << "' against '" << name << "'";
    }
  }
}

TEST(Scoring, CountsConfusionsAndRanksTheWorst) {
  properties::Properties cup;
  cup.fragile = true, cup.density_level = 4, cup.outer_material = "porcelain", cup.inner_material = "air";
  properties::Properties knife;
  knife.sharp = true, knife.density_level = 5, knife.outer_material = "steel", knife.inner_material = "steel";
  const std::vector<LabelledExample> truth = {{"cup", cup}, {"knife", knife}};
  Recognition cup_guess, knife_guess;
  cup_guess.properties = cup;
  cup_guess.properties.outer_material = "ceramic";  // the same table entry as porcelain
  knife_guess.properties = knife;
  knife_guess.properties.sharp = false, knife_guess.properties.soft = true, knife_guess.properties.density_level = 2;
  const auto score = score_recognitions(truth, {cup_guess, knife_guess});
  EXPECT_EQ(score.objects, 2u);
  const auto& sharp = score.flags[1];  // kAllFlags order: soft, sharp, fragile, ...
  EXPECT_EQ(sharp.false_negative, 1u);
  EXPECT_EQ(sharp.true_negative, 1u);
  EXPECT_DOUBLE_EQ(sharp.accuracy(), 0.5);
  EXPECT_EQ(score.flags[0].false_positive, 1u);
  EXPECT_EQ(score.flags[2].true_positive, 1u);
  EXPECT_EQ(score.density[5][2], 1u);
  EXPECT_EQ(score.density[4][4], 1u);
  EXPECT_EQ(score.density_exact, 1u);
  EXPECT_EQ(score.density_within_one, 1u);
  EXPECT_EQ(score.outer_material_agree, 2u);
  EXPECT_EQ(score.all_correct, 1u);
  ASSERT_EQ(score.worst.size(), 1u);
  EXPECT_EQ(score.worst[0].name, "knife");
  EXPECT_DOUBLE_EQ(score.worst[0].wrong, 3.0);  // two booleans and a density off by three
  EXPECT_EQ(score.worst[0].fields.size(), 3u);
  const auto json = to_json(score);
  EXPECT_DOUBLE_EQ(json["flags"]["sharp"]["accuracy"].get<double>(), 0.5);
  EXPECT_EQ(json["density"]["confusion_rows_label_columns_predicted"][5][2].get<int>(), 1);
  EXPECT_THROW(score_recognitions(truth, {cup_guess}), std::invalid_argument);
}

// The evaluation sets (eval_set.csv, and fresh_set.csv labelled before the recogniser read it):
// large, split, labelled in every column, disjoint from each other, from what the recogniser
// keeps (examples) and from the built-in catalog's names.
TEST(LabelledSets, EvaluationSetsAreSplitAndHeldOut) {
  const std::string dir = std::string(OPAPACK_SOURCE_DIR) + "/data/recognition/";
  std::set<std::string> held_out;
  const std::vector<std::string> kept = {"examples.csv", "dev_set.csv"};
  for (const auto& file : kept) {
    const auto kept_table = CsvTable::read_file(dir + file);
    for (const auto& row : kept_table.rows()) held_out.insert(row.required("name"));
  }
  const catalog::Catalog builtin = catalog::builtin_catalog();
  for (const auto& o : builtin.objects()) held_out.insert(o.name);
  std::set<std::string> names;  // across both sets
  for (const auto& [file, size] : {std::pair<std::string, std::size_t>{"eval_set.csv", 300}, {"fresh_set.csv", 150}}) {
    SCOPED_TRACE(file);
    const auto table = CsvTable::read_file(dir + file);
    table.require_columns({"group", "split"});
    EXPECT_GE(table.rows().size(), size);
    std::map<std::string, std::map<std::string, int>> positives;  // split -> property -> count
    for (const auto& row : table.rows()) {
      const std::string name = row.required("name");
      const std::string split = row.required("split");
      EXPECT_TRUE(split == "dev" || split == "test") << row.where();
      EXPECT_TRUE(names.insert(name).second) << row.where() << ": duplicate";
      EXPECT_EQ(held_out.count(name), 0u) << row.where() << ": also an example, development or catalog name";
      const auto p = properties::from_csv_row(row, true);
      for (auto flag : properties::kAllFlags) positives[split][std::string(properties::flag_name(flag))] += p.get(flag) ? 1 : 0;
    }
    const std::vector<std::string> splits = {"dev", "test"};
    for (const auto& split : splits) {
      for (auto flag : properties::kAllFlags) EXPECT_GE(positives[split][std::string(properties::flag_name(flag))], 3) << split;
    }
  }
}

}  // namespace
}  // namespace opapack::recognition
