#pragma once
/// @file
/// What a catalog holds, per subset, as `opapack catalog stats` reports it.

#include <nlohmann/json.hpp>

#include "opapack/catalog/catalog.hpp"

namespace opapack::eval {

/// {"objects": n, "categories": {category: count}, "subsets": {name: stats}}, where each
/// subset's stats are: objects, categories (distinct), property_rates {flag: share of objects},
/// volume_m3 and weight_kg {min, max}, and what 200 random 100-object sequences of the subset
/// hold (packing::make_sequence with Rng(1), so the figures never change between runs):
/// sequences_with_avoidance_pair, sequences_with_pair_by_rule {rule name: share},
/// sequences_with_3_fragile (at least 3 fragile objects) and fragile_per_sequence (mean count).
nlohmann::json catalog_stats(const catalog::Catalog& catalog);

}  // namespace opapack::eval
