#include "opapack/recognition/name_parser.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <map>
#include <set>

#include "opapack/core/text.hpp"

namespace opapack::recognition {
namespace {

// Words that hold something else: "a bottle of X" is X in a bottle.
const std::set<std::string>& container_words() {
  static const std::set<std::string> words = {
      "bottle", "box", "pack", "packet", "jar", "can", "tin", "tube", "bag", "carton", "jug", "tub", "case", "roll",
      "bar", "block", "cup", "pot", "punnet", "set", "kit", "pair", "ream", "pad", "loaf", "bunch", "sachet", "spray",
      "canister", "crate", "tray", "container", "vial", "pouch", "flask", "sack", "stick", "jerrycan", "sleeve", "basket",
      "bucket", "bundle", "wedge", "slice", "head", "bulb", "piece", "ear", "multipack"};
  return words;
}

// Words after which the name describes something else: "candle in a tin", "drops for cats".
const std::set<std::string>& preposition_words() {
  static const std::set<std::string> words = {"in", "with", "for", "on", "from", "inside"};
  return words;
}

// Adjectives that name the container: "boxed cake" is a cake in a box.
const std::map<std::string, std::string>& container_adjectives() {
  static const std::map<std::string, std::string> words = {{"boxed", "box"},   {"canned", "can"},   {"tinned", "tin"},
                                                           {"bottled", "bottle"}, {"jarred", "jar"}, {"bagged", "bag"}};
  return words;
}

// Container words that may also close a name: "cherry tomatoes punnet".
const std::set<std::string>& trailing_container_words() {
  static const std::set<std::string> words = {"punnet", "crate", "sack", "multipack", "set"};
  return words;
}

// Words that say nothing about what the object is.
const std::set<std::string>& filler_words() {
  static const std::set<std::string> words = {"a", "an", "the", "of", "with", "and", "in", "for", "x", "large", "small",
                                              "medium", "mini", "big", "new", "single", "double", "extra"};
  return words;
}

const std::set<std::string>& units() {
  static const std::set<std::string> words = {"l", "ml", "cl", "g", "kg", "mg", "m", "cm", "mm", "oz", "lb", "litre", "liter",
                                              "litres", "liters", "gram", "grams", "pcs", "pieces", "count"};
  return words;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::optional<double> number(const std::string& s) {
  double value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return value;
}

}  // namespace

std::string singular(const std::string& word) {
  static const std::map<std::string, std::string> irregular = {
      {"knives", "knife"}, {"leaves", "leaf"}, {"loaves", "loaf"}, {"shelves", "shelf"}, {"matches", "match"},
      {"boxes", "box"},    {"glasses", "glass"}, {"dishes", "dish"}, {"brushes", "brush"}, {"batteries", "battery"},
      {"tomatoes", "tomato"}, {"potatoes", "potato"}, {"mice", "mouse"}, {"teeth", "tooth"}, {"scissors", "scissors"},
      {"pliers", "pliers"}, {"tweezers", "tweezers"}, {"clippers", "clippers"}, {"shears", "shears"}, {"snips", "snips"},
      {"cutters", "cutters"}, {"series", "series"}, {"chips", "chip"}, {"cookies", "cookie"}, {"berries", "berry"}};
  if (const auto it = irregular.find(word); it != irregular.end()) return it->second;
  if (word.size() > 4 && ends_with(word, "ies")) return word.substr(0, word.size() - 3) + "y";
  if (word.size() > 4 && (ends_with(word, "ches") || ends_with(word, "shes") || ends_with(word, "sses") || ends_with(word, "xes"))) {
    return word.substr(0, word.size() - 2);
  }
  if (word.size() > 3 && ends_with(word, "s") && !ends_with(word, "ss") && !ends_with(word, "us") && !ends_with(word, "is")) {
    return word.substr(0, word.size() - 1);
  }
  return word;
}

std::optional<std::string> material_word(const std::string& word) {
  static const std::map<std::string, std::string> materials = {
      {"glass", "glass"},     {"ceramic", "ceramic"}, {"porcelain", "ceramic"}, {"stoneware", "clay"},  {"earthenware", "clay"},
      {"clay", "clay"},       {"terracotta", "clay"}, {"steel", "steel"},       {"metal", "steel"},     {"iron", "steel"},
      {"aluminium", "steel"}, {"aluminum", "steel"},  {"tin", "steel"},         {"stainless", "steel"}, {"plastic", "plastic"},
      {"melamine", "plastic"}, {"acrylic", "plastic"}, {"silicone", "synthetic"}, {"rubber", "synthetic"}, {"nylon", "synthetic"},
      {"fabric", "synthetic"}, {"cotton", "synthetic"}, {"foam", "synthetic"},  {"wooden", "wood"},     {"wood", "wood"},
      {"bamboo", "wood"},     {"paper", "paper"},     {"cardboard", "cardboard"}, {"wax", "wax"},        {"marble", "stone"},
      {"enamel", "steel"},    {"leather", "synthetic"}, {"copper", "steel"},     {"brass", "steel"},     {"pewter", "steel"},
      {"silver", "steel"},    {"bronze", "steel"},    {"chrome", "steel"},      {"crystal", "glass"},   {"china", "ceramic"},
      {"wicker", "wood"},     {"rattan", "wood"},     {"cork", "wood"},         {"silk", "synthetic"},  {"wool", "synthetic"},
      {"woollen", "synthetic"}, {"linen", "synthetic"}, {"denim", "synthetic"},  {"felt", "synthetic"},  {"fleece", "synthetic"},
      {"microfibre", "synthetic"}, {"microfiber", "synthetic"}, {"polyester", "synthetic"}, {"latex", "synthetic"},
      {"stone", "stone"},     {"granite", "stone"},   {"slate", "stone"}};
  if (const auto it = materials.find(word); it != materials.end()) return it->second;
  // "cast-iron", "non-stick": the material is the last part of a hyphenated word.
  if (const auto dash = word.rfind('-'); dash != std::string::npos && dash + 1 < word.size()) {
    if (const auto it = materials.find(word.substr(dash + 1)); it != materials.end()) return it->second;
  }
  return std::nullopt;
}

bool filler_or_quantity(const std::string& token) {
  const bool has_digit = std::any_of(token.begin(), token.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
  return has_digit || filler_words().count(token) != 0 || units().count(token) != 0;
}

ParsedName parse_name(const std::string& name) {
  ParsedName out;
  std::string word;
  auto flush = [&] {
    if (!word.empty()) out.tokens.push_back(ascii_lower(word));
    word.clear();
  };
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.' || c == '\'' || c == '-') {
      word += c;
    } else {
      flush();
    }
  }
  flush();
  for (auto& t : out.tokens) {
    // "chef's" -> "chef"; trailing dots and dashes are punctuation.
    if (ends_with(t, "'s")) t = t.substr(0, t.size() - 2);
    while (!t.empty() && (t.back() == '.' || t.back() == '-' || t.back() == '\'')) t.pop_back();
  }
  out.tokens.erase(std::remove(out.tokens.begin(), out.tokens.end(), std::string()), out.tokens.end());

