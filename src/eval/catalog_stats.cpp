#include "opapack/eval/catalog_stats.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "opapack/core/rng.hpp"
#include "opapack/packing/state.hpp"
#include "opapack/properties/properties_io.hpp"

namespace opapack::eval {
namespace {

struct SequenceMix {
  double with_avoidance_pair = 0;
  std::vector<double> with_rule;  ///< per avoidance rule
  double with_3_fragile = 0;
  double fragile_mean = 0;
};

SequenceMix sequence_mix(const catalog::Catalog& cat, const std::vector<std::size_t>& pool) {
  const std::size_t rule_count = properties::avoidance_rules().size();
  const unsigned every_rule = (1u << rule_count) - 1u;
  Rng rng(1);
  SequenceMix mix;
  mix.with_rule.assign(rule_count, 0.0);
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const std::vector<std::size_t> sequence = packing::make_sequence(pool, 100, rng);
    unsigned rules = 0;
    int fragile = 0;
    for (std::size_t a = 0; a < sequence.size(); ++a) {
      fragile += cat.objects()[sequence[a]].properties.fragile ? 1 : 0;
      for (std::size_t b = a + 1; b < sequence.size() && rules != every_rule; ++b) {
        rules |= properties::avoidance_mask(cat.objects()[sequence[a]].properties, cat.objects()[sequence[b]].properties);
      }
    }
    mix.with_avoidance_pair += rules != 0 ? 1 : 0;
    for (std::size_t r = 0; r < rule_count; ++r) mix.with_rule[r] += (rules >> r) & 1u;
    mix.with_3_fragile += fragile >= 3 ? 1 : 0;
    mix.fragile_mean += fragile;
  }
  // Counts to shares once, so the shares print exactly (0.985, not 0.98500000000000076).
  mix.with_avoidance_pair /= trials;
  for (auto& r : mix.with_rule) r /= trials;
  mix.with_3_fragile /= trials;
  mix.fragile_mean /= trials;
  return mix;
}

}  // namespace

nlohmann::json catalog_stats(const catalog::Catalog& cat) {
  nlohmann::json subsets = nlohmann::json::object();
  std::map<std::string, std::size_t> categories;
  for (const auto& o : cat.objects()) ++categories[o.category];
  for (const auto& [name, count] : cat.subset_counts()) {
    const auto pool = cat.subset_indices(name);
    nlohmann::json rates = nlohmann::json::object();
    for (auto flag : properties::kAllFlags) {
      std::size_t n = 0;
      for (auto i : pool) n += cat.objects()[i].properties.get(flag) ? 1u : 0u;
      rates[std::string(properties::flag_name(flag))] = static_cast<double>(n) / static_cast<double>(pool.size());
    }
    double vmin = 1e9, vmax = 0, wmin = 1e9, wmax = 0;
    for (auto i : pool) {
      vmin = std::min(vmin, cat.objects()[i].mass.volume_m3), vmax = std::max(vmax, cat.objects()[i].mass.volume_m3);
      wmin = std::min(wmin, cat.objects()[i].weight_kg), wmax = std::max(wmax, cat.objects()[i].weight_kg);
    }
    std::set<std::string> subset_categories;
    for (auto i : pool) subset_categories.insert(cat.objects()[i].category);
    const SequenceMix mix = sequence_mix(cat, pool);
    nlohmann::json by_rule = nlohmann::json::object();
    for (std::size_t r = 0; r < mix.with_rule.size(); ++r) by_rule[std::string(properties::avoidance_rules()[r].name)] = mix.with_rule[r];
    subsets[name] = {{"objects", count},
                     {"categories", subset_categories.size()},
                     {"property_rates", rates},
                     {"volume_m3", {{"min", vmin}, {"max", vmax}}},
                     {"weight_kg", {{"min", wmin}, {"max", wmax}}},
                     {"sequences_with_avoidance_pair", mix.with_avoidance_pair},
                     {"sequences_with_pair_by_rule", by_rule},
                     {"sequences_with_3_fragile", mix.with_3_fragile},
                     {"fragile_per_sequence", mix.fragile_mean}};
  }
  return {{"objects", cat.size()}, {"subsets", subsets}, {"categories", categories}};
}

}  // namespace opapack::eval
