#include "opapack/recognition/recognizer.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "opapack/core/csv.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"
#include "opapack/recognition/wordnet.hpp"

namespace opapack::recognition {
namespace {

using properties::Flag;
using Words = std::vector<std::string>;

// Category cues: a word (a token of the name, or a WordNet hypernym of its head noun) that
// implies a property. The lists follow docs/properties.md.
const std::map<Flag, std::set<std::string>>& cues() {
  static const std::map<Flag, std::set<std::string>> table = {
      {Flag::kSharp, {"knife", "fork", "scissors", "shears", "razor", "blade", "saw", "hacksaw", "chisel", "awl", "screwdriver",
                      "drill", "bit", "hammer", "mallet", "nail", "screw", "pin", "needle", "tack", "skewer", "grater", "peeler",
                      "cutter", "compass", "pencil", "tweezers", "clipper", "clippers", "staple", "edge tool", "cutting implement"}},
      {Flag::kSoft, {"fruit", "vegetable", "produce", "edible fruit", "bread", "baked goods", "bun", "cake", "croissant", "bagel",
                     "muffin", "sponge", "towel", "cloth", "piece of cloth", "fabric", "textile", "glove", "plush", "teddy", "chip",
                     "crisp", "candle", "tealight", "tissue", "cotton", "lettuce", "pea", "ball", "duck", "grape", "banana",
                     "tomato", "orange", "avocado", "apple", "toilet paper", "toilet roll"}},
      {Flag::kFragile, {"egg", "bulb", "lamp", "chip", "crisp", "cracker", "biscuit", "cake", "croissant", "candle",
                        "tealight", "vial", "thermometer", "calculator", "charger", "electronics", "screen", "phone",
                        "crockery"}},
      {Flag::kMedicine, {"medicine", "drug", "pill", "tablet", "capsule", "vitamin", "ointment", "antiseptic", "drop", "bandage",
                         "plaster", "first", "thermometer", "paracetamol", "ibuprofen", "aspirin", "sanitiser", "sanitizer",
                         "lozenge", "antacid", "medicament", "medication", "cough syrup", "remedy", "antiseptic cream",
                         "aid kit", "first aid"}},
      {Flag::kEdible, {"food", "foodstuff", "nutriment", "beverage", "drink", "edible fruit", "vegetable", "produce", "bread",
                       "baked goods", "sweet", "candy", "chocolate", "gum", "cheese", "butter", "milk", "juice", "water", "wine",
                       "beer", "vodka", "whisky", "liquor", "coffee", "tea", "sauce", "jam", "honey", "cereal", "cracker",
                       "pasta", "spaghetti", "rice", "sugar", "salt", "spice", "soup", "bean", "tuna", "cola", "soda", "oil",
                       "egg", "chip", "cookie", "biscuit", "pea", "lettuce", "grape", "croissant", "cake", "peanut"}},
      {Flag::kHouseholdChemical, {"bleach", "detergent", "cleaner", "disinfectant", "dish soap", "washing powder", "paint",
                                  "varnish", "primer", "glue", "adhesive", "epoxy", "sealant", "solvent", "thinner", "acetone",
                                  "spirit", "lubricant", "insecticide", "insect spray", "pesticide", "drain cleaner", "softener",
                                  "laundry", "remover", "fuel", "cleansing agent", "fluid", "spray paint", "pod"}},
      {Flag::kIgnition, {"lighter", "match", "candle", "tealight", "cigarette", "firework", "blowtorch", "torch"}},
      {Flag::kFlammable, {"alcohol", "wine", "beer", "vodka", "whisky", "liquor", "aerosol", "hairspray", "deodorant", "perfume",
                          "aftershave", "acetone", "thinner", "fuel", "oil", "candle", "tealight", "match", "charcoal", "mouthwash",
                          "sanitiser", "sanitizer", "spray paint", "insect spray", "solvent", "spirit", "remover", "fluid",
                          "briquette"}},
  };
  return table;
}

// Words that cancel a cue: pet food is not edible; shampoo and toothpaste are no household
// chemicals; a bottle of drinking water is not flammable spirit.
const std::map<Flag, std::set<std::string>>& vetoes() {
  static const std::map<Flag, std::set<std::string>> table = {
      {Flag::kEdible, {"dog", "cat", "pet", "bird", "cleaner", "bleach", "detergent", "paint", "remover", "fluid", "sanitiser",
                       "sanitizer", "mouthwash", "toothpaste", "penetrating", "lamp", "motor", "rubber", "toy", "squeaky", "plush"}},
      {Flag::kHouseholdChemical, {"shampoo", "toothpaste", "conditioner", "lotion", "mouthwash", "hand", "body", "sanitiser",
                                  "perfume", "brush", "roller", "tray", "olive", "sunflower", "cooking", "dishwasher-safe"}},
      {Flag::kFlammable, {"water", "spray-free", "glass cleaner", "cleaner", "disinfectant", "olive-free"}},
      {Flag::kSoft, {"can", "tin", "jar", "bottle", "cake mix", "dried"}},
      {Flag::kSharp, {"case", "sharpener", "blunt"}},
  };
  return table;
}

// What an object made of `head` is usually made of.
const std::map<std::string, std::pair<std::string, std::string>>& head_materials() {
  static const std::map<std::string, std::pair<std::string, std::string>> table = {
      {"mug", {"ceramic", "air"}},      {"cup", {"ceramic", "air"}},       {"plate", {"ceramic", "ceramic"}},
      {"bowl", {"ceramic", "air"}},     {"teapot", {"ceramic", "air"}},    {"glass", {"glass", "air"}},
      {"tumbler", {"glass", "air"}},    {"bulb", {"glass", "air"}},        {"vase", {"glass", "air"}},
      {"knife", {"steel", "steel"}},    {"fork", {"steel", "steel"}},      {"spoon", {"steel", "steel"}},
      {"hammer", {"steel", "wood"}},    {"wrench", {"steel", "steel"}},    {"pliers", {"steel", "steel"}},
      {"saw", {"steel", "wood"}},       {"chisel", {"steel", "wood"}},     {"screwdriver", {"steel", "plastic"}},
      {"scissors", {"steel", "plastic"}}, {"razor", {"plastic", "steel"}}, {"compass", {"steel", "steel"}},
      {"stapler", {"steel", "steel"}},  {"pan", {"steel", "air"}},         {"saucepan", {"steel", "air"}},
      {"skillet", {"steel", "air"}},    {"pot", {"steel", "air"}},         {"grater", {"steel", "air"}},
      {"peeler", {"steel", "plastic"}}, {"battery", {"steel", "steel"}},   {"drill", {"plastic", "steel"}},
      {"board", {"wood", "wood"}},      {"pencil", {"wood", "wood"}},      {"candle", {"wax", "wax"}},
      {"tealight", {"wax", "wax"}},     {"sponge", {"synthetic", "air"}},  {"towel", {"synthetic", "air"}},
      {"glove", {"synthetic", "air"}},  {"ball", {"synthetic", "air"}},    {"bear", {"synthetic", "air"}},
      {"duck", {"synthetic", "air"}},   {"notebook", {"paper", "paper"}},  {"binder", {"cardboard", "paper"}},
      {"envelope", {"paper", "paper"}}, {"bread", {"bread", "bread"}},     {"loaf", {"bread", "bread"}},
      {"croissant", {"bread", "bread"}}, {"cake", {"bread", "bread"}},     {"bagel", {"bread", "bread"}},
      {"marker", {"plastic", "plastic"}}, {"pen", {"plastic", "plastic"}}, {"toothbrush", {"plastic", "plastic"}},
      {"lighter", {"plastic", "plastic"}}, {"calculator", {"plastic", "plastic"}}, {"charger", {"plastic", "steel"}},
      {"thermometer", {"plastic", "plastic"}}, {"brush", {"plastic", "synthetic"}}, {"mallet", {"synthetic", "wood"}},
      {"car", {"steel", "plastic"}},    {"puzzle", {"cardboard", "paper"}}, {"toilet", {"paper", "air"}},
      {"tissue", {"cardboard", "paper"}}, {"kit", {"plastic", "synthetic"}}, {"container", {"plastic", "air"}},
      {"tape", {"plastic", "paper"}},   {"measure", {"plastic", "steel"}},  {"gum", {"paper", "biscuit"}},
  };
  return table;
}

// The material a container word implies for the outside.
const std::map<std::string, std::string>& container_materials() {
  static const std::map<std::string, std::string> table = {
      {"can", "steel"},   {"tin", "steel"},        {"bottle", "plastic"}, {"jar", "glass"},    {"carton", "paper"},
      {"box", "cardboard"}, {"bag", "plastic"},    {"tube", "plastic"},   {"jug", "plastic"},  {"tub", "plastic"},
      {"pack", "plastic"}, {"packet", "plastic"},  {"cup", "plastic"},    {"pot", "plastic"},  {"punnet", "plastic"},
      {"roll", "paper"},  {"set", "plastic"},      {"kit", "plastic"},    {"case", "plastic"}, {"sachet", "plastic"},
      {"bar", "paper"},   {"block", "paper"},      {"ream", "paper"},     {"pad", "paper"},    {"spray", "plastic"}};
  return table;
}

// The material of contents: what fills a container.
std::string contents_material(const Words& words) {
  static const std::set<std::string> liquid = {"water", "oil", "juice", "milk", "wine", "beer", "soda", "cola", "vodka", "whisky",
                                               "bleach", "detergent", "shampoo", "sauce", "syrup", "soup", "paint", "glue",
                                               "cleaner", "disinfectant", "soap", "lotion", "cream", "remover", "thinner",
                                               "solvent", "spirit", "alcohol", "sanitiser", "vinegar", "ketchup", "mustard",
                                               "honey", "jam", "fluid", "tea", "mouthwash", "perfume", "spray", "polish",
                                               "varnish", "butter", "yogurt", "bean", "tuna", "tomato", "fish", "food", "pea"};
  static const std::set<std::string> dry = {"cereal", "cracker", "chip", "coffee", "cookie", "biscuit", "crisp", "flake",
                                            "muesli", "granola", "wafer"};
  static const std::set<std::string> papery = {"rice", "pasta", "spaghetti", "penne", "sugar", "salt", "flour", "paper", "tissue",
                                               "tea", "gum", "mint"};
  static const std::set<std::string> metal = {"screw", "nail", "bolt", "washer", "pin", "clip", "staple", "battery", "foil", "bit"};
  static const std::set<std::string> woody = {"match", "pencil", "skewer", "charcoal", "lighter"};
  for (auto it = words.rbegin(); it != words.rend(); ++it) {
    const std::string w = singular(*it);
    if (metal.count(w)) return "steel";
    if (woody.count(w)) return "wood";
    if (dry.count(w)) return "biscuit";
    if (papery.count(w)) return "paper";
    if (liquid.count(w)) return "water";
    if (w == "egg") return "water";
    if (w == "tablet" || w == "pill" || w == "capsule" || w == "vitamin" || w == "lozenge") return "plastic";
    if (w == "bandage" || w == "plaster") return "synthetic";
    if (w == "strawberry" || w == "blueberry" || w == "grape" || w == "fruit") return "fruits";
  }
  return "";
}

// Hypernyms of the physical senses of a noun (artifacts, food, substances, plant parts).
Words physical_hypernyms(const std::string& noun) {
  Words out;
  if (noun.empty() || !WordNet::available()) return out;
  static const std::set<std::string> physical = {"artifact", "food", "substance", "matter", "plant part", "natural object", "object"};
  static const std::set<std::string> other = {"person", "abstraction", "organism", "event", "act", "psychological feature"};
  int used = 0;
  for (const auto& sense : WordNet::instance().senses(noun)) {
    bool is_physical = false, is_other = false;
    for (const auto& h : sense.hypernyms) {
      is_physical = is_physical || physical.count(h) != 0;
      is_other = is_other || other.count(h) != 0;
    }
    if (!is_physical || is_other) continue;
    out.insert(out.end(), sense.hypernyms.begin(), sense.hypernyms.end());
    if (++used == 1) break;
  }
  return out;
}

bool any_in(const Words& words, const std::set<std::string>& set) {
  return std::any_of(words.begin(), words.end(), [&set](const std::string& w) { return set.count(w) != 0 || set.count(singular(w)) != 0; });
}

// Every lower-case phrase of one or two words of the name, singular, for the cue lists.
Words phrases(const ParsedName& parsed) {
  Words out;
  for (std::size_t i = 0; i < parsed.tokens.size(); ++i) {
    out.push_back(singular(parsed.tokens[i]));
    if (i + 1 < parsed.tokens.size()) out.push_back(parsed.tokens[i] + " " + singular(parsed.tokens[i + 1]));
  }
  return out;
}

double similarity(const Words& a_words, const Words& a_hyp, const Words& b_words, const Words& b_hyp) {
  auto overlap = [](const Words& a, const Words& b) {
    if (a.empty() || b.empty()) return 0.0;
    std::set<std::string> sa(a.begin(), a.end()), sb(b.begin(), b.end());
    std::size_t common = 0;
    for (const auto& w : sa) common += sb.count(w);
    return static_cast<double>(common) / static_cast<double>(sa.size() + sb.size() - common);
  };
  return 0.7 * overlap(a_words, b_words) + 0.3 * overlap(a_hyp, b_hyp);
}

}  // namespace

std::vector<LabelledExample> load_examples(const std::filesystem::path& csv) {
  const CsvTable table = CsvTable::read_file(csv.string());
  std::vector<std::string> required = {"name", "outer_material", "inner_material"};
  for (const auto& c : properties::csv_columns()) required.push_back(c);
  table.require_columns(required);
  std::vector<LabelledExample> out;
  for (const auto& row : table.rows()) out.push_back({row.required("name"), properties::from_csv_row(row, true)});
  return out;
}

std::filesystem::path default_examples() {
  if (const char* dir = std::getenv("OPAPACK_DATA_DIR"); dir != nullptr && *dir != '\0') {
    return std::filesystem::path(dir) / "recognition" / "examples.csv";
  }
  return std::filesystem::path(OPAPACK_SOURCE_DATA_DIR) / "recognition" / "examples.csv";
}

OfflineRecognizer::OfflineRecognizer(std::vector<LabelledExample> examples, OfflineOptions options) : options_(options) {
  for (auto& e : examples) {
    const ParsedName parsed = parse_name(e.name);
    Example ex{std::move(e), phrases(parsed), physical_hypernyms(parsed.head)};
    examples_.push_back(std::move(ex));
  }
}

Recognition OfflineRecognizer::recognize(const ObjectDescription& object) const {
  const ParsedName parsed = parse_name(object.name);
  const Words words = phrases(parsed);
  // Category cues come from what the object is (its head noun, the phrase ending in it, its
  // WordNet hypernyms, and words on its container), not from modifiers: a bread knife is no bread.
  Words concepts;
  if (!parsed.head.empty()) {
    concepts.push_back(parsed.head);
    if (parsed.subject.size() >= 2) concepts.push_back(parsed.subject[parsed.subject.size() - 2] + " " + parsed.head);
  }
  for (const auto& t : parsed.tokens) {
    if (t == "aerosol") concepts.push_back(t);
  }
  const Words hypernyms = physical_hypernyms(parsed.head);
  concepts.insert(concepts.end(), hypernyms.begin(), hypernyms.end());
  Recognition out;
  std::string why;

  // Nearest labelled example.
  const Example* nearest = nullptr;
  double best = 0;
  if (options_.retrieval) {
    for (const auto& e : examples_) {
      const double s = similarity(words, hypernyms, e.words, e.hypernyms);
      if (s > best) best = s, nearest = &e;
    }
  }

  // 1. Materials.
  auto& p = out.properties;
  std::string outer, inner, outer_why;
  if (!parsed.materials.empty()) {
    outer = parsed.materials.front(), outer_why = "word";
  } else if (parsed.container == "bottle" && any_in(parsed.subject, {"wine", "vodka", "whisky", "beer", "sauce", "syrup", "vinegar", "perfume", "gin", "rum", "liquor", "champagne"})) {
    outer = "glass", outer_why = "bottles of " + parsed.head + " are glass";
  } else if (!parsed.container.empty() && container_materials().count(parsed.container)) {
    outer = container_materials().at(parsed.container), outer_why = "container " + parsed.container;
  } else if (head_materials().count(parsed.head)) {
    outer = head_materials().at(parsed.head).first, outer_why = "usual for " + parsed.head;
  } else if (any_in(concepts, {"edible fruit", "vegetable", "produce", "fruit"})) {
    outer = "fruits", outer_why = "produce";
  } else if (nearest != nullptr && best >= 0.2) {
    outer = nearest->labels.properties.outer_material, outer_why = "like '" + nearest->labels.name + "'";
  } else {
    outer = "plastic", outer_why = "default";
  }
  if (!parsed.container.empty()) {
    inner = contents_material(parsed.subject);
  } else if (head_materials().count(parsed.head)) {
    const auto& usual = head_materials().at(parsed.head);
    // A solid object made of the named material is that material through ("melamine plate").
    inner = usual.second == usual.first ? outer : usual.second;
  }
  if (inner.empty()) inner = outer == "fruits" || outer == "bread" ? outer : (nearest != nullptr && best >= 0.3 ? nearest->labels.properties.inner_material : outer);
  p.outer_material = outer;
  p.inner_material = inner;
  if (hypernyms.size() >= 2) why += "hypernym: " + hypernyms[0] + " > " + hypernyms[1] + "; ";
  why += "outer " + outer + " (" + outer_why + "), inner " + inner;

  // 2. Fragility and density from the materials.
  const auto* om = properties::resolve_material(outer).material;
  const auto* im = properties::resolve_material(inner).material;
  if (options_.materials_first && om != nullptr && im != nullptr) {
    const bool soft_wrapper = om->density_level <= 2 && !om->fragile && outer != "steel";
    p.fragile = om->fragile || (im->fragile && soft_wrapper);
    const bool contents_dominate = !parsed.container.empty() && inner != "air";
    const int level = (contents_dominate ? im : om)->density_level;
    p.density_level = inner == "air" ? std::min(level, 2) : level;
    why += "; " + outer + (p.fragile ? " -> fragile" : "") + ", level " + std::to_string(p.density_level);
  } else {
    p.density_level = nearest != nullptr ? nearest->labels.properties.density_level : 2;
  }

  // 3. The other properties from cues, nearest example as the fallback.
  int cued = 0;
  for (auto flag : properties::kAllFlags) {
    const auto cue = cues().find(flag);
    const auto veto = vetoes().find(flag);
    bool value = cue != cues().end() && any_in(concepts, cue->second);
    if (value && veto != vetoes().end() && any_in(words, veto->second)) value = false;
    if (flag == Flag::kFragile) value = value || p.fragile;
    if (value) {
      ++cued;
      why += "; " + std::string(properties::flag_name(flag));
    }
    p.set(flag, value);
  }
  // Medicine is never food, even when sweet ("cough syrup").
  if (p.medicine) p.edible = false;
  // An air-filled soft object is light.
  if (p.soft && inner == "air" && p.density_level > 1) p.density_level = 1;
  if (cued == 0 && nearest != nullptr && best >= 0.5) {
    // No cue at all but a close example: take its labels.
    for (auto flag : properties::kAllFlags) {
      if (nearest->labels.properties.get(flag) && !p.get(flag)) p.set(flag, true);
    }
    why += "; like '" + nearest->labels.name + "'";
  }
  // Few cues, no WordNet sense and no close example: an answer, marked low-confidence (< 0.5).
  out.confidence = std::min(1.0, 0.2 + 0.15 * cued + 0.4 * best + (hypernyms.empty() ? 0.0 : 0.15));
  if (out.confidence < 0.5) why += "; low confidence: unknown words";
  out.rationale = why;
  return out;
}

}  // namespace opapack::recognition
