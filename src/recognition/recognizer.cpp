#include "opapack/recognition/recognizer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <set>

#include "opapack/core/csv.hpp"
#include "opapack/core/paths.hpp"
#include "opapack/core/text.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"
#include "opapack/recognition/wordnet.hpp"

namespace opapack::recognition {
namespace {

// Words WordNet 3.0 (2006) lacks, each with the WordNet noun it means ("earbud" -> "earphone",
// "halloumi" -> "cheese"): data/recognition/lexicon.csv, read once.
const std::map<std::string, std::string>& lexicon() {
  static const std::map<std::string, std::string> table = [] {
    std::map<std::string, std::string> words;
    const auto path = data_dir() / "recognition" / "lexicon.csv";
    if (!std::filesystem::exists(path)) return words;
    const CsvTable csv = CsvTable::read_file(path.string());
    csv.require_columns({"word", "means"});
    for (const auto& row : csv.rows()) words.emplace(ascii_lower(row.required("word")), ascii_lower(row.required("means")));
    return words;
  }();
  return table;
}

// A noun's WordNet senses, or those of what the lexicon says it means.
std::vector<NounSense> senses_of(const std::string& noun) {
  auto senses = WordNet::instance().senses(noun);
  if (!senses.empty()) return senses;
  const auto& words = lexicon();
  auto it = words.find(noun);
  if (it == words.end()) it = words.find(singular(noun));
  return it == words.end() ? senses : WordNet::instance().senses(it->second);
}

using properties::Flag;
using Words = std::vector<std::string>;

// Category cues: a word or phrase (the head noun, the WordNet entry of the head concept, its
// synonyms or one of its hypernyms) that implies a property. The lists follow docs/properties.md;
// hypernyms such as "edge tool", "beverage" or "cleansing agent" carry them to names the lists
// never saw.
const std::map<Flag, std::set<std::string>>& cues() {
  static const std::map<Flag, std::set<std::string>> table = {
      {Flag::kSharp, {"knife", "fork", "scissors", "shears", "razor", "blade", "saw", "hacksaw", "chisel", "awl", "bradawl",
                      "screwdriver", "drill", "bit", "hammer", "mallet", "nail", "screw", "pin", "needle", "tack", "skewer",
                      "grater", "peeler", "cutter", "compass", "pencil", "tweezers", "clipper", "clippers", "staple", "edge tool",
                      "cutting implement", "secateurs", "pruning shears", "corkscrew", "can opener", "syringe", "tent peg",
                      "toothpick", "slicer", "mandoline", "multi-tool", "plane", "letter opener", "pitchfork", "garden fork",
                      "spike", "knitting needle", "dart"}},
      {Flag::kSoft, {"fruit", "vegetable", "produce", "edible fruit", "bread", "baked goods", "bun", "cake", "pastry",
                     "croissant", "bagel", "muffin", "sponge", "towel", "cloth", "piece of cloth", "fabric", "textile",
                     "glove", "plush", "teddy", "chip", "crisp", "candle", "tealight", "tissue", "cotton", "lettuce", "pea",
                     "ball", "duck", "grape", "banana", "tomato", "orange", "avocado", "apple", "toilet paper", "toilet roll",
                     "garment", "clothing", "hosiery", "headdress", "neckwear", "cushion", "pillow", "bedclothes", "balloon",
                     "marshmallow", "diaper", "nappy", "sanitary napkin", "cotton wool", "sleeping bag", "hot-water bottle",
                     "hot water bottle", "mat", "yoga mat", "wool", "yarn", "bandage", "soft toy", "stuffed toy", "scarf",
                     "sock", "hat", "cap", "dough", "mushroom", "onion", "pretzel", "popcorn", "linen", "soft goods"}},
      {Flag::kFragile, {"egg", "light bulb", "lamp", "chip", "crisp", "cracker", "biscuit", "cake", "croissant", "candle",
                        "tealight", "vial", "thermometer", "calculator", "charger", "electronics", "screen", "phone",
                        "crockery", "glassware", "electronic device", "electronic equipment", "computer", "camera",
                        "timepiece", "clock", "watch", "smartwatch", "headphone", "earphone", "loudspeaker", "speaker",
                        "controller", "remote control", "balloon", "pastry", "cookie", "macaroon", "macaron", "noodle",
                        "pasta", "figurine", "mirror", "ampoule", "meter", "monitor", "reader", "power bank", "crayon",
                        "chalk", "ornament", "bauble", "wafer", "meringue", "lantern", "source of illumination"}},
      {Flag::kMedicine, {"medicine", "drug", "pill", "tablet", "capsule", "caplet", "vitamin", "ointment", "antiseptic", "drop",
                         "bandage", "plaster", "first", "thermometer", "paracetamol", "ibuprofen", "aspirin", "sanitiser",
                         "sanitizer", "lozenge", "antacid", "medicament", "medication", "cough syrup", "remedy",
                         "antiseptic cream", "aid kit", "first aid", "dietary supplement", "supplement", "antibiotic",
                         "syringe", "inhaler", "gauze", "swab", "dressing", "medical instrument", "insulin", "test kit",
                         "multivitamin", "antihistamine", "painkiller", "analgesic", "sachet", "suspension"}},
      {Flag::kEdible, {"food", "foodstuff", "nutriment", "beverage", "drink", "edible fruit", "vegetable", "produce", "bread",
                       "baked goods", "sweet", "candy", "chocolate", "gum", "cheese", "butter", "milk", "juice", "water", "wine",
                       "beer", "vodka", "whisky", "liquor", "coffee", "tea", "sauce", "jam", "honey", "cereal", "cracker",
                       "pasta", "spaghetti", "rice", "sugar", "salt", "spice", "soup", "bean", "tuna", "cola", "soda", "oil",
                       "egg", "chip", "cookie", "biscuit", "pea", "lettuce", "grape", "croissant", "cake", "peanut", "fruit",
                       "dessert", "snack food", "meat", "seafood", "condiment", "dairy product", "alcohol", "lager",
                       "cider", "smoothie", "lemonade", "squash", "crisp", "popcorn", "pretzel", "granola", "muesli", "noodle",
                       "flour", "yeast", "extract", "lollipop", "toffee", "gummy", "marshmallow", "nougat", "macaron",
                       "kombucha", "tofu", "hummus", "pesto", "couscous", "caper", "olive", "mushroom", "scone", "crumpet",
                       "pie", "wrap", "tortilla", "doughnut", "cupcake", "ham", "sausage", "bacon", "chicken", "salmon",
                       "margarine", "yogurt", "ice cream", "formula", "puree", "sweetcorn", "corn", "fig", "kiwi",
                       "cherry", "berry", "raspberry", "apricot", "date", "nut", "seed", "bar", "cube", "stock"}},
      {Flag::kHouseholdChemical, {"bleach", "detergent", "cleaner", "disinfectant", "dish soap", "washing powder", "paint",
                                  "varnish", "primer", "glue", "adhesive", "epoxy", "sealant", "solvent", "thinner", "acetone",
                                  "spirit", "lubricant", "insecticide", "insect spray", "pesticide", "herbicide", "drain cleaner",
                                  "softener", "laundry", "remover", "fuel", "cleansing agent", "lighter fluid", "brake fluid",
                                  "hydraulic fluid", "cleaning fluid", "spray paint", "pod",
                                  "turpentine", "petrol", "gasoline", "diesel", "kerosene", "paraffin", "antifreeze",
                                  "ammonia", "weedkiller", "killer", "unblocker", "resin", "paste", "polish", "wax polish",
                                  "butane", "lighter fluid", "lighter gas", "methylated spirit", "white spirit", "wipe",
                                  "isopropyl alcohol", "rubbing alcohol", "pellet", "stain", "fertilizer", "fertiliser",
                                  "plant food", "creosote", "wood preservative", "gas"}},
      {Flag::kIgnition, {"lighter", "match", "candle", "tealight", "cigarette", "cigar", "firework", "blowtorch", "sparkler",
                         "firelighter", "fire starter", "stove", "pyrotechnic"}},
      {Flag::kFlammable, {"alcohol", "wine", "beer", "vodka", "whisky", "liquor", "aerosol", "hairspray", "deodorant", "perfume",
                          "aftershave", "acetone", "thinner", "fuel", "oil", "candle", "tealight", "match", "charcoal",
                          "mouthwash", "sanitiser", "sanitizer", "spray paint", "insect spray", "solvent", "spirit", "remover",
                          "lighter fluid", "briquette", "lager", "cider", "brandy", "gin", "rum", "tequila", "sake", "port",
                          "champagne", "prosecco", "absinthe", "liqueur", "turpentine", "petrol", "gasoline", "diesel",
                          "kerosene", "paraffin", "cigarette", "cigar", "tobacco", "incense", "firelighter", "sparkler",
                          "varnish", "nail polish", "nail varnish", "lacquer", "eau de toilette", "toilet water", "cologne",
                          "essential oil", "extract", "butane", "lighter gas", "diffuser", "isopropyl alcohol",
                          "rubbing alcohol", "methylated spirit", "white spirit", "kindling", "tinder", "firewood", "stain",
                          "creosote", "wood preservative"}},
  };
  return table;
}

// Cue words with other meanings higher up WordNet's trees (glue is a "gum", a cracker a kind of
// "bread", a lighter a "fuel"): they count only as the object's own name, never as a hypernym.
const std::set<std::string>& name_only_cues() {
  static const std::set<std::string> words = {"gum", "port", "date", "bar", "cube", "stock", "formula", "seed", "nut", "water",
                                              "oil", "spirit", "extract", "wrap", "squash", "match", "chip", "bit", "pin", "plane",
                                              "cap", "hat", "mat", "pod", "paste", "stain", "wipe", "pellet", "killer", "fuel",
                                              "bread", "cake", "drop", "tablet", "sachet", "suspension", "cream", "fluid", "wool",
                                              "meter", "monitor", "reader", "watch", "speaker", "controller", "pie", "corn", "gas", "plaster", "screen"};
  return words;
}

// Words that cancel a cue wherever they appear in the name: pet food is not edible; shampoo and
// toothpaste are no household chemicals; water is no flammable spirit.
const std::map<Flag, std::set<std::string>>& vetoes() {
  static const std::map<Flag, std::set<std::string>> table = {
      {Flag::kEdible, {"dog", "cat", "pet", "bird", "rabbit", "goldfish", "hamster", "kitten", "puppy", "cleaner", "bleach", "detergent", "paint",
                       "remover", "fluid", "sanitiser", "sanitizer", "mouthwash", "toothpaste", "penetrating", "lamp", "motor",
                       "engine", "rubber", "toy", "squeaky", "plush", "micellar", "essential", "tomato seed", "seeds",
                       "lubricant", "massage", "baby oil", "candle", "polish", "wax", "soap", "shampoo", "wipes", "brake",
                       "antifreeze", "compost", "pellets", "slug", "killer", "perfume", "fragrance", "hair", "beard", "bath", "washing"}},
      {Flag::kHouseholdChemical, {"shampoo", "toothpaste", "conditioner", "lotion", "mouthwash", "hand", "body", "sanitiser",
                                  "perfume", "brush", "roller", "tray", "olive", "sunflower", "cooking", "dishwasher-safe",
                                  "nail polish", "nail varnish", "hair", "baby", "face", "lip", "micellar", "essential", "sesame", "vegetable", "fish",
                                  "rabbit", "hydrocortisone", "antifungal", "gel", "makeup", "make-up", "facial", "cosmetic", "bar"}},
      {Flag::kFlammable, {"water", "spray-free", "glass cleaner", "cleaner", "disinfectant", "olive-free", "engine", "motor",
                          "fish", "ammonia", "antifreeze", "washing-up", "ink", "baby", "massage"}},
      {Flag::kSoft, {"can", "tin", "jar", "bottle", "cake mix", "dried", "boxed", "tube", "carton", "golf", "cricket", "bowling",
                     "snooker", "billiard", "bouncy", "seed", "seeds", "candlestick", "snuffer", "holder", "baking",
                     "ice", "dog", "cat"}},
      {Flag::kSharp, {"case", "sharpener", "blunt", "holder"}},
      {Flag::kMedicine, {"dishwasher", "computer", "stock", "seeds", "lip", "meat", "oven", "kitchen", "cooking", "fridge",
                         "freezer", "room", "porridge", "soup", "sugar", "coffee"}},
      {Flag::kIgnition, {"holder", "snuffer", "candlestick"}},
  };
  return table;
}

// Modifiers that give an object's purpose whatever its head noun: "antifungal cream" is a
// medicine, "oven cleaning paste" a household chemical, "wireless mouse" a small electronic.
const std::set<std::string>& medical_modifiers() {
  static const std::set<std::string> words = {"antifungal", "antihistamine", "antiseptic", "antibacterial", "antibiotic",
                                              "hydrocortisone", "nasal", "eye", "throat", "cough", "medicated", "sterile",
                                              "surgical", "rehydration", "insulin", "glucose", "blood", "pregnancy", "lateral",
                                              "vapour", "vapor", "asthma", "paracetamol", "ibuprofen", "hay", "allergy",
                                              "iron", "glucosamine", "nicotine", "muscle", "joint", "multivitamin", "vitamin", "infant", "hypodermic", "first",
                                              "medical", "cold", "flu", "pain", "fish", "zinc", "calcium"};
  return words;
}
const std::set<std::string>& cleaning_modifiers() {
  static const std::set<std::string> words = {"cleaning", "cleaner", "washing", "washing-up", "laundry", "dishwasher", "toilet",
                                              "oven", "drain", "carpet", "car", "fabric", "furniture", "stain", "limescale",
                                              "mould", "mold", "floor", "bathroom", "window", "weed", "slug", "wasp", "fly", "ant",
                                              "insect", "engine", "motor", "brake", "wallpaper", "epoxy", "biological",
                                              "disinfectant", "household", "pvc", "wood", "shoe", "metal", "silver", "scouring"};
  return words;
}
const std::set<std::string>& electronic_modifiers() {
  static const std::set<std::string> words = {"electric", "electronic", "digital", "wireless", "bluetooth", "smart", "usb",
                                              "battery", "led", "cordless", "portable", "tv", "games", "e-book"};
  return words;
}

// What an object made of `head` is usually made of.
const std::map<std::string, std::pair<std::string, std::string>>& head_materials() {
  static const std::map<std::string, std::pair<std::string, std::string>> table = {
      {"mug", {"ceramic", "air"}},      {"cup", {"ceramic", "air"}},       {"plate", {"ceramic", "ceramic"}},
      {"bowl", {"ceramic", "air"}},     {"teapot", {"ceramic", "air"}},    {"glass", {"glass", "air"}},
      {"tumbler", {"glass", "air"}},    {"bulb", {"glass", "air"}},        {"vase", {"glass", "air"}},
      {"knife", {"steel", "steel"}},    {"fork", {"steel", "steel"}},      {"spoon", {"steel", "steel"}},
      {"hammer", {"steel", "wood"}},    {"wrench", {"steel", "steel"}},    {"pliers", {"steel", "steel"}},
      {"chisel", {"steel", "wood"}},     {"screwdriver", {"steel", "plastic"}},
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
      {"mirror", {"glass", "glass"}},
      // Everyday things whose kind says nothing of their material (a flask is a "bottle", a sieve a
      // "filter", an ashtray a "receptacle").
      {"flask", {"steel", "air"}},      {"thermos", {"steel", "air"}},     {"colander", {"steel", "air"}},
      {"sieve", {"steel", "air"}},      {"strainer", {"steel", "air"}},    {"whisk", {"steel", "steel"}},
      {"ladle", {"steel", "steel"}},    {"tongs", {"steel", "steel"}},     {"funnel", {"plastic", "air"}},
      {"corkscrew", {"steel", "steel"}}, {"nutcracker", {"steel", "steel"}}, {"ramekin", {"ceramic", "air"}},
      {"saucer", {"ceramic", "ceramic"}}, {"decanter", {"glass", "air"}},  {"carafe", {"glass", "air"}},
      {"goblet", {"glass", "air"}},     {"ashtray", {"glass", "glass"}},   {"chopstick", {"wood", "wood"}},
      {"skewer", {"steel", "steel"}},   {"spanner", {"steel", "steel"}},   {"crowbar", {"steel", "steel"}},
      {"padlock", {"steel", "steel"}},  {"key", {"steel", "steel"}},       {"ruler", {"plastic", "plastic"}},
      {"sharpener", {"plastic", "steel"}}, {"comb", {"plastic", "plastic"}}, {"hairbrush", {"plastic", "plastic"}},
      {"tweezers", {"steel", "steel"}}, {"clippers", {"steel", "steel"}},  {"dumbbell", {"steel", "steel"}},
      {"kettlebell", {"steel", "steel"}}, {"frisbee", {"plastic", "plastic"}}, {"bat", {"wood", "wood"}},
      {"skateboard", {"wood", "wood"}}, {"helmet", {"plastic", "air"}},    {"bucket", {"plastic", "air"}},
      {"jar", {"glass", "air"}},        {"candlestick", {"steel", "steel"}}, {"spatula", {"plastic", "plastic"}},
  };
  return table;
}

// Containers that hold fresh produce ("bulb of garlic", "punnet of figs").
const std::set<std::string>& fresh_containers() {
  static const std::set<std::string> words = {"punnet", "basket", "bunch", "sack", "head", "bulb", "crate", "net"};
  return words;
}

// The material a container word implies for the outside.
const std::map<std::string, std::string>& container_materials() {
  static const std::map<std::string, std::string> table = {
      {"can", "steel"},   {"tin", "steel"},        {"bottle", "plastic"}, {"jar", "glass"},    {"carton", "paper"},
      {"box", "cardboard"}, {"bag", "plastic"},    {"tube", "plastic"},   {"jug", "plastic"},  {"tub", "plastic"},
      {"pack", "plastic"}, {"packet", "plastic"},  {"cup", "plastic"},    {"pot", "plastic"},  {"punnet", "plastic"},
      {"roll", "paper"},  {"set", "plastic"},      {"kit", "plastic"},    {"case", "plastic"}, {"sachet", "plastic"},
      {"bar", "paper"},   {"block", "paper"},      {"ream", "paper"},     {"pad", "paper"},    {"spray", "plastic"},
      {"jerrycan", "plastic"}, {"sleeve", "plastic"}, {"basket", "wood"},  {"bucket", "plastic"}, {"sack", "synthetic"},
      {"tray", "plastic"}, {"pouch", "plastic"},    {"canister", "steel"}, {"vial", "glass"},   {"crate", "plastic"},
      {"multipack", "plastic"}};
  return table;
}

// The material of contents: what fills a container.
std::string contents_material(const Words& words) {
  static const std::set<std::string> liquid = {"water", "oil", "juice", "milk", "wine", "beer", "soda", "cola", "vodka", "whisky",
                                               "bleach", "detergent", "shampoo", "sauce", "syrup", "soup", "paint", "glue",
                                               "cleaner", "disinfectant", "soap", "lotion", "cream", "remover", "thinner",
                                               "solvent", "spirit", "alcohol", "sanitiser", "vinegar", "ketchup", "mustard",
                                               "honey", "jam", "fluid", "tea", "mouthwash", "perfume", "spray", "polish",
                                               "varnish", "butter", "yogurt", "bean", "tuna", "tomato", "fish", "food", "pea",
                                               "petrol", "diesel", "fuel", "oil", "turpentine", "ammonia", "antifreeze",
                                               "liquid", "shampoo", "conditioner", "gel", "wash", "extract", "puree", "cream",
                                               "milk", "squash", "smoothie", "lemonade", "cider", "lager", "gin", "rum",
                                               "brandy", "tequila", "sake", "port", "champagne", "prosecco", "absinthe",
                                               "kombucha", "ale", "drink", "suspension", "gas", "foam", "paraffin", "ink",
                                               "pesto", "mayonnaise", "olive", "caper", "herring", "hummus", "margarine",
                                               "chickpea", "milk", "ham", "sausage", "bacon", "chicken", "salmon", "breast"};
  static const std::set<std::string> dry = {"cereal", "cracker", "chip", "coffee", "cookie", "biscuit", "crisp", "flake",
                                            "muesli", "granola", "wafer", "pretzel", "popcorn", "oat", "noodle", "food",
                                            "shortbread", "macaron", "cake"};
  static const std::set<std::string> papery = {"rice", "pasta", "spaghetti", "penne", "sugar", "salt", "flour", "paper", "tissue",
                                               "tea", "gum", "mint", "powder", "seed", "pellet", "granule", "yeast"};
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

// What a WordNet sense is about, from its hypernym chain. Objects that get packed are food,
// drugs, artifacts and substances far more often than structures, plants or ideas.
enum class Domain { kFood, kDrug, kArtifact, kSubstance, kPlantPart, kOther };

// Whether one of a sense's hypernyms is one of `kinds`.
bool is_kind_of(const NounSense& sense, std::initializer_list<const char*> kinds) {
  return std::any_of(sense.hypernyms.begin(), sense.hypernyms.end(), [&kinds](const std::string& h) {
    return std::any_of(kinds.begin(), kinds.end(), [&h](const char* k) { return h == k; });
  });
}

Domain domain_of(const NounSense& sense) {
  const auto has = [&sense](std::initializer_list<const char*> kinds) { return is_kind_of(sense, kinds); };
  // Boats and cars ("cutter", "runabout") are not packed into boxes.
  if (has({"person", "organism", "abstraction", "event", "act", "psychological feature", "group", "location", "structure",
           "vehicle"})) {
    return Domain::kOther;
  }
  if (has({"food", "nutriment", "foodstuff", "beverage", "edible fruit", "vegetable", "baked goods"})) return Domain::kFood;
  if (has({"drug", "medicine", "dietary supplement"})) return Domain::kDrug;
  if (has({"artifact"})) return Domain::kArtifact;
  if (has({"substance", "matter", "material"})) return Domain::kSubstance;
  if (has({"plant part", "natural object"})) return Domain::kPlantPart;
  return Domain::kOther;
}

// Whether any of a word's senses is a food ("lasagne", "chocolate").
bool has_food_sense(const std::vector<NounSense>& senses) {
  return std::any_of(senses.begin(), senses.end(), [](const NounSense& s) { return domain_of(s) == Domain::kFood; });
}

const char* domain_name(Domain d) {
  switch (d) {
    case Domain::kFood: return "food";
    case Domain::kDrug: return "drug";
    case Domain::kArtifact: return "artifact";
    case Domain::kSubstance: return "substance";
    case Domain::kPlantPart: return "plant part";
    case Domain::kOther: break;
  }
  return "other";
}

// Lower-case words of a gloss, singular, for reading it against the name's modifiers.
Words gloss_words(const std::string& gloss) {
  Words out;
  std::string word;
  for (const char c : gloss + " ") {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!word.empty()) {
      out.push_back(singular(word));
      word.clear();
    }
  }
  return out;
}

// Whether a word's commonest sense is an ailment: a symptom or an illness.
bool names_an_ailment(const std::string& word) {
  if (word.size() < 3 || !WordNet::available()) return false;
  const auto senses = senses_of(word);
  if (senses.empty()) return false;
  return is_kind_of(senses.front(),
                    {"symptom", "disease", "illness", "ill health", "pathological state", "injury", "ailment", "disorder"});
}

// The first material a gloss names ("a cylinder (usually of wood)", "a wire or plastic clip"):
// what WordNet says the thing is made of.
std::optional<std::string> gloss_material(const std::string& gloss) {
  for (const auto& w : gloss_words(gloss)) {
    if (w == "wire") return "steel";
    if (auto m = material_word(w)) return m;
  }
  return std::nullopt;
}

// What WordNet says the object is: the phrase read and its chosen sense.
struct Concept {
  std::string phrase;      ///< the WordNet entry read, or the head noun when WordNet lacks it
  Words chain;             ///< the chosen sense's synonyms, then its hypernyms nearest first
  std::string gloss;
  std::string parent_gloss;  ///< the nearest hypernym's gloss
  Domain domain = Domain::kOther;
  int sense = 0, senses = 0;  ///< the chosen sense (1-based) and how many the phrase has
  std::size_t hypernym_count = 0;  ///< the last entries of `chain` that are hypernyms
  std::string compound_left;       ///< "crisp" of "crispbread", read as "bread"
  bool food_form = false;          ///< the head is a portion or form of the food read ("cheddar slices")
};

// Whether the sense's own words (its synonyms, not its hypernyms) include one of `words`: the
// lexicon's "parfum" is WordNet's "perfume".
bool names_one_of(const Concept& c, const std::set<std::string>& words) {
  const std::size_t own = c.chain.size() - c.hypernym_count;
  return std::any_of(c.chain.begin(), c.chain.begin() + static_cast<std::ptrdiff_t>(own),
                     [&words](const std::string& w) { return words.count(w) != 0; });
}

// The material the sense's gloss names, else its nearest hypernym's: a "sewing needle" is "a
// needle used in sewing", and a needle "a sharp pointed implement (usually steel)".
std::optional<std::string> glossed_material(const Concept& c) {
  if (auto m = gloss_material(c.gloss)) return m;
  return gloss_material(c.parent_gloss);
}

// The most plausible of a phrase's senses, into `c`. Senses are ranked by their tag counts and
// order, weighted by what a packed object usually is, by the name's context (the contents of a
// container are usually substances or food; a material word points to an artifact) and by
// modifiers that the sense's gloss or hypernyms repeat ("metal hole punch" -> the tool, not the
// drink).
void choose_sense(Concept& c, const std::vector<NounSense>& senses, const ParsedName& parsed, const Words& modifiers) {
  // A food word before the head favours the senses about food ("salad servers" serve food; they
  // are no computers).
  const bool food_modifier = std::any_of(modifiers.begin(), modifiers.end(), [](const std::string& m) {
    const auto of_modifier = senses_of(m);
    return !of_modifier.empty() && domain_of(of_modifier.front()) == Domain::kFood;
  });
  const bool powered = std::any_of(modifiers.begin(), modifiers.end(),
                                   [](const std::string& m) { return electronic_modifiers().count(m) != 0; });
  double best = -1;
  for (std::size_t i = 0; i < senses.size(); ++i) {
    const NounSense& sense = senses[i];
    const Domain d = domain_of(sense);
    double prior = d == Domain::kFood || d == Domain::kDrug ? 3.0 : d == Domain::kArtifact ? 2.0 : d == Domain::kSubstance ? 1.5
                 : d == Domain::kPlantPart ? 0.5 : 0.05;
    if (!parsed.container.empty()) prior *= d == Domain::kSubstance ? 2.0 : d == Domain::kArtifact ? 0.7 : 1.3;
    if (!parsed.materials.empty()) prior *= d == Domain::kArtifact ? 2.0 : 0.5;
    // What is electric or wireless is a device ("electric hand mixer" -> the machine, not the drink).
    if (powered && d != Domain::kArtifact) prior *= 0.2;
    // "cherries" are fruit, not cherry wood: a plural counts things.
    if (parsed.plural_head && d == Domain::kSubstance) prior *= 0.3;
    // A head noun the lexicon knows as an object made of something ("lighter": plastic).
    if (head_materials().count(parsed.head) && d == Domain::kArtifact) prior *= 2.5;
    const Words gloss = gloss_words(sense.gloss);
    if (food_modifier && (d == Domain::kFood || std::find(gloss.begin(), gloss.end(), "food") != gloss.end())) prior *= 3.0;
    for (const auto& m : modifiers) {
      const std::string word = singular(m);
      const bool in_gloss = std::find(gloss.begin(), gloss.end(), word) != gloss.end();
      const bool in_chain = std::find(sense.hypernyms.begin(), sense.hypernyms.end(), word) != sense.hypernyms.end();
      if (word.size() > 2 && (in_gloss || in_chain)) prior *= 3.0;
    }
    const double score = prior * (sense.tag_count + 1.0) * std::pow(0.75, static_cast<double>(i));
    if (score > best) {
      best = score;
      c.sense = static_cast<int>(i) + 1;
      c.domain = d;
      c.gloss = sense.gloss;
      c.parent_gloss = sense.parent_gloss;
      c.chain = sense.synonyms;
      // A compound hypernym is also a kind of its last word: a "power saw" is a saw, a
      // "cruciferous vegetable" a vegetable.
      c.hypernym_count = 0;
      for (const auto& h : sense.hypernyms) {
        if (std::find(c.chain.begin(), c.chain.end(), h) == c.chain.end()) c.chain.push_back(h), ++c.hypernym_count;
        const auto space = h.rfind(' ');
        const std::string last = space == std::string::npos ? std::string() : h.substr(space + 1);
        if (!last.empty() && std::find(c.chain.begin(), c.chain.end(), last) == c.chain.end()) c.chain.push_back(last), ++c.hypernym_count;
      }
    }
  }
  c.senses = static_cast<int>(senses.size());
}

// The food senses of the other words of a plant's synsets, or none.
std::vector<NounSense> food_named_by_a_synonym(const std::vector<NounSense>& senses) {
  for (const auto& sense : senses) {
    if (!is_kind_of(sense, {"plant"})) continue;
    for (const auto& synonym : sense.synonyms) {
      auto foods = WordNet::instance().senses(synonym);
      std::erase_if(foods, [](const NounSense& s) { return domain_of(s) != Domain::kFood; });
      if (!foods.empty()) return foods;
    }
  }
  return {};
}

// The object's head concept: the longest phrase ending in the head noun that WordNet knows
// ("alarm clock", "tea towel"), and its most plausible sense.
Concept head_concept(const ParsedName& parsed) {
  Concept c;
  c.phrase = parsed.head;
  if (parsed.head.empty() || !WordNet::available()) return c;
  const WordNet& wordnet = WordNet::instance();
  std::vector<NounSense> senses;
  Words modifiers;
  const std::size_t n = parsed.subject.size();
  // A compound that starts with a material word names a thing of its own ("steel wool", "paper
  // towel", "rubber band"); the parser keeps material words out of the subject, so try it first.
  if (n >= 1) {
    const auto head_at = std::find(parsed.tokens.rbegin(), parsed.tokens.rend(), parsed.subject.back());
    if (head_at != parsed.tokens.rend() && std::next(head_at) != parsed.tokens.rend() && material_word(*std::next(head_at))) {
      const std::string phrase = *std::next(head_at) + " " + parsed.head;
      senses = senses_of(phrase);
      if (!senses.empty()) {
        c.phrase = phrase;
        modifiers.assign(parsed.subject.begin(), parsed.subject.end() - 1);
      }
    }
  }
  const auto head_token = std::find(parsed.tokens.rbegin(), parsed.tokens.rend(), n >= 1 ? parsed.subject.back() : std::string());
  const bool of_before_head = head_token != parsed.tokens.rend() && std::next(head_token) != parsed.tokens.rend() && *std::next(head_token) == "of";
  for (std::size_t len = std::min<std::size_t>(3, n); len >= 1 && senses.empty(); --len) {
    std::string phrase;
    for (std::size_t i = n - len; i < n; ++i) phrase += (phrase.empty() ? "" : " ") + (i + 1 == n ? parsed.head : parsed.subject[i]);
    senses = senses_of(phrase);
    // WordNet hyphenates or closes some compounds: "hot-water bottle", "toothbrush".
    for (std::size_t gap = phrase.find(' '); senses.empty() && gap != std::string::npos; gap = phrase.find(' ', gap + 1)) {
      for (const char* join : {"-", ""}) {
        std::string variant = phrase.substr(0, gap) + join + phrase.substr(gap + 1);
        if (senses = senses_of(variant); !senses.empty()) {
          phrase = std::move(variant);
          break;
        }
      }
    }
    // WordNet keeps some "X of Y" names whole ("milk of magnesia", "cream of tartar"), which the
    // parser reads as Y qualified by X.
    if (senses.empty() && len == 2 && of_before_head) {
      const std::string whole = phrase.substr(0, phrase.rfind(' ')) + " of " + parsed.head;
      if (auto of_senses = senses_of(whole); !of_senses.empty()) senses = std::move(of_senses), phrase = whole;
    }
    if (senses.empty() && len == 1 && parsed.plural_head) {
      // Plural-only entries ("secateurs", "pliers").
      phrase = parsed.subject.back();
      senses = senses_of(phrase);
    }
    if (senses.empty() && len == 1 && phrase.find('-') != std::string::npos) {
      // "multi-tool", "e-reader": the part after the last dash.
      phrase = phrase.substr(phrase.rfind('-') + 1);
      senses = senses_of(phrase);
    }
    // A compound that names no packable thing, only living things or ideas ("ground almond": a
    // sedge; "chicken breast": a deformity), gives way to its head.
    const auto no_object = [](const NounSense& sense) {
      return is_kind_of(sense, {"organism", "abstraction", "psychological feature", "event", "act"});
    };
    // WordNet files some produce only as the plant under one of its names and keeps the food for
    // another ("pak choi" is the plant; its synonym "bok choy" is also the vegetable): the food wins.
    if (!senses.empty() && std::all_of(senses.begin(), senses.end(), no_object)) {
      if (auto food = food_named_by_a_synonym(senses); !food.empty()) senses = std::move(food);
    }
    if (len >= 2 && std::all_of(senses.begin(), senses.end(), no_object)) senses.clear();
    if (!senses.empty()) {
      c.phrase = phrase;
      modifiers.assign(parsed.subject.begin(), parsed.subject.begin() + static_cast<std::ptrdiff_t>(n - len));
    }
  }
  if (senses.empty() && n >= 1) {
    // A closed compound WordNet lacks ("superglue", "dishcloth") is a kind of its last part, when
    // both parts are nouns.
    const std::string& word = parsed.head;
    for (std::size_t cut = 3; cut + 4 <= word.size() && senses.empty(); ++cut) {
      const std::string right = word.substr(cut);
      if (wordnet.base_form(word.substr(0, cut)).empty()) continue;
      senses = senses_of(right);
      if (!senses.empty()) {
        c.phrase = right, c.compound_left = word.substr(0, cut);
        modifiers.assign(parsed.subject.begin(), parsed.subject.end() - 1);
        modifiers.push_back(c.compound_left);
      }
    }
    // A head noun WordNet does not know at all, after a food word, is a food product ("liquorice
    // allsorts"). Not after another word ("hand sanitiser" is no hand), and not an agent noun
    // ("milk frother" is no milk).
    const bool agent_noun = word.ends_with("er") || word.ends_with("or");
    for (std::size_t i = n - 1; i-- > 0 && senses.empty() && !agent_noun;) {
      auto before = senses_of(parsed.subject[i]);
      if (!has_food_sense(before)) continue;
      senses = std::move(before);
      c.phrase = singular(parsed.subject[i]);
      modifiers.assign(parsed.subject.begin(), parsed.subject.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  choose_sense(c, senses, parsed, modifiers);
  // A portion or shape of a food is that food ("cheddar slices", "lasagne sheets", "fish
  // fingers"): the modifier says what it is when the head alone names no food.
  static const std::set<std::string> food_forms = {"slice", "sheet", "bar", "stick", "strip", "cube", "wedge", "chunk", "piece",
                                                   "finger", "ball", "round", "portion", "fillet", "rasher", "block", "square",
                                                   "bite", "nugget", "paste", "powder", "salt", "spread", "puree", "seasoning",
                                                   "granule", "flake", "crumb", "mix", "straw", "sachet", "pod", "capsule"};
  // Of a drink, only its servings: "coffee pods" are coffee, "cocktail sticks" are sticks.
  static const std::set<std::string> drink_forms = {"sachet", "pod", "capsule"};
  // So is a head that WordNet reads as no thing at all ("pork scratchings": a noise).
  const bool no_thing = c.domain == Domain::kOther && c.sense != 0;
  if (c.domain != Domain::kFood && (food_forms.count(parsed.head) || no_thing) && c.phrase == parsed.head) {
    for (std::size_t i = modifiers.size(); i-- > 0;) {
      const auto of_modifier = senses_of(modifiers[i]);
      if (!has_food_sense(of_modifier)) continue;
      Concept food;
      food.phrase = singular(modifiers[i]);
      choose_sense(food, of_modifier, parsed, Words(modifiers.begin(), modifiers.begin() + static_cast<std::ptrdiff_t>(i)));
      const bool drink = std::find(food.chain.begin(), food.chain.end(), "beverage") != food.chain.end();
      if (food.domain == Domain::kFood && (!drink || drink_forms.count(parsed.head))) c = std::move(food), c.food_form = true;
      break;
    }
  }
  return c;
}

// Hypernyms of a noun's most plausible sense, for comparing with the labelled examples.
Words concept_hypernyms(const ParsedName& parsed) {
  Words out = head_concept(parsed).chain;
  if (!out.empty()) out.erase(out.begin());
  return out;
}

bool any_in(const Words& words, const std::set<std::string>& set) {
  return std::any_of(words.begin(), words.end(), [&set](const std::string& w) { return set.count(w) != 0 || set.count(singular(w)) != 0; });
}

// Every lower-case phrase of one or two words of the name, singular, for the cue lists.
// Fillers and quantities are left out: "a large pair of X" and "X 500 ml" read as X.
Words phrases(const ParsedName& parsed) {
  Words kept;
  for (const auto& t : parsed.tokens) {
    if (!filler_or_quantity(t)) kept.push_back(t);
  }
  Words out;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    out.push_back(singular(kept[i]));
    if (i + 1 < kept.size()) out.push_back(kept[i] + " " + singular(kept[i + 1]));
  }
  return out;
}

// Materials of a kind of thing, by the hypernyms of its concept (nearest first wins): tools and
// cookware are steel, glassware glass, crockery ceramic, garments synthetic over air, ...
const std::vector<std::tuple<std::string, std::string, std::string>>& concept_materials() {
  static const std::vector<std::tuple<std::string, std::string, std::string>> table = {
      {"edible fruit", "fruits", "fruits"}, {"vegetable", "fruits", "fruits"},   {"bread", "bread", "bread"},
      {"cake", "bread", "bread"},           {"pastry", "bread", "bread"},        {"baked goods", "bread", "bread"},
      {"cookie", "biscuit", "biscuit"},     {"cracker", "biscuit", "biscuit"},   {"snack food", "biscuit", "biscuit"},
      {"cereal", "biscuit", "biscuit"},     {"pasta", "biscuit", "biscuit"},     {"beverage", "water", "water"},
      {"sauce", "water", "water"},          {"condiment", "water", "water"},     {"dairy product", "water", "water"},
      {"meat", "water", "water"},           {"seafood", "water", "water"},       {"candy", "plastic", "plastic"},
      {"foodstuff", "water", "water"},      {"food", "water", "water"},          {"drug", "plastic", "plastic"},
      {"glassware", "glass", "air"},        {"crockery", "ceramic", "air"},      {"cutlery", "steel", "steel"},
      {"edge tool", "steel", "steel"},      {"hand tool", "steel", "steel"},     {"cooking utensil", "steel", "air"},
      {"fastener", "steel", "steel"},       {"hardware", "steel", "steel"},      {"lock", "steel", "steel"},
      {"weight", "steel", "steel"},         {"electronic device", "plastic", "plastic"},
      {"electronic equipment", "plastic", "plastic"}, {"electrical device", "plastic", "plastic"}, {"timepiece", "plastic", "plastic"},
      {"hosiery", "synthetic", "air"},      {"footwear", "synthetic", "air"},      {"headdress", "synthetic", "air"},   {"cushion", "synthetic", "air"},
      {"bedclothes", "synthetic", "air"},   {"garment", "synthetic", "synthetic"}, {"clothing", "synthetic", "synthetic"},
      {"fabric", "synthetic", "synthetic"}, {"piece of cloth", "synthetic", "synthetic"}, {"ball", "synthetic", "air"},
      {"soft toy", "synthetic", "air"}, {"toy", "plastic", "plastic"},        {"plaything", "plastic", "plastic"}, {"book", "paper", "paper"},
      {"publication", "paper", "paper"},    {"paper", "paper", "paper"},         {"candle", "wax", "wax"},
      {"tobacco", "paper", "paper"},        {"brush", "plastic", "synthetic"},   {"power tool", "plastic", "steel"}, {"tool", "steel", "steel"},
      {"glass", "glass", "air"},            {"stove", "steel", "air"},           {"lantern", "plastic", "air"},
      {"electric lamp", "glass", "air"},    {"source of illumination", "plastic", "plastic"},
      {"vessel", "plastic", "air"},         {"container", "plastic", "air"},     {"receptacle", "plastic", "air"},
  };
  return table;
}

// A material's density level and fragility: the table's, through resolve_material, or stone's
// (level 3 like glass, but not fragile), which the table lacks.
struct MaterialTraits {
  bool known = false;
  int level = 2;
  bool fragile = false;
};
MaterialTraits traits_of(const std::string& material) {
  if (material == "stone") return {true, 3, false};
  if (const auto* m = resolve_material_by_meaning(material).material) return {true, m->density_level, m->fragile};
  return {};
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

properties::MaterialMatch resolve_material_by_meaning(const std::string& name) {
  if (auto match = properties::resolve_material(name); match.material != nullptr) return match;
  if (name.empty() || !WordNet::available()) return {};
  // "titanium" -> metallic element > metal -> steel; "oak" -> wood; "linen" -> fabric -> synthetic.
  const std::string key = ascii_lower(name);
  for (const auto& sense : WordNet::instance().senses(key)) {
    for (const auto& h : sense.hypernyms) {
      if (h == "entity" || h == "physical entity" || h == "matter" || h == "substance" || h == "material") break;
      if (auto match = properties::resolve_material(h); match.material != nullptr) return {match.material, "hypernym " + h};
    }
  }
  return {};
}

std::vector<LabelledExample> load_examples(const std::filesystem::path& csv) {
  const CsvTable table = CsvTable::read_file(csv.string());
  std::vector<std::string> required = {"name", "outer_material", "inner_material"};
  for (const auto& c : properties::csv_columns()) required.push_back(c);
  table.require_columns(required);
  std::vector<LabelledExample> out;
  for (const auto& row : table.rows()) out.push_back({row.required("name"), properties::from_csv_row(row, true)});
  return out;
}

void load_lexicon() { lexicon(); }

std::filesystem::path default_examples() {
  return data_dir() / "recognition" / "examples.csv";
}

OfflineRecognizer::OfflineRecognizer(std::vector<LabelledExample> examples, OfflineOptions options) : options_(options) {
  load_lexicon();  // here, where a malformed file may throw, not in recognize()
  for (auto& e : examples) {
    const ParsedName parsed = parse_name(e.name);
    Example ex{std::move(e), phrases(parsed), concept_hypernyms(parsed)};
    examples_.push_back(std::move(ex));
  }
}

namespace {

// What the name says, shared by the recogniser's stages.
struct Reading {
  ParsedName parsed;
  Words words;        ///< every one- and two-word phrase of the name, for vetoes and retrieval
  Concept concept_of;
  Words hypernyms;    ///< of the head concept's chosen sense
  /// The object's own names (head, the phrase ending in it, the WordNet entry and its synonyms)
  /// first, then its kinds (hypernyms): the words category cues are matched on. Modifiers are
  /// left out: a bread knife is no bread.
  Words concepts;
  std::size_t own_names = 0;
  std::size_t written_names = 0;  ///< the first concepts, the ones the name itself says (no synonyms)
  Words modifiers;    ///< every word before the head noun, material words included
  bool is_food = false, is_beverage = false;
  /// A word WordNet does not know ("Duplo building brick"): a product line, which need not be
  /// made of what the dictionary's thing is.
  bool names_a_brand = false;
  bool product_form = false;  ///< a product named with its form ("glue stick"): the form's gloss says nothing of it
  /// The head noun says what the object looks like, not what it is made of or for ("garlic
  /// paste", "cheddar slices", "ginger beer"): it gives no edible, chemical, medicine or fire cue.
  bool head_shape_only = false;
  std::string kind_outer, kind_inner, kind;  ///< the nearest hypernym with a usual material
};

// Whether the head concept is a compound that starts with a material word ("steel wool").
bool material_compound_of(const Reading& r) {
  const std::string& phrase = r.concept_of.phrase;
  const auto space = phrase.find(' ');
  return phrase != r.parsed.head && space != std::string::npos && material_word(phrase.substr(0, space)).has_value();
}

Reading read_name(const std::string& name) {
  Reading r;
  r.parsed = parse_name(name);
  if (WordNet::available()) {
    r.names_a_brand = std::any_of(r.parsed.subject.begin(), r.parsed.subject.end(), [](const std::string& w) {
      return w.size() >= 3 && std::all_of(w.begin(), w.end(), [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) != 0; }) &&
             !WordNet::instance().knows(w) && lexicon().count(singular(w)) == 0;
    });
  }
  // A pair of things is the things ("pair of headphones"), not a container.
  if (r.parsed.container == "pair") {
    r.parsed.container.clear();
    auto& tokens = r.parsed.tokens;
    if (const auto pair = std::find(tokens.begin(), tokens.end(), "pair"); pair != tokens.end()) tokens.erase(pair);
  }
  // An aerosol is a can of what it sprays ("aerosol body spray").
  if (r.parsed.container.empty() && any_in(r.parsed.tokens, {"aerosol"}) && r.parsed.head != "aerosol") r.parsed.container = "can";
  const ParsedName& parsed = r.parsed;
  r.words = phrases(parsed);
  r.concept_of = head_concept(parsed);
  // The first part of a closed compound is a word of the name for vetoes ("hairspray": hair).
  if (!r.concept_of.compound_left.empty()) r.words.push_back(r.concept_of.compound_left);
  // A compound with a material word ("steel wool") is a thing of its own: its head alone ("wool")
  // would name something else.
  // So is an artifact compound whose kinds do not include its head ("rolling pin": a kitchen
  // utensil, not a pin; "spirit level": an indicator). A food keeps its head's nature: an
  // "easter egg" is candy, and hollow like an egg.
  const Words& chain = r.concept_of.chain;
  const std::string& phrase = r.concept_of.phrase;
  const bool compound_of_head = phrase.size() > parsed.head.size() && phrase.ends_with(" " + parsed.head);
  const auto shares_a_near_kind = [&] {
    // A "power drill" is a power tool, and a drill is a tool: the head names the same kind of thing.
    const auto kinds = chain.end() - static_cast<std::ptrdiff_t>(r.concept_of.hypernym_count);
    const auto near_end = kinds + std::min<std::ptrdiff_t>(2, chain.end() - kinds);
    for (const auto& sense : senses_of(parsed.head)) {
      for (auto k = kinds; k != near_end; ++k) {
        if (std::find(sense.hypernyms.begin(), sense.hypernyms.end(), *k) != sense.hypernyms.end()) return true;
      }
    }
    return false;
  };
  const bool head_is_a_kind = !compound_of_head || std::find(chain.begin(), chain.end(), parsed.head) != chain.end() ||
                              (r.concept_of.domain == Domain::kArtifact && shares_a_near_kind());
  // Nor is a drink its head's kind: "ginger beer" is a soft drink, no beer.
  const bool drink = std::find(chain.begin(), chain.end(), "beverage") != chain.end();
  r.head_shape_only = r.concept_of.food_form || (!head_is_a_kind && drink);
  if (!parsed.head.empty() && !material_compound_of(r) && (head_is_a_kind || r.concept_of.domain != Domain::kArtifact)) {
    r.concepts.push_back(parsed.head);
    if (parsed.subject.size() >= 2) r.concepts.push_back(parsed.subject[parsed.subject.size() - 2] + " " + parsed.head);
  }
  if (r.concept_of.phrase != parsed.head) r.concepts.push_back(r.concept_of.phrase);
  for (const auto& t : parsed.tokens) {
    if (t == "aerosol") r.concepts.push_back(t);
  }
  // A product named with its form ("hand sanitiser gel", "glue stick", "bleach spray") is the
  // product: the word before the form counts as the object's own name when it is a product cue.
  static const std::set<std::string> forms = {"gel", "spray", "liquid", "powder", "cream", "wipe", "tablet", "drop", "foam",
                                              "paste", "stick", "pod", "capsule", "granule", "pen", "roll-on", "refill"};
  if (forms.count(parsed.head) != 0 && parsed.subject.size() >= 2) {
    const std::string product = singular(parsed.subject[parsed.subject.size() - 2]);
    for (const Flag flag : {Flag::kHouseholdChemical, Flag::kMedicine, Flag::kFlammable}) {
      if (cues().at(flag).count(product) != 0) {
        r.concepts.push_back(product);
        r.product_form = true;
        break;
      }
    }
  }
  // A toy of any kind is a toy: "soft toy rabbit" is no meat.
  if (any_in(parsed.tokens, {"toy", "plush", "stuffed", "cuddly", "teddy"})) {
    // A soft toy first: it is fibre around air, not a plastic toy.
    if (any_in(parsed.tokens, {"soft", "plush", "stuffed", "cuddly", "teddy"})) r.concepts.push_back("soft toy");
    r.concepts.push_back("toy");
    r.own_names = r.written_names = r.concepts.size();
  } else {
    r.written_names = r.concepts.size();
    r.concepts.insert(r.concepts.end(), r.concept_of.chain.begin(), r.concept_of.chain.end());
    r.own_names = r.concepts.size() - std::min(r.concept_of.chain.size(), r.concept_of.hypernym_count);
    r.hypernyms.assign(r.concept_of.chain.end() - static_cast<std::ptrdiff_t>(r.concept_of.hypernym_count), r.concept_of.chain.end());
  }
  for (const auto& t : parsed.tokens) {
    if (singular(t) == parsed.head) break;
    r.modifiers.push_back(t);
  }
  // A thing made of a confection is candy ("chocolate buttons", "sugar mice"), unless it is
  // something that holds or handles food ("chocolate box", "sugar tongs").
  static const std::set<std::string> confections = {"chocolate", "candy", "sugar", "marzipan", "jelly", "gummy", "fudge",
                                                    "toffee", "caramel", "liquorice", "licorice", "gingerbread", "fondant"};
  static const std::set<std::string> handles_food = {"container", "vessel", "utensil", "implement", "tool", "instrument",
                                                     "appliance", "tableware", "crockery", "machine", "equipment"};
  const bool food_concept = r.concept_of.domain == Domain::kFood || r.concept_of.domain == Domain::kDrug;
  if (!food_concept && r.concept_of.sense != 0 && any_in(r.modifiers, confections) && !any_in(r.concepts, handles_food)) {
    r.concepts.insert(r.concepts.begin() + static_cast<std::ptrdiff_t>(r.own_names), "candy");
    r.is_food = true;
  }
  for (const auto& word : r.concepts) {
    for (const auto& [kind, outer_of, inner_of] : concept_materials()) {
      if (word == kind) {
        r.kind_outer = outer_of, r.kind_inner = inner_of, r.kind = kind;
        break;
      }
    }
    if (!r.kind.empty()) break;
  }
  r.is_food = r.is_food || r.concept_of.domain == Domain::kFood || any_in(r.concepts, {"food", "foodstuff", "beverage", "edible fruit", "vegetable"});
  r.is_beverage = any_in(r.concepts, {"beverage", "sauce", "condiment", "soup"});
  return r;
}

std::string describe_concept(const Reading& r) {
  if (r.concept_of.sense == 0) return "'" + r.parsed.head + "' unknown to WordNet";
  const std::string& phrase = r.concept_of.phrase;
  const auto meant = lexicon().find(phrase);
  const bool from_lexicon = meant != lexicon().end() && WordNet::instance().senses(phrase).empty();
  std::string out = "'" + phrase + "'" + (from_lexicon ? " (lexicon: " + meant->second + ")" : "") + " sense " +
                    std::to_string(r.concept_of.sense) + "/" +
                    std::to_string(r.concept_of.senses) + " (" + domain_name(r.concept_of.domain);
  for (std::size_t i = 0; i < std::min<std::size_t>(2, r.hypernyms.size()); ++i) out += (i == 0 ? ": " : " > ") + r.hypernyms[i];
  return out + ")";
}

struct Materials {
  std::string outer, inner, outer_why;
  bool named_outside = false;  ///< a material word names the outside
  bool glossed = false;        ///< WordNet's gloss named the material (a solid of it)
  bool guessed = false;        ///< the name left a material open (a default, an example's, an unknown filling)
};

// How close an example must be to lend its materials: some shared word, not a shared kind alone
// (a "cushion cover" is no "tin of wall paint", though both are coverings).
constexpr double kExampleMaterialSimilarity = 0.3;

// Step 1: the outer and inner materials.
Materials choose_materials(const Reading& r, const LabelledExample* nearest, double similarity_to_nearest) {
  const ParsedName& parsed = r.parsed;
  static const std::set<std::string> glass_bottled = {"wine", "vodka", "whisky", "beer", "sauce", "syrup", "vinegar", "perfume",
                                                      "gin", "rum", "liquor", "champagne", "prosecco", "sake", "port", "brandy",
                                                      "tequila", "absinthe", "kombucha", "tonic", "aftershave", "toilette",
                                                      "ink", "extract", "essential", "liqueur"};
  Materials m;
  m.named_outside = !parsed.materials.empty() && (parsed.container.empty() || parsed.material_on_container);
  // The head as written, else the entry WordNet read it as ("thermos", whose written head the
  // parser takes for the plural of "thermo").
  auto usual = head_materials().find(parsed.head);
  if (usual == head_materials().end()) usual = head_materials().find(r.concept_of.phrase);
  const bool head_known = usual != head_materials().end();
  if (m.named_outside) {
    m.outer = parsed.materials.front(), m.outer_why = "named";
  } else if (parsed.container == "bottle" && (glass_bottled.count(parsed.head) || names_one_of(r.concept_of, glass_bottled) ||
                                               // Essential oils ("eucalyptus oil") come in glass, as perfumes do.
                                               any_in(r.hypernyms, {"liquor", "wine", "beer", "essential oil"}) ||
                                               // Any alcoholic drink ("irish cream liqueur").
                                               (any_in(r.hypernyms, {"alcohol"}) && any_in(r.hypernyms, {"beverage"})) ||
                                               any_in({r.concept_of.phrase}, {"nail polish", "nail varnish", "nail enamel"}) ||
                                               (any_in(parsed.subject, glass_bottled) &&
                                                cues().at(Flag::kHouseholdChemical).count(parsed.head) == 0))) {
    // A bottled cleaner is plastic whatever it is made with ("white vinegar cleaner").
    m.outer = "glass", m.outer_why = "bottles of " + parsed.head + " are glass";
  } else if (fresh_containers().count(parsed.container) && r.is_food && !container_materials().count(parsed.container)) {
    // A bunch, head or bulb is the produce itself ("bunch of fresh coriander").
    m.outer = "fruits", m.outer_why = "fresh produce in a " + parsed.container;
  } else if (!parsed.container.empty() && container_materials().count(parsed.container)) {
    m.outer = container_materials().at(parsed.container), m.outer_why = "a " + parsed.container;
  } else if (head_known) {
    m.outer = usual->second.first, m.outer_why = "usual for a " + usual->first;
  } else if (!r.kind.empty()) {
    m.outer = r.kind_outer, m.outer_why = "a kind of " + r.kind;
  } else if (const auto glossed = r.product_form || r.names_a_brand ? std::nullopt : glossed_material(r.concept_of)) {
    m.outer = *glossed, m.outer_why = "its gloss names " + *glossed, m.glossed = true;
  } else if (nearest != nullptr && similarity_to_nearest >= kExampleMaterialSimilarity) {
    m.outer = nearest->properties.outer_material, m.outer_why = "like the example '" + nearest->name + "'", m.guessed = true;
  } else {
    m.outer = "plastic", m.outer_why = "default", m.guessed = true;
  }
  if (!parsed.container.empty()) {
    // The contents: a material word among them ("box of steel screws"), a drink, fresh produce,
    // a known filling, the kind's usual material; else a liquid or paste, as most things sold in
    // containers are.
    // A material word is the contents' own only for things made of materials ("box of steel
    // screws"), not for substances it merely qualifies ("glass cleaner", "fabric conditioner").
    const bool made_of_materials = r.concept_of.domain == Domain::kArtifact || r.concept_of.sense == 0;
    // A compound named after a material ("paper clip", "wax crayon") is made of what its
    // gloss says: wire, wax.
    if (!parsed.materials.empty() && !parsed.material_on_container && made_of_materials) {
      m.inner = material_compound_of(r) ? gloss_material(r.concept_of.gloss).value_or(parsed.materials.back()) : parsed.materials.back();
    }
    if (m.inner.empty() && r.is_beverage) m.inner = "water";
    if (m.inner.empty() && fresh_containers().count(parsed.container) && r.kind_inner == "fruits") m.inner = "fruits";
    // The head says what fills the container before its modifiers do: "fruit pastilles" are
    // candy, not fruit.
    if (m.inner.empty()) m.inner = contents_material({parsed.head});
    // Food sold in a can or a pouch is wet ("tin of cat food"); "food" alone reads as dry.
    static const std::set<std::string> wet_containers = {"can", "tin", "pouch", "tray"};
    if (m.inner == "biscuit" && parsed.head == "food" && wet_containers.count(parsed.container)) m.inner = "water";
    if (m.inner.empty() && !r.kind.empty()) m.inner = r.kind_inner == "air" ? r.kind_outer : r.kind_inner;
    if (m.inner.empty()) m.inner = contents_material(parsed.subject);
    // What an artifact's box or pack holds is more of it; a can, bottle, tube or jar holds a liquid
    // or a paste ("can of hair mousse").
    static const std::set<std::string> liquid_containers = {"can", "bottle", "tube", "jar", "jerrycan", "spray", "canister"};
    if (m.inner.empty()) {
      m.inner = r.concept_of.domain == Domain::kArtifact && !liquid_containers.count(parsed.container) ? m.outer : "water";
      m.guessed = true;
    }
  } else if ((m.named_outside && !head_known && r.kind.empty()) || m.glossed) {
    m.inner = m.outer;
  } else if (head_known) {
    // A solid object made of the named material is that material through ("melamine plate").
    m.inner = usual->second.second == usual->second.first ? m.outer : usual->second.second;
  } else if (!r.kind.empty()) {
    m.inner = r.kind_inner == r.kind_outer ? m.outer : r.kind_inner;
  }
  if (m.inner.empty()) {
    m.inner = m.outer == "fruits" || m.outer == "bread" ? m.outer
              : nearest != nullptr && similarity_to_nearest >= kExampleMaterialSimilarity ? nearest->properties.inner_material
                                                                    : m.outer;
  }
  return m;
}

std::string yes(bool value) { return value ? "yes" : "no"; }

// A number with `digits` significant digits (general) or decimals (fixed), for rationales.
std::string number(double value, int digits, bool fixed) {
  std::ostringstream out;
  if (fixed) out << std::fixed;
  out << std::setprecision(digits) << value;
  return out.str();
}

std::string format_density(double mass_kg, double volume_cm3, double density_g_cm3) {
  return number(mass_kg, 3, false) + " kg over " + number(volume_cm3, 3, false) + " cm3 is " + number(density_g_cm3, 2, true) + " g/cm3";
}

// Two things joined by "and" ("box of wood screws and wall plugs", "mortar and pestle"): the
// names of both, each with the container ("box of wood screws", "box of wall plugs"). A single
// word joined to a longer name is a shared modifier instead ("salt and vinegar crisps", "cold
// and flu capsules"): nothing to split.
std::optional<std::pair<std::string, std::string>> conjoined_parts(const std::string& name) {
  std::vector<std::string> words;
  std::istringstream in(name);
  for (std::string w; in >> w;) words.push_back(w);
  const auto is_and = [](const std::string& w) { return w == "&" || ascii_lower(w) == "and"; };
  const auto joint = std::find_if(words.begin(), words.end(), is_and);
  if (joint == words.end() || joint == words.begin() || joint + 1 == words.end()) return std::nullopt;
  auto left = words.begin();
  for (auto w = words.begin(); w != joint; ++w) {
    if (ascii_lower(*w) == "of") left = w + 1;
  }
  const auto left_words = joint - left, right_words = words.end() - (joint + 1);
  if (left_words < 1 || (left_words == 1 && right_words > 1)) return std::nullopt;
  std::string prefix, first, second;
  for (auto w = words.begin(); w != left; ++w) prefix += *w + " ";
  for (auto w = left; w != joint; ++w) first += (first.empty() ? "" : " ") + *w;
  for (auto w = joint + 1; w != words.end(); ++w) second += (second.empty() ? "" : " ") + *w;
  return std::pair{prefix + first, prefix + second};
}

}  // namespace

Recognition OfflineRecognizer::recognize(const ObjectDescription& object) const {
  // Every thing is in the object: each property is any one's, the materials and the density the
  // heaviest's. The name is split in a loop, into at most 8 things, so that a name conjoining
  // thousands costs neither stack nor time; the last part keeps what is left.
  constexpr std::size_t kMaxThings = 8;
  std::vector<std::string> things = {object.name};
  for (std::size_t i = 0; i < things.size() && things.size() < kMaxThings;) {
    if (auto parts = conjoined_parts(things[i])) {
      things[i] = std::move(parts->first);
      things.insert(things.begin() + static_cast<std::ptrdiff_t>(i) + 1, std::move(parts->second));
    } else {
      ++i;
    }
  }
  if (things.size() == 1) return recognize_thing(object);
  Recognition out;
  std::string rationale = std::to_string(things.size()) + " things, each property any one's and the density the heaviest's";
  for (std::size_t i = 0; i < things.size(); ++i) {
    ObjectDescription thing = object;
    thing.name = things[i];
    const Recognition one = recognize_thing(thing);
    const properties::Properties so_far = out.properties;
    if (i == 0 || one.properties.density_level > so_far.density_level) out.properties = one.properties;
    for (auto flag : properties::kAllFlags) out.properties.set(flag, so_far.get(flag) || one.properties.get(flag));
    out.confidence = i == 0 ? one.confidence : std::min(out.confidence, one.confidence);
    rationale += (i == 0 ? ": '" : " | '") + thing.name + "': " + one.rationale;
  }
  out.rationale = std::move(rationale);
  return out;
}

Recognition OfflineRecognizer::recognize_thing(const ObjectDescription& object) const {
  const Reading r = read_name(object.name);
  const ParsedName& parsed = r.parsed;
  const Words& concepts = r.concepts;
  const Words& words = r.words;
  Recognition out;
  auto& p = out.properties;
  // Why each property came out as it did, in properties::kAllFlags order.
  std::map<Flag, std::string> because;

  // Nearest labelled example, by words and shared hypernyms.
  const Example* nearest = nullptr;
  double best = 0;
  if (options_.retrieval) {
    for (const auto& e : examples_) {
      const double sim = similarity(words, r.hypernyms, e.words, e.hypernyms);
      if (sim > best) best = sim, nearest = &e;
    }
  }

  // 1. Materials: outer, then inner.
  Materials m = choose_materials(r, nearest != nullptr ? &nearest->labels : nullptr, best);
  // A thin shell around a cavity is hollow whatever the name suggests: a scanned mug, a bowl, a
  // toy shell (walls under 4 mm and less than 30% of the convex hull filled).
  const bool thin_shell = object.shape && object.shape->volume_cm3 > 0 && object.shape->wall_thickness_mm() < 4.0 &&
                          object.shape->solidity() < 0.3;
  std::string inner_why;
  if (thin_shell && parsed.container.empty() && m.inner != "air") {
    m.inner = "air";
    inner_why = " (a hollow shell: walls " + number(object.shape->wall_thickness_mm(), 1, true) + " mm, " +
                number(100.0 * object.shape->solidity(), 0, true) + "% of its hull)";
  }
  // An inflatable is a plastic skin around air, whatever it is shaped as ("inflatable pool ring").
  const bool inflatable = any_in(parsed.tokens, {"inflatable", "inflated", "blow-up"});
  if (inflatable) {
    if (!m.named_outside) m.outer = "plastic", m.outer_why = "inflatable";
    m.inner = "air";
  }
  const std::string& outer = m.outer;
  const std::string& inner = m.inner;
  p.outer_material = outer;
  p.inner_material = inner;

  // 2. Fragility and density from the materials: the material that has the mass decides the
  // level (the contents of a container; the shell of a hollow object, as the air weighs nothing).
  const MaterialTraits om = traits_of(outer), im = traits_of(inner);
  std::string density_why;
  if (options_.materials_first && om.known && im.known) {
    const bool soft_wrapper = om.level <= 2 && !om.fragile && outer != "steel";
    p.fragile = om.fragile || (im.fragile && soft_wrapper);
    if (p.fragile) because[Flag::kFragile] = om.fragile ? outer + " breaks" : inner + " in a soft " + outer + " wrapper";
    const bool contents_dominate = !parsed.container.empty() && inner != "air";
    p.density_level = (contents_dominate ? im : om).level;
    density_why = "mass in the " + (contents_dominate ? inner + " contents" : inner == "air" ? "hollow " + outer + " shell" : outer);
  } else {
    p.density_level = nearest != nullptr ? nearest->labels.properties.density_level : 2;
    density_why = nearest != nullptr ? "like the example '" + nearest->labels.name + "'" : "default";
  }

  // 2b. Where the name left a material open, a weighed object's density settles the level: which
  // of its two materials has the mass, or the level nearest the measured density when the name's
  // is three or more levels off. Named materials stand: measured on the YCB scans, a mass
  // overruling them was more often wrong than right (sets weighed as one, hollow scans, and steel
  // tools whose plastic handles outweigh the steel).
  if (object.mass_kg && *object.mass_kg > 0 && object.shape && object.shape->volume_cm3 > 0 && options_.materials_first &&
      om.known && im.known && m.guessed) {
    const double density = 1000.0 * *object.mass_kg / object.shape->volume_cm3;  // g/cm^3
    const auto distance = [density](int level) {
      return std::abs(std::log(density / (properties::mean_density_kg_m3(level) / 1000.0)));
    };
    int implied = 1;
    for (int level = 2; level <= properties::kMaxDensityLevel; ++level) implied = distance(level) < distance(implied) ? level : implied;
    const std::string measured = format_density(*object.mass_kg, object.shape->volume_cm3, density);
    if (inner != "air" && om.level != im.level && im.level > 0 && om.level > 0) {
      const bool shell = distance(om.level) <= distance(im.level);
      p.density_level = shell ? om.level : im.level;
      density_why = measured + ": mass in the " + (shell ? outer : inner);
    } else if (std::abs(implied - p.density_level) >= 3) {
      p.density_level = implied;
      density_why = measured + ", not the name's level";
    }
  }

  // 3. The other properties from category cues on what the object is.
  std::set<Flag> vetoed;
  std::map<Flag, std::string> cue_matched;  ///< the cue word each property was found by
  // Tableware and ornaments break when they are glass or ceramic: a named sturdy material decides.
  static const std::set<std::string> fragile_by_material = {"crockery", "glassware", "figurine", "mirror", "ornament", "bauble",
                                                            "vial", "ampoule", "lamp"};
  const bool sturdy_material = m.named_outside && !traits_of(parsed.materials.front()).fragile;
  // Produce that a weight does not crush.
  static const std::set<std::string> sturdy_produce = {"root vegetable", "squash", "cucumber", "onion", "garlic", "potato",
                                                       "corn", "eggplant", "aubergine", "cabbage", "pumpkin", "turnip",
                                                       "carrot", "sweet potato", "yam", "beet", "parsnip", "courgette", "zucchini",
                                                       "leek", "celery", "celeriac", "swede", "radish", "ginger", "kohlrabi"};
  // Food named after a plant or an animal feeds it ("rose food", "guinea pig food"); after a
  // person, it feeds people ("baby food"). What it is fed to, or empty.
  std::string fed_to;
  if (any_in({parsed.head, r.concept_of.phrase}, {"food", "feed"})) {
    for (const auto& eater : r.modifiers) {
      const auto of_eater = senses_of(eater);
      const auto is = [&of_eater](std::size_t i, const char* k) { return i < of_eater.size() && is_kind_of(of_eater[i], {k}); };
      // Its commonest senses, the first unless that is a person ("plant": a factory, then flora).
      if (!is(0, "person") && ((is(0, "organism")) || (is(1, "organism") && !is(1, "person")))) {
        fed_to = eater;
        break;
      }
    }
  }
  // Pet food and plant food are sturdy: kibble and granules neither bruise nor break.
  const bool pet = any_in(words, {"dog", "cat", "pet", "bird", "rabbit", "goldfish", "hamster", "kitten", "puppy"}) || !fed_to.empty();
  for (auto flag : properties::kAllFlags) {
    const auto cue = cues().find(flag);
    const auto veto = vetoes().find(flag);
    std::string matched;
    bool own = false;
    // A food's synonyms and kinds name foods: "spread" is also a "paste", a "pastille" a
    // "lozenge", but neither is a chemical or a medicine. Only its own name can say so.
    const bool food_kinds_only = r.concept_of.domain == Domain::kFood && (flag == Flag::kHouseholdChemical || flag == Flag::kMedicine);
    const bool shape_cue = flag == Flag::kSoft || flag == Flag::kSharp || flag == Flag::kFragile;
    for (std::size_t i = 0; cue != cues().end() && i < concepts.size() && matched.empty(); ++i) {
      if (food_kinds_only && concepts[i] != parsed.head && concepts[i] != r.concept_of.phrase) continue;
      if (r.head_shape_only && !shape_cue && concepts[i] == parsed.head) continue;
      const std::string one = singular(concepts[i]);
      const std::string hit = cue->second.count(concepts[i]) ? concepts[i] : cue->second.count(one) ? one : "";
      // A cue with other meanings counts as a word of the name, not as a synonym of another sense
      // (a writing pad's synonym "tablet" is no pill).
      const bool spoken = i < r.written_names || concepts[i] == parsed.head;
      if (!hit.empty() && (spoken || !name_only_cues().count(hit))) matched = hit, own = i < r.own_names;
    }
    bool value = !matched.empty();
    std::string why = value ? (own ? "named '" + matched + "'" : "a kind of '" + matched + "'") : "";
    if (value && veto != vetoes().end()) {
      for (const auto& w : words) {
        // A word of the cue itself vetoes nothing ("hot-water bottle" is soft, though a bottle).
        if (veto->second.count(w) != 0 && matched.find(w) == std::string::npos) {
          value = false, vetoed.insert(flag), why = "'" + matched + "' but '" + w + "'";
          break;
        }
      }
    }
    if (flag == Flag::kFragile) {
      if (value && sturdy_material && fragile_by_material.count(matched)) value = false, why = "a " + matched + " of " + outer;
      if (value && !parsed.container.empty() && outer == "steel" && !om.fragile) value = false, why = "a steel " + parsed.container + " shields it";
      if (!value && p.fragile) value = true, why = because[Flag::kFragile];
      // Sturdy by its own name ("red onion") or as a root vegetable; popcorn is no corn.
      const Words own_names(concepts.begin(), concepts.begin() + static_cast<std::ptrdiff_t>(std::min(r.own_names, concepts.size())));
      const bool sturdy = any_in(own_names, sturdy_produce) || any_in(concepts, {"root vegetable", "squash"});
      if (value && (!om.fragile || outer == "fruits") && (sturdy || pet)) {
        value = false, vetoed.insert(flag), why = !pet ? "sturdy produce" : fed_to.empty() ? "pet food" : "food for a " + fed_to;
      }
      // Dried fruit is leathery: it neither bruises nor breaks.
      if (value && (outer == "fruits" || inner == "fruits") && any_in(r.modifiers, {"dried", "dehydrated", "freeze-dried"})) {
        value = false, why = "dried";
      }
    }
    if (flag == Flag::kEdible && value && !fed_to.empty()) value = false, vetoed.insert(flag), why = "food for a " + fed_to;
    // Feed is what animals and plants are given ("lawn feed", "chicken feed": WordNet's "food for
    // domestic livestock"), and an essential oil is a fragrance or a remedy, not a cooking oil.
    if (flag == Flag::kEdible && value && (parsed.head == "feed" || any_in(concepts, {"essential oil"}))) {
      value = false, vetoed.insert(flag), why = parsed.head == "feed" ? "feed is not for people" : "an essential oil";
    }
    // Hard balls are balls that do not give (the veto words above qualify a ball; these are one).
    if (flag == Flag::kSoft && value &&
        std::set<std::string>{"baseball", "softball", "marble", "croquet ball", "hockey ball", "lacrosse ball"}.count(
            r.concept_of.phrase) != 0) {
      value = false, why = "a hard ball";
    }
    // Foam, sponge and fibre give under a hand whatever shape they are cut to ("foam brick").
    static const std::set<std::string> soft_materials = {"foam", "sponge", "plush", "fleece", "wool", "woollen", "felt",
                                                         "memory foam", "down", "feather", "squeaky", "squishy", "squeezy"};
    if (flag == Flag::kSoft && !value && parsed.container.empty() && !material_compound_of(r)) {
      for (const auto& t : parsed.tokens) {
        if (soft_materials.count(t) != 0) {
          value = true, why = t.starts_with("squ") ? t + ", so it gives" : "made of " + t;
          break;
        }
      }
    }
    // Food in a produce container is fresh produce, which gives under a hand ("bulb of garlic").
    if (flag == Flag::kSoft && !value && fresh_containers().count(parsed.container) && r.is_food) {
      value = true, why = "fresh produce in a " + parsed.container;
    }
    if (flag == Flag::kSoft && !value && inflatable) value = true, why = "inflatable";
    // Nuts, seeds and grains are fruit to a botanist, and hard.
    if (flag == Flag::kSoft && value && !own && any_in(concepts, {"seed", "nut", "edible nut", "grain", "edible seed"})) {
      value = false, why = "a hard " + std::string(any_in(concepts, {"grain"}) ? "grain" : "nut or seed");
    }
    // Crisp things crush but do not give under a hand, unless in a bag ("bag of crisps").
    static const std::set<std::string> crisp = {"cracker", "crisp", "biscuit", "cookie", "wafer", "pretzel", "shortbread", "chip"};
    if (flag == Flag::kSoft && value && parsed.container != "bag" && (any_in(concepts, crisp) || crisp.count(r.concept_of.compound_left))) {
      value = false, why = "crisp, not soft";
    }
    // What is in a box or another cardboard pack does not give under a hand: the cardboard takes
    // the pressure ("box of eclairs", "box of tealight candles", "box of elastic bandages"). A box
    // of tissues is a thin dispenser that gives with them.
    if (flag == Flag::kSoft && value && (parsed.container == "box" || (!parsed.container.empty() && outer == "cardboard")) &&
        matched != "tissue") {
      value = false, why = "in a " + (parsed.container == "box" ? std::string("box") : "cardboard " + parsed.container);
    }
    p.set(flag, value);
    because[flag] = why;
    if (value) cue_matched[flag] = matched;
  }

  // 4. Purpose words decide the kind of product whatever the head noun names.
  static const std::set<std::string> medical_forms = {"tablet", "pill", "capsule", "caplet", "cream", "gel", "spray", "drop",
                                                      "rub", "kit", "test", "strip", "monitor", "meter", "tape", "swab", "sachet",
                                                      "supplement", "gummy", "gummies", "syrup", "lozenge", "suspension", "solution",
                                                      "ointment", "inhaler", "pen", "syringe", "bandage", "plaster", "dressing",
                                                      "mixture", "patch", "wash", "liquid", "relief", "powder", "salt", "spirit", "pad"};
  static const std::set<std::string> chemical_forms = {"liquid", "spray", "powder", "tablet", "pod", "paste", "gel", "shampoo",
                                                       "conditioner", "polish", "wipe", "pellet", "oil", "fluid", "killer", "cleaner",
                                                       "remover", "resin", "unblocker", "foam", "granule", "stain", "varnish",
                                                       "capsule", "preserver", "treatment", "protector", "sealer", "stripper",
                                                       "restorer", "filler"};
  static const std::set<std::string> cosmetic = {"nail", "hair", "body", "hand", "baby", "face", "lip", "micellar", "shaving",
                                                 "dry", "essential", "massage", "cooking", "sunflower", "olive", "sesame", "fish"};
  // The first word of `set` among the modifiers, then among the words before the last of the
  // compound read in WordNet ("surgical spirit" and "washing soda" are entries of their own).
  Words compound_modifiers;
  {
    std::istringstream compound(r.concept_of.phrase);
    for (std::string w; compound >> w;) compound_modifiers.push_back(w);
    if (!compound_modifiers.empty()) compound_modifiers.pop_back();
  }
  const auto first_modifier = [&r, &compound_modifiers](const std::set<std::string>& set) {
    for (const Words* list : std::initializer_list<const Words*>{&r.modifiers, &compound_modifiers}) {
      for (const auto& w : *list) {
        if (set.count(w) != 0) return w;
      }
    }
    return std::string();
  };
  // A purpose word: a listed one, or a symptom or an illness by WordNet ("heartburn", "migraine",
  // "cold" and "flu" capsules).
  std::string medical_purpose = first_modifier(medical_modifiers());
  for (std::size_t i = 0; i < r.modifiers.size() && medical_purpose.empty(); ++i) {
    if (names_an_ailment(r.modifiers[i])) medical_purpose = r.modifiers[i];
  }
  if (!medical_purpose.empty() && medical_forms.count(parsed.head) && !p.medicine) {
    p.medicine = true, because[Flag::kMedicine] = parsed.head + " for " + medical_purpose;
  }
  // A cleaning purpose, on anything but a cosmetic. A cleaning product in a medicine's form
  // ("laundry capsules", "toilet tablets") is the cleaning product.
  const std::string cleaning_purpose = first_modifier(cosmetic).empty() ? first_modifier(cleaning_modifiers()) : std::string();
  if (!cleaning_purpose.empty() && medical_purpose.empty() && p.medicine && cue_matched[Flag::kMedicine] == parsed.head &&
      chemical_forms.count(parsed.head)) {
    p.medicine = false, because[Flag::kMedicine] = "a " + cleaning_purpose + " " + parsed.head + ", not a medicine";
  }
  // A cleaning product in a chemical's form, or a chemical for cleaning ("washing soda": sodium
  // carbonate, a salt; not "toilet roll", a tissue).
  const bool cleaning_substance = any_in(concepts, {"chemical", "compound"}) && !p.edible && !p.medicine;
  if (!cleaning_purpose.empty() && (chemical_forms.count(parsed.head) || cleaning_substance) && !p.household_chemical) {
    p.household_chemical = true, because[Flag::kHouseholdChemical] = "a " + cleaning_purpose + " " + parsed.head;
  }
  const bool is_tool = any_in(concepts, {"tool", "power tool", "edge tool"});
  // Thin-walled plastic cups crush (docs/properties.md): said by the name, or measured on the mesh.
  const bool drinking_vessel = any_in(concepts, {"cup", "drinking vessel", "tumbler", "beaker"});
  if (drinking_vessel && outer == "plastic" && !p.fragile) {
    if (const auto w = first_modifier({"thin", "thin-walled", "disposable", "flimsy"}); !w.empty()) {
      p.fragile = true, because[Flag::kFragile] = "a " + w + " plastic cup";
    } else if (object.shape && object.shape->volume_cm3 > 0 && object.shape->wall_thickness_mm() < 3.0) {
      p.fragile = true, because[Flag::kFragile] = "plastic walls of " + number(object.shape->wall_thickness_mm(), 1, true) + " mm";
    }
  }
  // Cables and leads are no small electronics ("usb charging cable").
  const bool lead = any_in({parsed.head}, {"cable", "lead", "cord", "wire", "extension"});
  if (const auto w = first_modifier(electronic_modifiers()); !w.empty() && !is_tool && !p.sharp && !p.fragile && !lead) {
    p.fragile = true, because[Flag::kFragile] = "small electronics ('" + w + "')";
  }
  // An aerosol can: a can of something that is neither food nor paint is sprayed from a
  // flammable propellant.
  if (parsed.container == "can" && !r.is_food && !p.edible && !any_in(words, {"dog", "cat", "pet", "water"}) &&
      (parsed.head != "paint" || any_in(parsed.subject, {"spray"})) && !p.flammable) {
    p.flammable = true, because[Flag::kFlammable] = "an aerosol can";
  }
  // Medicine is never food, even when sweet ("cough syrup", "vitamin gummies"), nor a cleaning
  // chemical ("nasal spray").
  if (p.medicine && p.edible) p.edible = false, because[Flag::kEdible] = "medicine, not food";
  if (p.medicine && p.household_chemical) p.household_chemical = false, because[Flag::kHouseholdChemical] = "medicine";
  // A household chemical is not for eating ("methylated spirit" is alcohol, but not a drink).
  if (p.household_chemical && p.edible) p.edible = false, because[Flag::kEdible] = "a household chemical";
  // What lights a fire is no cleaning chemical ("box of fire lighters").
  if (p.ignition && p.household_chemical) p.household_chemical = false, because[Flag::kHouseholdChemical] = "it lights fires";
  // Something soft that is mostly air is light: an inflated ball, a plush toy, a woollen hat.
  // So are knitted and woollen things, loose fibre ("ball of knitting wool", "knitted cardigan").
  const bool loose_fibre = inner == "synthetic" && any_in(parsed.tokens, {"wool", "woollen", "woolen", "knitted", "knit", "fleece"});
  if (p.soft && (inner == "air" || loose_fibre) && p.density_level > 1) {
    p.density_level = 1, density_why = loose_fibre ? "loose fibre, mostly air" : "soft and mostly air";
  }

  // 5. No cue at all but a close example: its labels (never one a veto ruled out, and never the
  // example's fragility when a sturdy material is named: a "melamine dinner plate" is not the
  // example "porcelain dinner plate").
  int cued = 0;
  for (auto flag : properties::kAllFlags) cued += p.get(flag) ? 1 : 0;
  if (cued == 0 && nearest != nullptr && best >= 0.5) {
    for (auto flag : properties::kAllFlags) {
      if (flag == Flag::kFragile && sturdy_material) continue;
      if (nearest->labels.properties.get(flag) && !vetoed.count(flag)) {
        p.set(flag, true), because[flag] = "like the example '" + nearest->labels.name + "'";
      }
    }
  }

  // One clause per decision, naming its evidence.
  std::string why = describe_concept(r) + "; outer " + outer + " (" + m.outer_why + "), inner " + inner + inner_why + "; density " +
                    std::to_string(p.density_level) + " (" + density_why + ")";
  for (auto flag : properties::kAllFlags) {
    why += "; " + std::string(properties::flag_name(flag)) + " " + yes(p.get(flag));
    if (!because[flag].empty()) why += " (" + because[flag] + ")";
  }
  // Few cues, no WordNet sense and no close example: an answer, marked low-confidence (< 0.5).
  out.confidence = std::min(1.0, 0.2 + 0.15 * cued + 0.4 * best + (r.hypernyms.empty() ? 0.0 : 0.15));
  if (out.confidence < 0.5) why += "; low confidence: unknown words";
  out.rationale = why;
  return out;
}

std::string name_evidence(const std::string& name) {
  const Reading r = read_name(name);
  std::string out;
  if (!r.parsed.container.empty()) {
    out += "container " + r.parsed.container + "; contents";
    for (const auto& w : r.parsed.subject) out += " " + w;
    out += "; ";
  }
  if (!r.parsed.materials.empty()) out += "material word " + r.parsed.materials.front() + "; ";
  return out + describe_concept(r);
}

}  // namespace opapack::recognition
