#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "opapack/core/csv.hpp"
#include "opapack/properties/properties.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"
#include "opapack/recognition/recognizer.hpp"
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
  EXPECT_NE(knife.rationale.find("hypernym: edge tool > cutter"), std::string::npos) << knife.rationale;
  EXPECT_NE(knife.rationale.find("outer steel"), std::string::npos);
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