  // Quantities: "1 l", "500 ml", "330ml", "pack of 6" (a number before a unit or after "of").
  std::vector<bool> used(out.tokens.size(), false);
  for (std::size_t i = 0; i < out.tokens.size(); ++i) {
    const std::string& t = out.tokens[i];
    if (const auto v = number(t)) {
      used[i] = true;
      if (i + 1 < out.tokens.size() && units().count(out.tokens[i + 1])) {
        out.quantities.push_back({*v, out.tokens[i + 1]});
        used[i + 1] = true;
      } else {
        out.quantities.push_back({*v, "count"});
      }
      continue;
    }
    // A number glued to its unit: "330ml", "2l".
    std::size_t digits = 0;
    while (digits < t.size() && (std::isdigit(static_cast<unsigned char>(t[digits])) || t[digits] == '.')) ++digits;
    if (digits > 0 && digits < t.size() && units().count(t.substr(digits))) {
      if (const auto v = number(t.substr(0, digits))) {
        out.quantities.push_back({*v, t.substr(digits)});
        used[i] = true;
      }
    }
  }
  // A preposition ends what the object is: "candle in a tin" is a candle whose container is a
  // tin; "drops for cats" are drops.
  std::size_t subject_end = out.tokens.size();
  for (std::size_t i = 1; i < out.tokens.size(); ++i) {
    if (!preposition_words().count(out.tokens[i]) || out.tokens[i - 1] == "of") continue;
    subject_end = i;
    std::size_t k = i + 1;
    // Articles and material words may stand before the container ("in a glass jar").
    while (k < out.tokens.size() && (filler_words().count(out.tokens[k]) ||
                                     (material_word(out.tokens[k]) && k + 1 < out.tokens.size() &&
                                      container_words().count(singular(out.tokens[k + 1]))))) {
      ++k;
    }
    if (out.tokens[i] == "in" && k < out.tokens.size() && container_words().count(singular(out.tokens[k]))) {
      out.container = singular(out.tokens[k]);
      for (std::size_t m = i + 1; m < k; ++m) {
        if (const auto material = material_word(out.tokens[m])) out.materials.push_back(*material);
      }
      out.material_on_container = !out.materials.empty();
    }
    break;
  }
  // Container: the first container word followed by "of".
  std::size_t subject_begin = 0;
  for (std::size_t i = 0; out.container.empty() && i + 1 < subject_end; ++i) {
    if (!used[i] && container_words().count(singular(out.tokens[i])) && out.tokens[i + 1] == "of") {
      out.container = singular(out.tokens[i]);
      subject_begin = i + 2;
      // Material words before the container describe the container ("glass bottle of oil").
      for (std::size_t k = 0; k < i; ++k) {
        if (const auto m = material_word(out.tokens[k])) out.materials.push_back(*m);
      }
      out.material_on_container = !out.materials.empty();
      break;
    }
  }
  // The last word that says what the object is (quantities and fillers aside).
  std::size_t last_word = subject_end;
  for (std::size_t i = subject_begin; i < subject_end; ++i) {
    if (!used[i] && !filler_words().count(out.tokens[i])) last_word = i;
  }
  for (std::size_t i = subject_begin; i < subject_end; ++i) {
    const std::string& t = out.tokens[i];
    if (used[i] || filler_words().count(t)) continue;
    if (const auto it = container_adjectives().find(t); it != container_adjectives().end() && out.container.empty()) {
      out.container = it->second;
      continue;
    }
    // "steel wool" is steel: a fibre of the metal before it, not a woollen thing.
    if (t == "wool" && i > subject_begin && !used[i - 1] && material_word(out.tokens[i - 1]) == "steel") {
      out.subject.push_back(t);
      continue;
    }
    if (const auto m = material_word(t)) {
      out.materials.push_back(*m);
      // A material word that is also the last word is the thing itself ("a pane of glass").
      if (i != last_word) continue;
    }
    out.subject.push_back(t);
  }
  if (out.container.empty() && out.subject.size() >= 2 && trailing_container_words().count(singular(out.subject.back()))) {
    out.container = singular(out.subject.back());
    out.subject.pop_back();
  }
  if (!out.subject.empty()) {
    out.head = singular(out.subject.back());
    out.plural_head = out.head != out.subject.back();
  }
  return out;
}

}  // namespace opapack::recognition
