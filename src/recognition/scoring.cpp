#include "opapack/recognition/scoring.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace opapack::recognition {
namespace {

double fraction(std::size_t count, std::size_t total) { return total == 0 ? 1.0 : static_cast<double>(count) / static_cast<double>(total); }

bool same_material(const std::string& a, const std::string& b) {
  const auto* ma = properties::resolve_material(a).material;
  const auto* mb = properties::resolve_material(b).material;
  return ma != nullptr ? ma == mb : a == b;
}

}  // namespace

double BinaryCounts::accuracy() const { return fraction(true_positive + true_negative, total()); }

RecognitionScore score_recognitions(const std::vector<LabelledExample>& truth, const std::vector<Recognition>& predicted,
                                    std::size_t worst_count) {
  if (truth.size() != predicted.size()) {
    throw std::invalid_argument("score_recognitions: " + std::to_string(truth.size()) + " labels for " +
                                std::to_string(predicted.size()) + " answers");
  }
  RecognitionScore s;
  s.objects = truth.size();
  std::vector<RecognitionMiss> misses;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& want = truth[i].properties;
    const auto& got = predicted[i].properties;
    RecognitionMiss miss{truth[i].name, 0, {}, predicted[i].rationale};
    for (std::size_t f = 0; f < properties::kAllFlags.size(); ++f) {
      const auto flag = properties::kAllFlags[f];
      const bool w = want.get(flag), g = got.get(flag);
      auto& c = s.flags[f];
      if (w && g) ++c.true_positive;
      if (!w && g) ++c.false_positive;
      if (w && !g) ++c.false_negative;
      if (!w && !g) ++c.true_negative;
      if (w != g) {
        miss.wrong += 1;
        miss.fields.push_back(std::string(properties::flag_name(flag)) + ": " + (g ? "1" : "0") + " for " + (w ? "1" : "0"));
      }
    }
    ++s.density[static_cast<std::size_t>(want.density_level)][static_cast<std::size_t>(got.density_level)];
    const int off = std::abs(want.density_level - got.density_level);
    s.density_exact += off == 0;
    s.density_within_one += off <= 1;
    if (off > 0) {
      miss.wrong += off == 1 ? 0.5 : 1.0;
      miss.fields.push_back("density_level: " + std::to_string(got.density_level) + " for " + std::to_string(want.density_level));
    }
    s.outer_material_agree += same_material(want.outer_material, got.outer_material);
    s.inner_material_agree += same_material(want.inner_material, got.inner_material);
    if (miss.fields.empty()) {
      ++s.all_correct;
    } else {
      misses.push_back(std::move(miss));
    }
  }
  std::stable_sort(misses.begin(), misses.end(), [](const RecognitionMiss& a, const RecognitionMiss& b) {
    return a.wrong != b.wrong ? a.wrong > b.wrong : a.name < b.name;
  });
  if (misses.size() > worst_count) misses.resize(worst_count);
  s.worst = std::move(misses);
  return s;
}

nlohmann::json to_json(const RecognitionScore& s) {
  nlohmann::json flags = nlohmann::json::object();
  for (std::size_t f = 0; f < properties::kAllFlags.size(); ++f) {
    const auto& c = s.flags[f];
    flags[std::string(properties::flag_name(properties::kAllFlags[f]))] = {
        {"accuracy", c.accuracy()}, {"tp", c.true_positive}, {"fp", c.false_positive}, {"fn", c.false_negative}, {"tn", c.true_negative}};
  }
  nlohmann::json confusion = nlohmann::json::array();
  for (const auto& row : s.density) {
    nlohmann::json cells = nlohmann::json::array();
    for (const std::size_t count : row) cells.push_back(count);
    confusion.push_back(std::move(cells));
  }
  nlohmann::json worst = nlohmann::json::array();
  for (const auto& m : s.worst) worst.push_back({{"name", m.name}, {"wrong", m.wrong}, {"fields", m.fields}, {"rationale", m.rationale}});
  return {{"objects", s.objects},
          {"flags", flags},
          {"density", {{"exact", fraction(s.density_exact, s.objects)}, {"within_one", fraction(s.density_within_one, s.objects)},
                       {"confusion_rows_label_columns_predicted", confusion}}},
          {"materials", {{"outer_agree", fraction(s.outer_material_agree, s.objects)}, {"inner_agree", fraction(s.inner_material_agree, s.objects)}}},
          {"all_correct", fraction(s.all_correct, s.objects)},
          {"worst", worst}};
}

}  // namespace opapack::recognition
