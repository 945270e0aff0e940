#pragma once
/// @file
/// Parsing everyday object names ("1 L bottle of bleach", "box of steel screws", "ceramic mug")
/// into the parts a recogniser reasons over: the container and its contents, the head noun,
/// material words and quantities.

#include <optional>
#include <string>
#include <vector>

namespace opapack::recognition {

struct Quantity {
  double value = 0;
  std::string unit;  ///< as written, lower case: "l", "ml", "g", "kg", "m", "pack", ...
};

struct ParsedName {
  std::vector<std::string> tokens;   ///< lower-case words, punctuation removed
  /// The container word when the name reads "<container> of <contents>" ("bottle", "box",
  /// "pack", "jar", "can", "tube", "bag", ...); empty otherwise.
  std::string container;
  /// What the object is or holds: the contents after "of" when there is a container, else the
  /// whole name without quantities and material words ("screws", "mug").
  std::vector<std::string> subject;
  std::string head;                  ///< the subject's head noun, singular ("screw", "mug")
  /// Material words in the name, as material-table names ("stone" for stone, granite, marble and
  /// slate, which the table lacks).
  std::vector<std::string> materials;
  /// Whether the first material word describes the container ("glass bottle of oil", "candle in
  /// a glass jar") rather than the contents ("box of steel screws").
  bool material_on_container = false;
  /// Whether the head noun was written in the plural ("cherries"): a count of things, not a mass.
  bool plural_head = false;
  std::vector<Quantity> quantities;
};

/// Parses a name. Never throws; an empty name gives an empty parse.
ParsedName parse_name(const std::string& name);

/// Whether a token says nothing of what the object is: an article or filler ("a", "large",
/// "new", "of"), a number ("500", "330ml") or a unit ("ml", "kg").
bool filler_or_quantity(const std::string& token);

/// The singular of an English noun by common suffix rules ("boxes" -> "box", "knives" ->
/// "knife", "batteries" -> "battery"), for words WordNet's morphology does not know.
std::string singular(const std::string& word);

/// The material-table name for a material word ("wooden" -> "wood", "porcelain" -> "ceramic",
/// "tin" -> "steel"), or nullopt.
std::optional<std::string> material_word(const std::string& word);

}  // namespace opapack::recognition
