#pragma once
/// @file
/// The offline knowledge recogniser: labels an object from its name and size, with no network
/// and no model. It reasons in the OPA-Pack order: outer and inner material first (from material
/// words, the container word, a lexicon and WordNet hypernyms, then the nearest labelled
/// example), fragility and density from the material table, then the other properties from
/// category cues; the nearest labelled examples fill in what the cues leave open.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "opapack/properties/properties.hpp"

namespace opapack::recognition {

/// What an object's mesh says about it, measured by the caller on a closed surface (the CLI does
/// it for `recognize --in` rows with a mesh and for `catalog import --dir`).
struct ShapeEvidence {
  double volume_cm3 = 0;       ///< enclosed by the surface; a scanned cup's cavity is not in it
  double area_cm2 = 0;         ///< of the surface
  double hull_volume_cm3 = 0;  ///< of the surface's convex hull
  /// 2 V / A in mm: a thin shell's wall thickness (both faces count), a third of a cube's side.
  double wall_thickness_mm() const { return area_cm2 > 0 ? 20.0 * volume_cm3 / area_cm2 : 0.0; }
  /// V / V_hull in 0..1: near 1 for a solid block, small for a cup, a bowl or a hollow toy.
  double solidity() const { return hull_volume_cm3 > 0 ? volume_cm3 / hull_volume_cm3 : 1.0; }
};

struct ObjectDescription {
  ObjectDescription() = default;
  // Not explicit: {"mug", 12, 8, 10} reads as a description.
  ObjectDescription(std::string name_, double length = 0, double width = 0, double height = 0)  // NOLINT(google-explicit-constructor)
      : name(std::move(name_)), length_cm(length), width_cm(width), height_cm(height) {}
  std::string name;
  double length_cm = 0, width_cm = 0, height_cm = 0;  ///< 0 when unknown
  std::optional<ShapeEvidence> shape;                  ///< when a mesh is given
  std::optional<double> mass_kg;                       ///< when the object was weighed
};

struct Recognition {
  properties::Properties properties;
  double confidence = 0;  ///< 0..1; below 0.5 means few cues and a distant nearest example
  std::string rationale;  ///< short, readable: "outer glass (word); glass -> fragile, level 3; ..."
};

/// The interface both backends implement (offline knowledge, VLM).
class Recognizer {
 public:
  virtual ~Recognizer() = default;
  /// Labels one object. Backends throw Error only for failures (a bad VLM answer, no answer).
  virtual Recognition recognize(const ObjectDescription& object) const = 0;
};

struct LabelledExample {
  std::string name;
  properties::Properties properties;
};

/// Any material name resolved to a material-table entry: as properties::resolve_material does
/// (the table, then the documented synonyms), else through the WordNet hypernyms of its senses,
/// nearest first ("titanium" -> metal -> steel, "oak" -> wood, "linen" -> fabric -> synthetic).
/// The match is null when neither knows the name. Never throws.
properties::MaterialMatch resolve_material_by_meaning(const std::string& name);

/// Reads the lexicon of words WordNet 3.0 lacks (`<data>/recognition/lexicon.csv`: `word,means`,
/// "earbud,earphone") once per process; later calls return at once. Without the file, WordNet
/// alone. Both recognisers call it when they are made.
/// @throws Error(kInput) naming the lexicon's file, line and column when it is malformed.
void load_lexicon();

/// What the offline chain reads from a name, as one line of evidence for other recognisers (the
/// VLM prompt): the container and contents, the head concept's WordNet sense and hypernyms.
/// "bottle of olive oil" -> "container bottle; contents olive oil; 'olive oil' sense 1/1 (food:
/// vegetable oil > oil)". Never throws once load_lexicon() has returned (a recogniser's
/// construction calls it); before, it may throw as load_lexicon() does.
std::string name_evidence(const std::string& name);

/// Reads labelled objects (data/recognition/examples.csv layout).
/// @throws Error(kInput) naming the file, line, column and value of a bad row.
std::vector<LabelledExample> load_examples(const std::filesystem::path& csv);
/// The example set kept in the project.
std::filesystem::path default_examples();

struct OfflineOptions {
  bool retrieval = true;        ///< use the nearest labelled examples
  bool materials_first = true;  ///< read fragility and density from the materials
};

class OfflineRecognizer final : public Recognizer {
 public:
  /// Calls load_lexicon().
  /// @throws Error(kInput) naming the lexicon's file, line and column when it is malformed.
  OfflineRecognizer(std::vector<LabelledExample> examples, OfflineOptions options = {});
  /// Deterministic: the same description gives the same answer. Never throws.
  Recognition recognize(const ObjectDescription& object) const override;

 private:
  /// One thing: recognize() splits names that join several ("box of screws and wall plugs").
  Recognition recognize_thing(const ObjectDescription& object) const;
  struct Example {
    LabelledExample labels;
    std::vector<std::string> words;      ///< subject and container words
    std::vector<std::string> hypernyms;  ///< of the head noun's physical senses
  };
  std::vector<Example> examples_;
  OfflineOptions options_;
};

}  // namespace opapack::recognition
