#pragma once
/// @file
/// Scoring a recogniser against labelled objects: per-property confusion counts, the density
/// level's confusion matrix, material agreement and the objects with the most wrong fields.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "opapack/properties/properties.hpp"
#include "opapack/recognition/recognizer.hpp"

namespace opapack::recognition {

/// Confusion counts of one boolean property (positive = the property holds).
struct BinaryCounts {
  std::size_t true_positive = 0, false_positive = 0, false_negative = 0, true_negative = 0;
  std::size_t total() const { return true_positive + false_positive + false_negative + true_negative; }
  double accuracy() const;  ///< 0..1; 1 when there is nothing to count
};

/// One object's disagreement with its label.
struct RecognitionMiss {
  std::string name;
  double wrong = 0;                 ///< wrong booleans, plus 1 for a density off by two or more, 0.5 for one
  std::vector<std::string> fields;  ///< "edible: 0 for 1", "density_level: 2 for 4", ...
  std::string rationale;            ///< the recogniser's own explanation
};

struct RecognitionScore {
  std::size_t objects = 0;
  std::array<BinaryCounts, properties::kAllFlags.size()> flags{};  ///< in properties::kAllFlags order
  /// density[label][predicted], levels 0..kMaxDensityLevel.
  std::array<std::array<std::size_t, properties::kMaxDensityLevel + 1>, properties::kMaxDensityLevel + 1> density{};
  std::size_t density_exact = 0, density_within_one = 0;
  /// Materials agree when both resolve to the same table entry (properties::resolve_material).
  std::size_t outer_material_agree = 0, inner_material_agree = 0;
  std::size_t all_correct = 0;           ///< objects with every boolean right and the density exact
  std::vector<RecognitionMiss> worst;    ///< most wrong first, ties by name
};

/// Scores `predicted[i]` against `truth[i]`.
/// @throws std::invalid_argument when the two lists differ in length.
RecognitionScore score_recognitions(const std::vector<LabelledExample>& truth, const std::vector<Recognition>& predicted,
                                    std::size_t worst_count = 10);

/// {"objects", "flags": {"soft": {"accuracy", "tp", "fp", "fn", "tn"}, ...}, "density": {"exact",
/// "within_one", "confusion": [[...]] rows = label}, "materials": {...}, "all_correct", "worst": [...]}.
/// Fractions are 0..1.
nlohmann::json to_json(const RecognitionScore& score);

}  // namespace opapack::recognition
