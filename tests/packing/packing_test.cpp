#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/sampling.hpp"
#include "opapack/packing/boxes.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/offsets.hpp"
#include "opapack/packing/property_maps.hpp"
#include "opapack/packing/rules.hpp"
#include "opapack/packing/runner.hpp"
#include "opapack/packing/safety.hpp"
#include "opapack/packing/scene.hpp"
#include "test_support.hpp"

namespace opapack::packing {
namespace {

using Eigen::Vector3d;

const catalog::Catalog& builtin() {
  static const catalog::Catalog catalog = catalog::builtin_catalog();
  return catalog;
}

const PackingModel& builtin_model() {
  static const PackingModel model(builtin(), ContainerConfig{});
  return model;
}

catalog::Catalog boxes(const std::vector<Vector3d>& sizes) {
  catalog::Catalog c;
  for (std::size_t i = 0; i < sizes.size(); ++i) c.add(test::box_object("box" + std::to_string(i), sizes[i]));
  return c;
}

// The orientation of a box object that keeps it axis-aligned with the given footprint.
int find_orientation(const PackingModel& model, std::size_t object, int nx, int ny, double height) {
  const auto& os = model.object(object).orientations;
  for (std::size_t o = 0; o < os.size(); ++o) {
    if (os[o].maps.nx == nx && os[o].maps.ny == ny && std::abs(static_cast<double>(os[o].maps.height_m) - height) < 1e-5) return static_cast<int>(o);
  }
  return -1;
}

TEST(Placement, BoxOnBox) {
  const auto catalog = boxes({{0.04, 0.04, 0.02}});
  ContainerConfig config{0.10, 0.10, 0.10, 0.01};
  const PackingModel model(catalog, config);
  PackingState state(model, {0, 0, 0});
  const int o = find_orientation(model, 0, 4, 4, 0.02);
  ASSERT_GE(o, 0);
  const auto& maps = model.object(0).orientations[static_cast<std::size_t>(o)].maps;
  EXPECT_FLOAT_EQ(placement_height(state.heightmap(), state.ny(), maps, 0, 0), 0.0f);
  state.apply(model, {0, o, 0, 0, 0.0f});
  EXPECT_NEAR(placement_height(state.heightmap(), state.ny(), maps, 0, 0), 0.02, 1e-6);
  EXPECT_NEAR(placement_height(state.heightmap(), state.ny(), maps, 2, 2), 0.02, 1e-6);  // overlaps a corner
  EXPECT_FLOAT_EQ(placement_height(state.heightmap(), state.ny(), maps, 4, 0), 0.0f);   // beside it
  const float z = placement_height(state.heightmap(), state.ny(), maps, 0, 0);
  EXPECT_TRUE(state.is_valid(model, {0, o, 0, 0, z}));
  EXPECT_FALSE(state.is_valid(model, {0, o, 7, 0, 0.0f}));  // sticks out of the 10-cell grid
  state.apply(model, {0, o, 0, 0, z});
  // The pose puts the second box's lowest point at 2 cm, over the first one.
  const auto bounds = catalog.objects()[0].mesh.transformed(state.placed()[1].pose).bounds();
  EXPECT_NEAR(bounds.min.z(), 0.02, 1e-6);
  EXPECT_NEAR(bounds.min.x(), 0.0, 1e-9);
  EXPECT_NEAR(bounds.max.y(), 0.04, 1e-9);
  // Five high reaches 10 cm: a sixth would exceed the lid.
  for (int k = 0; k < 3; ++k) state.apply(model, {0, o, 0, 0, placement_height(state.heightmap(), state.ny(), maps, 0, 0)});
  EXPECT_NEAR(state.heightmap()[0], 0.10, 1e-5);
  const float z6 = placement_height(state.heightmap(), state.ny(), maps, 0, 0);
  EXPECT_FALSE(state.is_valid(model, {0, o, 0, 0, z6}));
}

// Random heightmaps: the offset loops equal the placement-height formula and a brute-force sum.
RC_GTEST_PROP(Offsets, MatchBruteForce, (std::uint64_t seed)) {
  Rng rng(seed);
  const PackingModel& model = builtin_model();
  const int nx = model.config().nx(), ny = model.config().ny();
  std::vector<float> hc(model.config().cells());
  for (auto& h : hc) h = static_cast<float>(rng.uniform(0, 0.2));
  const std::size_t object = rng.uniform_index(model.indices().size());
  const ObjectModel& om = model.object(object);
  const std::size_t o = rng.uniform_index(om.orientations.size());
  const auto& maps = om.orientations[o].maps;
  const CellRect range = offset_range(nx, ny, maps);
  RC_PRE(!range.empty());
  std::vector<float> z(hc.size()), sum(hc.size());
  evaluate_offsets(hc, ny, om.footprints[o], range, z.data(), sum.data());
  for (int x = range.x0; x < range.x1; ++x) {
    for (int y = range.y0; y < range.y1; ++y) {
      const std::size_t k = static_cast<std::size_t>(x * ny + y);
      RC_ASSERT(z[k] == placement_height(hc, ny, maps, x, y));
      // The covered sum adds its terms in the footprint's cell order, whatever the loops' width.
      float in_order = 0.0f;
      for (const FootprintCell& c : om.footprints[o].cells) in_order += hc[static_cast<std::size_t>((x + c.i) * ny + y + c.j)];
      RC_ASSERT(sum[k] == in_order);
      double increase = 0;
      for (int i = 0; i < maps.nx; ++i) {
        for (int j = 0; j < maps.ny; ++j) {
          if (!maps.covers(i, j)) continue;
          const float cell = hc[static_cast<std::size_t>((x + i) * ny + y + j)];
          increase += static_cast<double>(std::max(0.0f, z[k] + maps.top[maps.index(i, j)] - cell));
        }
      }
      const double fast = static_cast<double>(om.footprints[o].cells.size()) * static_cast<double>(z[k]) +
                          static_cast<double>(om.footprints[o].sum_top) - static_cast<double>(sum[k]);
      if (std::abs(fast - increase) >= 1e-4 + 1e-5 * increase) {  // float sums over hundreds of cells
        RC_FAIL("object " + om.object->id + " orientation " + std::to_string(o) + " at " + std::to_string(x) + "," + std::to_string(y) +
                ": fast " + std::to_string(fast) + " brute " + std::to_string(increase));
      }
    }
  }
  // Any rectangle of offsets gets the same values as the whole range, whatever blocks its rows
  // take, and the offsets outside it are left as they were.
  const auto pick = [&](int lo, int hi) {
    const int a = lo + static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(hi - lo)));
    const int b = lo + static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(hi - lo)));
    return std::pair{std::min(a, b), std::max(a, b) + 1};
  };
  const auto [x0, x1] = pick(range.x0, range.x1);
  const auto [y0, y1] = pick(range.y0, range.y1);
  const float untouched = -1.0f;
  std::vector<float> part_z(hc.size(), untouched), part_sum(hc.size(), untouched);
  evaluate_offsets(hc, ny, om.footprints[o], CellRect{x0, y0, x1, y1}, part_z.data(), part_sum.data());
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t k = static_cast<std::size_t>(x * ny + y);
      const bool inside = x >= x0 && x < x1 && y >= y0 && y < y1;
      RC_ASSERT(part_z[k] == (inside ? z[k] : untouched));
      RC_ASSERT(part_sum[k] == (inside ? sum[k] : untouched));
    }
  }
}

// A brute-force reference for the heuristics: every object, orientation and offset.
struct Reference {
  bool found = false;
  std::size_t slot = 0;
  Placement placement;
  double score = 0;
};

double hm_increase(const PackingState& state, const geometry::HeightMaps& maps, int x, int y, float z) {
  double sum = 0;
  for (int i = 0; i < maps.nx; ++i) {
    for (int j = 0; j < maps.ny; ++j) {
      if (!maps.covers(i, j)) continue;
      sum += static_cast<double>(
          std::max(0.0f, z + maps.top[maps.index(i, j)] - state.heightmap()[static_cast<std::size_t>((x + i) * state.ny() + y + j)]));
    }
  }
  return sum;
}

// Every valid choice of every object, orientation and offset in the heuristic's order (ties in
// scan order), each with the first part of its key as its score.
std::vector<Reference> reference_ranking(const PackingModel& model, const PackingState& state, const std::string& rule) {
  std::vector<std::pair<std::tuple<double, double, double>, Reference>> all;
  for (std::size_t slot = 0; slot < state.buffer().size(); ++slot) {
    const std::size_t object = state.buffer()[slot].object;
    const auto& os = model.object(object).orientations;
    for (std::size_t o = 0; o < os.size(); ++o) {
      const auto& maps = os[o].maps;
      for (int x = 0; x + maps.nx <= state.nx(); ++x) {
        for (int y = 0; y + maps.ny <= state.ny(); ++y) {
          const float z = placement_height(state.heightmap(), state.ny(), maps, x, y);
          const Placement p{object, static_cast<int>(o), x, y, z};
          if (!state.is_valid(model, p)) continue;
          std::tuple<double, double, double> key{};
          if (rule == "dbl") key = {z, x, y};
          if (rule == "minz") key = {z, 0, 0};
          if (rule == "hm") key = {hm_increase(state, maps, x, y, z), 0, 0};
          all.push_back({key, {true, slot, p, std::get<0>(key)}});
        }
      }
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Reference> out;
  for (const auto& entry : all) out.push_back(entry.second);
  return out;
}

Reference reference_decision(const PackingModel& model, const PackingState& state, const std::string& rule) {
  const auto ranking = reference_ranking(model, state, rule);
  return ranking.empty() ? Reference{} : ranking.front();
}

class HeuristicReference : public ::testing::TestWithParam<std::string> {};

TEST_P(HeuristicReference, DecisionsMatchBruteForceEveryStep) {
  const std::string rule = GetParam();
  const PackingModel& model = builtin_model();
  for (std::uint64_t seed : {1u, 2u}) {
    Rng rng(seed);
    PackingState state(model, make_sequence(model.indices(), 40, rng));
    auto policy = make_heuristic(rule);
    policy->reset(model, state);
    NoPhysics physics;
    int steps = 0;
    while (!state.buffer().empty()) {
      const Decision d = policy->decide(model, state);
      const Reference ref = reference_decision(model, state, rule);
      ASSERT_EQ(d.status == DecisionStatus::kPlace, ref.found) << rule << " step " << steps;
      if (!ref.found) break;
      if (rule == "hm") {
        // Float sums may order near-ties differently: the choice must be as good as the best.
        const auto& maps = model.object(d.placement.object).orientations[static_cast<std::size_t>(d.placement.orientation)].maps;
        EXPECT_LE(hm_increase(state, maps, d.placement.x, d.placement.y, d.placement.z_m), ref.score + 1e-4) << "step " << steps;
      } else {
        EXPECT_EQ(d.buffer_slot, ref.slot) << rule << " step " << steps;
        EXPECT_EQ(d.placement, ref.placement) << rule << " step " << steps;
      }
      ASSERT_TRUE(state.is_valid(model, d.placement));
      physics.place(model, state, d.placement);
      state.consume(d.buffer_slot);
      ++steps;
    }
    EXPECT_GT(steps, 5);
  }
}


TEST_P(HeuristicReference, RankingMatchesBruteForceAndStartsWithTheDecision) {
  const std::string rule = GetParam();
  const PackingModel& model = builtin_model();
  Rng rng(3);
  PackingState state(model, make_sequence(model.indices(), 25, rng));
  auto policy = make_heuristic(rule);
  policy->reset(model, state);
  NoPhysics physics;
  std::vector<ScoredChoice> ranked, next;
  int steps = 0;
  while (!state.buffer().empty()) {
    policy->rank(model, state, 6, admit_all(), ranked);
    const Decision d = policy->decide(model, state);
    if (d.status != DecisionStatus::kPlace) {
      EXPECT_TRUE(ranked.empty());
      break;
    }
    ASSERT_FALSE(ranked.empty());
    EXPECT_EQ(ranked[0].buffer_slot, d.buffer_slot) << rule << " step " << steps;
    EXPECT_EQ(ranked[0].placement, d.placement) << rule << " step " << steps;
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      EXPECT_TRUE(state.is_valid(model, ranked[i].placement));
      EXPECT_EQ(ranked[i].score, -static_cast<double>(i));
    }
    if (rule != "hm") {  // hm's float sums may order near-ties differently
      const auto reference = reference_ranking(model, state, rule);
      ASSERT_EQ(ranked.size(), std::min<std::size_t>(6, reference.size()));
      for (std::size_t i = 0; i < ranked.size(); ++i) {
        EXPECT_EQ(ranked[i].buffer_slot, reference[i].slot) << rule << " step " << steps << " rank " << i;
        EXPECT_EQ(ranked[i].placement, reference[i].placement) << rule << " step " << steps << " rank " << i;
      }
    }
    // A filter that refuses the best choice moves the second one up.
    const Placement refused = ranked[0].placement;
    policy->rank(model, state, 1, [&](std::size_t slot, const Placement& p) { return !(slot == ranked[0].buffer_slot && p == refused); }, next);
    if (ranked.size() > 1) {
      ASSERT_EQ(next.size(), 1u);
      EXPECT_EQ(next[0].placement, ranked[1].placement) << rule << " step " << steps;
    }
    physics.place(model, state, d.placement);
    state.consume(d.buffer_slot);
    ++steps;
  }
  EXPECT_GT(steps, 5);
}

INSTANTIATE_TEST_SUITE_P(All, HeuristicReference, ::testing::Values("firstfit", "dbl", "minz", "hm"));

// As a settled physics scene does, cells may also drop between decisions: the cached offset maps
// must still give the brute-force decision.
TEST(Heuristics, FollowHeightmapsThatDrop) {
  const PackingModel& model = builtin_model();
  Rng rng(9);
  for (const std::string rule : {"minz", "hm"}) {
    PackingState state(model, make_sequence(model.indices(), 30, rng));
    auto policy = make_heuristic(rule);
    policy->reset(model, state);
    for (int step = 0; step < 25 && !state.buffer().empty(); ++step) {
      const Decision d = policy->decide(model, state);
      const Reference ref = reference_decision(model, state, rule);
      ASSERT_EQ(d.status == DecisionStatus::kPlace, ref.found);
      if (!ref.found) break;
      if (rule == "hm") {
        const auto& maps = model.object(d.placement.object).orientations[static_cast<std::size_t>(d.placement.orientation)].maps;
        EXPECT_LE(hm_increase(state, maps, d.placement.x, d.placement.y, d.placement.z_m), ref.score + 1e-4) << step;
      } else {
        EXPECT_EQ(d.placement, ref.placement) << step;
      }
      state.apply(model, d.placement);
      state.consume(d.buffer_slot);
      // Lower a random rectangle by up to 2 cm, as objects that slid would.
      auto hc = state.heightmap();
      const int x0 = static_cast<int>(rng.uniform_index(28)), y0 = static_cast<int>(rng.uniform_index(28));
      for (int x = x0; x < x0 + 4; ++x) {
        for (int y = y0; y < y0 + 4; ++y) {
          float& cell = hc[static_cast<std::size_t>(x * state.ny() + y)];
          cell = std::max(0.0f, cell - static_cast<float>(rng.uniform(0, 0.02)));
        }
      }
      state.set_heightmap(hc);
    }
  }
}

TEST(Heuristics, UnknownMethodIsAUsageError) {
  try {
    make_heuristic("greedy");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_STREQ(e.what(), "unknown method 'greedy' (known: firstfit, dbl, minz, hm)");
  }
}

TEST(Candidates, EmptyContainerGivesTheFourCornersOfABox) {
  const auto catalog = boxes({{0.05, 0.03, 0.02}});
  const PackingModel model(catalog, ContainerConfig{0.20, 0.20, 0.20, 0.01});
  PackingState state(model, {0});
  std::vector<Placement> candidates;
  generate_candidates(model, state, 0, candidates);
  std::set<std::tuple<int, int, int>> got;
  for (const auto& c : candidates) got.insert({c.orientation, c.x, c.y});
  std::set<std::tuple<int, int, int>> expected;
  for (std::size_t o = 0; o < model.object(0).orientations.size(); ++o) {
    const auto& maps = model.object(0).orientations[o].maps;
    const int ox = 20 - maps.nx, oy = 20 - maps.ny;
    for (int x : {0, ox}) {
      for (int y : {0, oy}) expected.insert({static_cast<int>(o), x, y});
    }
  }
  EXPECT_EQ(got, expected);
  for (const auto& c : candidates) EXPECT_EQ(c.z_m, 0.0f);
}

TEST(Candidates, AfterAPlacementTheNookIsACandidate) {
  const auto catalog = boxes({{0.05, 0.03, 0.02}});
  const PackingModel model(catalog, ContainerConfig{0.20, 0.20, 0.20, 0.01});
  PackingState state(model, {0, 0});
  const int o = find_orientation(model, 0, 5, 3, 0.02);
  ASSERT_GE(o, 0);
  state.apply(model, {0, o, 0, 0, 0.0f});
  std::vector<Placement> candidates;
  generate_candidates(model, state, 0, candidates);
  auto has = [&](int x, int y, float z) {
    for (const auto& c : candidates) {
      if (c.orientation == o && c.x == x && c.y == y && std::abs(c.z_m - z) < 1e-6f) return true;
    }
    return false;
  };
  EXPECT_TRUE(has(5, 0, 0.0f));   // right beside the first box, on the floor
  EXPECT_TRUE(has(0, 3, 0.0f));   // in front of it
  EXPECT_TRUE(has(0, 0, 0.02f));  // on top of it
}

// Across an episode, the kept offset maps of every buffered orientation equal a fresh evaluation
// wherever the orientation fits under the lid, and stay above the lid where it does not; also
// after cells drop, as a settled scene's do (some to the floor), and after a reset on a scene
// that is not empty, as a planner's for a given scene.
// Cells of a random rectangle rise: raising the old heights over random offsets gives what a
// fresh evaluation of the new heightmap gives, heights and sums to the bit, and leaves the other
// offsets alone.
RC_GTEST_PROP(Offsets, RaisingEqualsAFreshEvaluation, (std::uint64_t seed)) {
  Rng rng(seed);
  const PackingModel& model = builtin_model();
  const int nx = model.config().nx(), ny = model.config().ny();
  std::vector<float> hc(model.config().cells());
  for (auto& h : hc) h = rng.uniform_index(3) == 0 ? 0.0f : static_cast<float>(rng.uniform(0, 0.2));
  const ObjectModel& om = model.object(rng.uniform_index(model.indices().size()));
  const std::size_t o = rng.uniform_index(om.orientations.size());
  const CellRect range = offset_range(nx, ny, om.orientations[o].maps);
  RC_PRE(!range.empty());
  const float untouched = -1.0f;
  std::vector<float> z(hc.size(), untouched), sum(hc.size(), untouched);
  evaluate_offsets(hc, ny, om.footprints[o], range, z.data(), sum.data());
  const auto pick = [&](int n) { return static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(n))); };
  const int cx = pick(nx), cy = pick(ny);
  const CellRect changed{cx, cy, std::min(nx, cx + 1 + pick(12)), std::min(ny, cy + 1 + pick(12))};
  for (int x = changed.x0; x < changed.x1; ++x) {
    for (int y = changed.y0; y < changed.y1; ++y) hc[static_cast<std::size_t>(x * ny + y)] += static_cast<float>(rng.uniform(0.001, 0.1));
  }
  std::vector<float> fresh_z(hc.size()), fresh_sum(hc.size());
  evaluate_offsets(hc, ny, om.footprints[o], range, fresh_z.data(), fresh_sum.data());
  const CellRect offsets{range.x0 + pick(range.x1 - range.x0), range.y0, range.x1, range.y1 - pick(range.y1 - range.y0)};
  const std::vector<float> before_z = z, before_sum = sum;
  raise_offsets(hc, ny, om.footprints[o], offsets, changed, z.data(), sum.data());
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t k = static_cast<std::size_t>(x * ny + y);
      const bool inside = x >= offsets.x0 && x < offsets.x1 && y >= offsets.y0 && y < offsets.y1;
      RC_ASSERT(z[k] == (inside ? fresh_z[k] : before_z[k]));
      RC_ASSERT(sum[k] == (inside ? fresh_sum[k] : before_sum[k]));
    }
  }
}

RC_GTEST_PROP(BufferOffsetMaps, EqualAFreshEvaluationWhereAnOrientationFits, (std::uint64_t seed)) {
  const PackingModel& model = builtin_model();
  const int ny = model.config().ny();
  Rng rng(seed);
  PackingState state(model, make_sequence(model.indices(), 40, rng));
  auto policy = make_heuristic("hm");
  policy->reset(model, state);
  BufferOffsetMaps offsets(true);
  offsets.reset(model, state);
  const int steps = 1 + static_cast<int>(rng.uniform_index(25));
  const bool drops = rng.uniform_index(2) == 0;
  const int restart = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(steps)));
  std::vector<float> z(state.heightmap().size()), sum(z.size());
  for (int s = 0; s < steps && !state.buffer().empty(); ++s) {
    if (s == restart && s > 0) offsets.reset(model, state);
    offsets.update(model, state);
    for (std::size_t slot = 0; slot < state.buffer().size(); ++slot) {
      const ObjectModel& om = model.object(state.buffer()[slot].object);
      for (std::size_t o = 0; o < om.orientations.size(); ++o) {
        const auto& maps = om.orientations[o].maps;
        const CellRect range = offset_range(model.config().nx(), ny, maps);
        const float limit = z_limit(model.config().height_m, maps);
        evaluate_offsets(state.heightmap(), ny, om.footprints[o], range, z.data(), sum.data());
        const float* kept = offsets.z(slot, o);
        const float* kept_sum = offsets.covered_sum(slot, o);
        for (int x = range.x0; x < range.x1; ++x) {
          for (int y = range.y0; y < range.y1; ++y) {
            const std::size_t k = static_cast<std::size_t>(x * ny + y);
            if (z[k] > limit) {
              RC_ASSERT(kept[k] > limit);
              continue;
            }
            RC_ASSERT(kept[k] == z[k]);
            RC_ASSERT(kept_sum[k] == sum[k]);
          }
        }
      }
    }
    const Decision d = policy->decide(model, state);
    if (d.status != DecisionStatus::kPlace) break;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
    if (drops && rng.uniform_index(3) == 0) {  // the scene settles: a random rectangle of cells drops
      std::vector<float> settled = state.heightmap();
      const int x0 = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(model.config().nx())));
      const int y0 = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(ny)));
      const float factor = rng.uniform_index(2) == 0 ? 0.3f : 0.0f;
      for (int x = x0; x < std::min(model.config().nx(), x0 + 8); ++x) {
        for (int y = y0; y < std::min(ny, y0 + 8); ++y) settled[static_cast<std::size_t>(x * ny + y)] *= factor;
      }
      state.set_heightmap(std::move(settled));
    }
  }
}

// On random states: every candidate is a valid placement at its exact height, on the boundary
// of its level set, sorted by height, at most 500.
// The cache traces only the level sets that changed; its placements must be a fresh trace's,
// whether it is asked every step or skips some (a policy asks for its chosen object only).
RC_GTEST_PROP(CandidateCache, GivesExactlyTheCandidatesOfAFreshTrace, (std::uint64_t seed)) {
  const PackingModel& model = builtin_model();
  Rng rng(seed);
  PackingState state(model, make_sequence(model.indices(), 40, rng));
  auto policy = make_heuristic(rng.uniform_index(2) == 0 ? "dbl" : "hm");
  policy->reset(model, state);
  BufferOffsetMaps offsets(false);
  offsets.reset(model, state);
  CandidateCache cache;
  std::vector<Placement> cached, fresh;
  const int steps = 1 + static_cast<int>(rng.uniform_index(14));
  for (int s = 0; s < steps && !state.buffer().empty(); ++s) {
    offsets.update(model, state);
    for (std::size_t slot = 0; slot < state.buffer().size(); ++slot) {
      if (rng.uniform_index(4) == 0) continue;  // not asked this step
      cache.generate(model, state, slot, [&](std::size_t o) { return offsets.z(slot, o); }, cached);
      generate_candidates(model, state, state.buffer()[slot].object, fresh);
      RC_ASSERT(cached == fresh);
    }
    const Decision d = policy->decide(model, state);
    if (d.status != DecisionStatus::kPlace) break;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
  }
}

RC_GTEST_PROP(Candidates, AreValidBoundaryPointsOfTheirLevelSets, (std::uint64_t seed)) {
  const PackingModel& model = builtin_model();
  Rng rng(seed);
  PackingState state(model, make_sequence(model.indices(), 30, rng));
  auto policy = make_heuristic("dbl");
  policy->reset(model, state);
  const int steps = static_cast<int>(rng.uniform_index(12));
  for (int s = 0; s < steps; ++s) {
    const Decision d = policy->decide(model, state);
    if (d.status != DecisionStatus::kPlace) break;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
  }
  RC_PRE(!state.buffer().empty());
  const std::size_t object = state.buffer()[0].object;
  std::vector<Placement> candidates;
  generate_candidates(model, state, object, candidates);
  RC_ASSERT(candidates.size() <= 500u);
  const double step = model.config().z_step();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Placement& c = candidates[k];
    RC_ASSERT(state.is_valid(model, c));
    const auto& cmaps = model.object(object).orientations[static_cast<std::size_t>(c.orientation)].maps;
    RC_ASSERT(c.z_m == placement_height(state.heightmap(), state.ny(), cmaps, c.x, c.y));
    if (k > 0) RC_ASSERT(candidates[k - 1].z_m <= c.z_m);
    const auto& maps = model.object(object).orientations[static_cast<std::size_t>(c.orientation)].maps;
    const auto level = [&](int x, int y) {
      if (x < 0 || y < 0 || x + maps.nx > state.nx() || y + maps.ny > state.ny()) return -1;
      const float z = placement_height(state.heightmap(), state.ny(), maps, x, y);
      if (!state.is_valid(model, {object, c.orientation, x, y, z})) return -1;
      return static_cast<int>(std::floor(static_cast<double>(z) / step + 1e-6));
    };
    const int own = level(c.x, c.y);
    const bool boundary = level(c.x - 1, c.y) != own || level(c.x + 1, c.y) != own || level(c.x, c.y - 1) != own ||
                          level(c.x, c.y + 1) != own;
    RC_ASSERT(boundary);
  }
}

TEST(Runner, EndsWhenNothingFitsAndRecordsEveryDecision) {
  const auto catalog = boxes({{0.05, 0.05, 0.05}});
  const PackingModel model(catalog, ContainerConfig{0.10, 0.10, 0.10, 0.01});
  auto policy = make_heuristic("dbl");
  NoPhysics physics;
  const auto result = run_episode(model, std::vector<std::size_t>(20, 0), *policy, physics);
  EXPECT_EQ(result.placements.size(), 8u);  // 2 x 2 x 2 cubes of 5 cm fill the 10 cm box
  EXPECT_TRUE(result.ended_by_no_fit);
  EXPECT_EQ(result.decision_ms.size(), 9u);
  const auto m = compute_metrics(model, result);
  EXPECT_NEAR(m.compactness, 1.0, 1e-9);
  EXPECT_EQ(m.objects_packed, 8);
}

TEST(Metrics, LoadsSplitByContactArea) {
  // Two 2 x 4 cm blocks on the floor side by side, a 4 x 4 cm plank across both, and a small
  // cube on the plank above the first block only.
  properties::Properties fragile;
  fragile.fragile = true;
  catalog::Catalog c;
  c.add(test::box_object("block", {0.02, 0.04, 0.03}, fragile));
  c.add(test::box_object("plank", {0.04, 0.04, 0.01}));
  c.add(test::box_object("cube", {0.02, 0.02, 0.02}));
  const PackingModel model(c, ContainerConfig{0.10, 0.10, 0.10, 0.01});
  PackingState state(model, {});
  const int ob = find_orientation(model, 0, 2, 4, 0.03), op = find_orientation(model, 1, 4, 4, 0.01), oc = 0;
  ASSERT_GE(ob, 0);
  ASSERT_GE(op, 0);
  state.apply(model, {0, ob, 0, 0, 0.0f});
  state.apply(model, {0, ob, 2, 0, 0.0f});
  state.apply(model, {1, op, 0, 0, placement_height(state.heightmap(), state.ny(), model.object(1).orientations[static_cast<std::size_t>(op)].maps, 0, 0)});
  state.apply(model, {2, oc, 0, 0, placement_height(state.heightmap(), state.ny(), model.object(2).orientations[0].maps, 0, 0)});
  std::vector<double> weights;
  for (const auto& p : state.placed()) weights.push_back(model.object(p.placement.object).weight_kg);
  const SupportGraph g = support_graph(scene_footprints(model, state.placed()), weights, 0.001);
  const double plank = weights[2], cube = weights[3];
  EXPECT_NEAR(g.load_kg[3], 0.0, 1e-12);
  EXPECT_NEAR(g.load_kg[2], cube, 1e-12);
  EXPECT_NEAR(g.load_kg[0], (plank + cube) / 2, 1e-12);
  EXPECT_NEAR(g.load_kg[1], (plank + cube) / 2, 1e-12);
  EXPECT_EQ(load_receivers(g, 3), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(load_receivers(g, 0).empty());
  ASSERT_EQ(g.support[0].supporters.size(), 1u);
  EXPECT_EQ(g.support[0].supporters[0].first, -1);  // the floor
}

// Two 2 cm cubes that must be kept apart: a sharp "knife" (object 0) and a soft "bread" (object 1).
catalog::Catalog knife_and_bread() {
  properties::Properties sharp, soft;
  sharp.sharp = true;
  soft.soft = true;
  catalog::Catalog c;
  c.add(test::box_object("knife", {0.02, 0.02, 0.02}, sharp));
  c.add(test::box_object("bread", {0.02, 0.02, 0.02}, soft));
  return c;
}

TEST(Metrics, ClosePairsUseTheRealSurfaces) {
  const catalog::Catalog c = knife_and_bread();
  const PackingModel model(c, ContainerConfig{0.20, 0.20, 0.10, 0.01});
  for (int gap : {0, 1, 2}) {
    PackingState state(model, {});
    state.apply(model, {0, 0, 0, 0, 0.0f});
    state.apply(model, {1, 0, 2 + gap, 0, 0.0f});
    const auto pairs = close_pairs(model, state.placed(), 0.01);
    if (gap <= 1) {
      ASSERT_EQ(pairs.size(), 1u) << gap;
      EXPECT_NEAR(pairs[0].distance_m, gap * 0.01, 1e-6);
      EXPECT_EQ(pairs[0].avoidance_mask, 1u);
    } else {
      EXPECT_TRUE(pairs.empty()) << gap;
    }
  }
}

// A knife and a 2 cm bread cube in a 2 cm deep box, the knife placed first: in a 4 cm box the
// bread can only go next to it (forced); in a 6 cm box it could keep 2 cm away (avoidable).
TEST(AvoidanceAudit, ToldApartByWhetherASafePlacementExisted) {
  const catalog::Catalog c = knife_and_bread();
  for (const double width : {0.04, 0.06}) {
    const PackingModel model(c, ContainerConfig{width, 0.02, 0.02, 0.01});
    PackingState state(model, {0, 1}, 1);
    state.apply(model, {0, 0, 0, 0, 0.0f});
    state.consume(0);
    const Placement beside{1, 0, 2, 0, 0.0f}, apart{1, 0, 4, 0, 0.0f};
    EXPECT_TRUE(breaks_avoidance(model, state, beside, 0.01));
    std::vector<Placement> scratch;
    EXPECT_EQ(safe_placement_exists(model, state, 0.01, scratch), width > 0.05) << width;
    if (width > 0.05) {
      EXPECT_FALSE(breaks_avoidance(model, state, apart, 0.01));
    }

    // The same through the runner: dbl packs the pair side by side.
    AvoidanceAudit audit(0.01);
    auto policy = make_heuristic("dbl");
    NoPhysics physics;
    const auto episode = run_episode(model, {0, 1}, *policy, physics, {},
                                     [&](const PackingState& s, const Decision& d) { audit.record(model, s, d); });
    ASSERT_EQ(episode.placements.size(), 2u);
    EXPECT_EQ(audit.avoidable(), width > 0.05 ? 1 : 0) << width;
    EXPECT_EQ(audit.forced(), width > 0.05 ? 0 : 1) << width;
    EXPECT_FALSE(compute_metrics(model, episode).avoidance_ok);
  }
}

// Hard safety at depth 1 (the one-step mask) never makes a breaking placement (checked by the
// exact distance after every step), and where the method's own choice is safe it keeps it.
TEST(HardSafety, DepthOneIsTheMaskAndNeverBreaksAPair) {
  const PackingModel& model = builtin_model();
  int kept = 0, replaced = 0;
  for (const std::string method : {"minz", "dbl", "firstfit"}) {
    for (std::uint64_t seed : {21u, 22u}) {
      Rng rng(seed);
      PackingState state(model, make_sequence(model.indices(), 30, rng));
      HardSafetyPolicy safe(make_heuristic(method), SafetyOptions{0.01, 1, 3});
      auto plain = make_heuristic(method);
      EXPECT_EQ(safe.name(), method);
      safe.reset(model, state);
      plain->reset(model, state);
      NoPhysics physics;
      while (!state.buffer().empty()) {
        const Decision d = safe.decide(model, state);
        const Decision own = plain->decide(model, state);
        if (d.status != DecisionStatus::kPlace) break;
        ASSERT_TRUE(state.is_valid(model, d.placement));
        if (own.status == DecisionStatus::kPlace && !breaks_avoidance(model, state, own.placement, 0.01)) {
          EXPECT_EQ(d.placement, own.placement) << method << " seed " << seed;
          ++kept;
        } else {
          ++replaced;
        }
        physics.place(model, state, d.placement);
        state.consume(d.buffer_slot);
        const auto& placed = state.placed();
        ASSERT_FALSE(near_avoided_object(model, placed.back(), placed, 0.01, placed.size() - 1)) << method << " seed " << seed;
      }
      for (const auto& pair : close_pairs(model, state.placed(), 0.01)) EXPECT_EQ(pair.avoidance_mask, 0u) << method << " seed " << seed;
    }
  }
  EXPECT_GT(kept, 20);
  EXPECT_GT(replaced, 0);  // the test exercised the filter
  EXPECT_THROW(HardSafetyPolicy(nullptr, SafetyOptions{}), Error);
  EXPECT_THROW(HardSafetyPolicy(make_heuristic("minz"), SafetyOptions{0.0, 2, 3}), Error);
  EXPECT_THROW(HardSafetyPolicy(make_heuristic("minz"), SafetyOptions{0.01, 0, 3}), Error);
  EXPECT_THROW(HardSafetyPolicy(make_heuristic("minz"), SafetyOptions{0.01, 2, 0}), Error);
}

// The objects of an episode are all accounted for: packed, in the buffer, or not yet seen.
void expect_accounted(const PackingState& state, const std::string& where) {
  std::multiset<std::size_t> seen;
  for (const auto& p : state.placed()) seen.insert(p.placement.object);
  for (const auto& b : state.buffer()) seen.insert(b.object);
  for (std::size_t k = state.next_in_sequence(); k < state.sequence().size(); ++k) seen.insert(state.sequence()[k]);
  EXPECT_EQ(seen, std::multiset<std::size_t>(state.sequence().begin(), state.sequence().end())) << where;
}

// Hard safety with lookahead, on random sequences, methods, depths and widths: the metric (in
// its own pair order) never finds an avoided pair close, every object is accounted for, and the
// episode only ends when no buffered object has a safe candidate; those with an unsafe one are
// the objects set aside.
TEST(HardSafety, RandomScenesNeverBreakAPairAndAccountForEveryObject) {
  const PackingModel& model = builtin_model();
  const std::vector<std::string> methods = {"minz", "dbl", "hm", "firstfit"};
  int set_aside = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    Rng rng(Rng::derive_seed(1616, seed));
    const std::string method = methods[rng.uniform_index(methods.size())];
    const SafetyOptions options{0.01, 1 + static_cast<int>(rng.uniform_index(3)), 1 + static_cast<int>(rng.uniform_index(3))};
    const std::string where = method + " seed " + std::to_string(seed) + " depth " + std::to_string(options.lookahead_depth) +
                              " width " + std::to_string(options.lookahead_width);
    HardSafetyPolicy safe(make_heuristic(method), options);
    NoPhysics physics;
    const auto episode = run_episode(model, make_sequence(model.indices(), 60, rng), safe, physics);
    for (const auto& pair : close_pairs(model, episode.final_state.placed(), 0.01)) EXPECT_EQ(pair.avoidance_mask, 0u) << where;
    expect_accounted(episode.final_state, where);
    const auto aside = unsafe_only_slots(model, episode.final_state, 0.01);
    set_aside += static_cast<int>(aside.size());
    std::vector<Placement> candidates;
    for (std::size_t slot = 0; slot < episode.final_state.buffer().size(); ++slot) {
      generate_candidates(model, episode.final_state, episode.final_state.buffer()[slot].object, candidates);
      for (const auto& c : candidates) EXPECT_TRUE(breaks_avoidance(model, episode.final_state, c, 0.01 + 1e-5)) << where;
      EXPECT_EQ(std::find(aside.begin(), aside.end(), slot) != aside.end(), !candidates.empty()) << where;
    }
  }
  EXPECT_GT(set_aside, 0);  // the sequences ran into dead ends, so putting aside was exercised
}

// At depth 1 the search is the one-step mask: the method's best choice among the safe ones, for
// every decision of an episode. Deeper, a choice is still one of the method's safe choices.
TEST(HardSafety, LookaheadAtDepthOneEqualsTheMask) {
  const PackingModel& model = builtin_model();
  for (const int width : {1, 3}) {
    Rng rng(42);
    PackingState state(model, make_sequence(model.indices(), 40, rng));
    HardSafetyPolicy depth_one(make_heuristic("minz"), SafetyOptions{0.01, 1, width});
    HardSafetyPolicy deeper(make_heuristic("minz"), SafetyOptions{0.01, 3, width});
    auto plain = make_heuristic("minz");
    depth_one.reset(model, state);
    deeper.reset(model, state);
    plain->reset(model, state);
    std::vector<ScoredChoice> mask;
    NoPhysics physics;
    while (!state.buffer().empty()) {
      plain->rank(model, state, 8, [&](std::size_t, const Placement& p) { return is_safe_placement(model, state, p, 0.01); }, mask);
      const Decision d = depth_one.decide(model, state);
      const Decision ahead = deeper.decide(model, state);
      ASSERT_EQ(d.status == DecisionStatus::kPlace, !mask.empty());
      ASSERT_EQ(ahead.status, d.status);
      if (mask.empty()) break;
      EXPECT_EQ(d.placement, mask.front().placement);
      EXPECT_EQ(d.buffer_slot, mask.front().buffer_slot);
      if (width == 3) {
        EXPECT_TRUE(std::any_of(mask.begin(), mask.begin() + std::min<std::ptrdiff_t>(3, static_cast<std::ptrdiff_t>(mask.size())),
                                [&](const ScoredChoice& c) { return c.placement == ahead.placement; }));
      }
      physics.place(model, state, d.placement);
      state.consume(d.buffer_slot);
    }
  }
}

// The user's rules drive the metric and hard safety: a towel beside a bottle of bleach is a
// close avoidance pair only under a soft/household_chemical rule, and with "nothing on top of
// fragile" and a load limit, hard safety stacks nothing on a glass, nor over the limit.
TEST(Rules, DriveTheMetricAndHardSafety) {
  properties::Properties towel, bleach, glass;
  towel.soft = true;
  bleach.household_chemical = true;
  glass.fragile = true;
  catalog::Catalog c;
  c.add(test::box_object("towel", {0.04, 0.04, 0.02}, towel));
  c.add(test::box_object("bleach", {0.04, 0.04, 0.06}, bleach));
  c.add(test::box_object("glass", {0.06, 0.06, 0.03}, glass));
  c.add(test::box_object("brick", {0.06, 0.06, 0.03}, {}));
  const ContainerConfig container{0.1, 0.1, 0.1, 0.01};
  const PackingModel plain(c, container);
  PackingRules rules = parse_rules(nlohmann::json::parse(R"({"format": "opapack-rules", "version": 1,
      "avoid": [{"a": {"property": "soft"}, "b": {"property": "household_chemical"}}],
      "nothing_on_top_of": [{"id": "glass"}]})"), "rules.json");
  ASSERT_EQ(rules.avoid.size(), 5u);  // the four defaults and the new pair
  EXPECT_EQ(rules.avoid.back().name, "soft_household_chemical");
  const PackingModel ruled(c, container, {}, 0, {}, rules);
  EXPECT_FALSE(plain.must_avoid(0, 1));
  EXPECT_TRUE(ruled.must_avoid(0, 1));
  EXPECT_EQ(ruled.avoidance_mask(1, 0), 1u << 4);
  EXPECT_TRUE(ruled.carries_nothing(2));
  EXPECT_FALSE(ruled.carries_nothing(3));
  for (const PackingModel* model : {&plain, &ruled}) {
    PackingState state(*model, {});
    state.apply(*model, {0, 0, 0, 0, 0.0f});
    state.apply(*model, {1, 0, 4, 0, 0.0f});  // touching the towel
    EpisodeResult episode{state, {}, {}, {}, 0, 0, std::nullopt, false};
    EXPECT_EQ(compute_metrics(*model, episode).avoidance_ok, model == &plain);
  }
  // Hard safety under the rules: the brick may go on the floor beside the glass, never on it.
  PackingState state(ruled, {2, 3, 3, 3, 3}, 5);
  state.apply(ruled, {2, 0, 0, 0, 0.0f});
  state.remove_from_buffer(0);
  const auto on_glass = Placement{3, 0, 0, 0, 0.03f};
  ASSERT_TRUE(state.is_valid(ruled, on_glass));
  EXPECT_FALSE(is_safe_placement(ruled, state, on_glass, 0.01));
  EXPECT_TRUE(is_safe_placement(plain, state, on_glass, 0.01));
  // A load limit: the brick (6 x 6 x 3 cm at density level 2) is too heavy for a 0.01 kg limit.
  PackingRules limit = default_rules();
  limit.max_fragile_load_kg = 0.01;
  const PackingModel limited(c, container, {}, 0, {}, limit);
  EXPECT_FALSE(is_safe_placement(limited, state, on_glass, 0.01));
  limit.max_fragile_load_kg = 100.0;
  const PackingModel generous(c, container, {}, 0, {}, limit);
  EXPECT_TRUE(is_safe_placement(generous, state, on_glass, 0.01));
  HardSafetyPolicy safe(make_heuristic("minz"), SafetyOptions{0.01, 2, 3});
  NoPhysics physics;
  const auto episode = run_episode(ruled, {2, 3, 3, 3}, safe, physics, EpisodeConfig{1});
  const auto graph = scene_support_graph(ruled, episode.final_state.placed(), 0.001);
  EXPECT_EQ(graph.load_kg[0], 0.0);  // the glass, placed first, carries nothing
  EXPECT_GE(episode.final_state.placed().size(), 2u);
}

// With a predictor, hard safety makes no choice whose predicted settled scene brings an avoided
// pair close, however safe its plan: here every new object is predicted to slide onto the
// first object packed, so the towel is never put by the knife, the brick goes instead, and the
// towel is set aside.
TEST(HardSafety, ChoicesThatSettleIntoAnAvoidedObjectAreNotMade) {
  struct SlidesOntoTheFirst final : Simulator {
    std::string name() const override { return "slides"; }
    void reset(const PackingModel&, const PackingState&) override {}
    StepOutcome place(const PackingModel& model, PackingState& state, const Placement& p) override {
      state.apply(model, p);
      return {};
    }
    std::optional<std::vector<double>> contact_loads(const PackingModel&, const PackingState&) override { return std::nullopt; }
    bool predict(const PackingModel& model, const PackingState& state, const Placement& p, PackingState& predicted) override {
      predicted = state;
      predicted.apply(model, p);
      if (predicted.placed().size() > 1) predicted.placed_mutable().back().pose = predicted.placed().front().pose;
      return true;
    }
  };
  properties::Properties knife, towel;
  knife.sharp = true;
  towel.soft = true;
  catalog::Catalog c;
  c.add(test::box_object("knife", {0.03, 0.03, 0.01}, knife));
  c.add(test::box_object("towel", {0.03, 0.03, 0.02}, towel));
  c.add(test::box_object("brick", {0.03, 0.03, 0.03}, {}));
  const PackingModel model(c, ContainerConfig{0.1, 0.1, 0.1, 0.01});
  for (const bool predicting : {false, true}) {
    PackingState state(model, {1, 2}, 2);
    state.apply(model, {0, 0, 0, 0, 0.0f});
    HardSafetyPolicy safe(make_heuristic("minz"), SafetyOptions{}, predicting ? std::make_unique<SlidesOntoTheFirst>() : nullptr);
    safe.reset(model, state);
    const Decision d = safe.decide(model, state);
    ASSERT_EQ(d.status, DecisionStatus::kPlace) << (predicting ? "with" : "without") << " a predictor";
    EXPECT_EQ(d.placement.object, predicting ? 2u : 1u);  // without a predictor the towel goes, far from the knife
    if (!predicting) continue;
    state.apply(model, d.placement);
    state.consume(d.buffer_slot);
    EXPECT_EQ(safe.decide(model, state).status, DecisionStatus::kNoPlacement);
    EXPECT_EQ(unsafe_only_slots(model, state, 0.01).size(), 0u);  // its plan had safe places: the prediction set it aside
  }
}

// A rules file with a mistake is a one-line error naming the file, the field and the value.
TEST(Rules, BadFilesNameTheFieldAndValue) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_rules(nlohmann::json::parse(text), "my_rules.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = R"({"format": "opapack-rules", "version": 1, )";
  EXPECT_EQ(error_of(head + R"("avoid": [{"a": {"property": "sofft"}, "b": {"property": "edible"}}]})"),
            "my_rules.json: field 'avoid[0].a.property': unknown property 'sofft' (known: soft, sharp, fragile, medicine, "
            "edible, household_chemical, ignition, flammable)");
  EXPECT_NE(error_of(head + R"("avoid": [{"a": {"property": "soft"}}]})").find("field 'avoid[0]'"), std::string::npos);
  EXPECT_NE(error_of(head + R"("avoid": [{"a": {"colour": "red"}, "b": {"id": "x"}}]})").find("unknown selector 'colour'"),
            std::string::npos);
  EXPECT_EQ(error_of(head + R"("max_fragile_load_kg": -1})"),
            "my_rules.json: field 'max_fragile_load_kg' must be a number >= 0 (kg), not -1");
  EXPECT_NE(error_of(R"({"format": "opapack-rules", "version": 2})").find("field 'version' is 2"), std::string::npos);
  EXPECT_NE(error_of(head + R"("avoids": []})").find("unknown field 'avoids'"), std::string::npos);
  EXPECT_NE(error_of(head + R"("nothing_on_top_of": [{"id": ""}]})").find("nothing_on_top_of[0].id"), std::string::npos);
  // The file format reads back to the same rules.
  PackingRules rules = default_rules();
  rules.max_fragile_load_kg = 1.5;
  rules.nothing_on_top_of.push_back({ObjectSelector::Kind::kCategory, "egg_box"});
  const PackingRules back = parse_rules(rules_json(rules), "round trip");
  ASSERT_EQ(back.avoid.size(), rules.avoid.size());
  for (std::size_t r = 0; r < rules.avoid.size(); ++r) {
    EXPECT_EQ(back.avoid[r].a, rules.avoid[r].a);
    EXPECT_EQ(back.avoid[r].b, rules.avoid[r].b);
  }
  EXPECT_EQ(back.max_fragile_load_kg, rules.max_fragile_load_kg);
  EXPECT_EQ(back.nothing_on_top_of, rules.nothing_on_top_of);
}

// Several boxes never lose or duplicate an object: every object of the sequence is packed in
// exactly one box, left in the buffer or not reached; a new box opens only when no open box
// had a place; with hard safety every box keeps every pair apart; `auto` packs everything.
TEST(Boxes, EveryObjectInExactlyOneBoxAndAutoPacksAll) {
  const PackingModel& model = builtin_model();
  for (const auto assignment : {BoxAssignment::kFirstBox, BoxAssignment::kHungarian}) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      Rng rng(Rng::derive_seed(1717, seed));
      const auto sequence = make_sequence(model.indices(), 80, rng);
      for (const std::size_t max_boxes : {std::size_t{1}, std::size_t{2}, std::size_t{0}}) {
        BoxesConfig config;
        config.max_boxes = max_boxes;
        config.open_when_needed = max_boxes == 0;
        config.assignment = assignment;
        const auto result = run_boxes(
            model, sequence, [] { return std::make_unique<HardSafetyPolicy>(make_heuristic("minz"), SafetyOptions{}); },
            [] { return std::make_unique<NoPhysics>(); }, config);
        const std::string where = "seed " + std::to_string(seed) + " boxes " + std::to_string(max_boxes);
        std::multiset<std::size_t> seen(result.left_in_buffer.begin(), result.left_in_buffer.end());
        for (const auto& box : result.boxes) {
          for (const auto& p : box.final_state.placed()) seen.insert(p.placement.object);
          for (const auto& pair : close_pairs(model, box.final_state.placed(), 0.01)) EXPECT_EQ(pair.avoidance_mask, 0u) << where;
          EXPECT_FALSE(box.final_state.placed().empty()) << where;  // no box opens to stay empty
        }
        for (std::size_t k = sequence.size() - result.not_reached; k < sequence.size(); ++k) seen.insert(sequence[k]);
        EXPECT_EQ(seen, std::multiset<std::size_t>(sequence.begin(), sequence.end())) << where;
        if (max_boxes > 0) {
          EXPECT_LE(result.boxes.size(), max_boxes) << where;
        }
        if (max_boxes == 0) {
          EXPECT_TRUE(result.left_in_buffer.empty()) << where;
          EXPECT_EQ(result.not_reached, 0u) << where;
          EXPECT_GT(result.boxes.size(), 1u) << where;
        }
        const auto m = compute_box_metrics(model, result);
        EXPECT_EQ(m.boxes_used, static_cast<int>(result.boxes.size()));
        EXPECT_EQ(m.boxes.size(), result.boxes.size());
        EXPECT_TRUE(m.avoidance_ok) << where;
        EXPECT_EQ(std::isnan(m.compactness_closed), result.boxes.size() < 2) << where;
      }
    }
  }
  // One box through run_boxes packs what run_episode packs.
  Rng rng(5);
  const auto sequence = make_sequence(model.indices(), 60, rng);
  auto policy = make_heuristic("hm");
  NoPhysics physics;
  const auto single = run_episode(model, sequence, *policy, physics);
  const auto boxed = run_boxes(model, sequence, [] { return make_heuristic("hm"); }, [] { return std::make_unique<NoPhysics>(); }, {});
  ASSERT_EQ(boxed.boxes.size(), 1u);
  EXPECT_EQ(boxed.boxes[0].placements, single.placements);
}

// The Hungarian assignment against brute force over every one-to-one assignment, on random
// score matrices with forbidden (-infinity) entries, both wider and taller than square.
TEST(Boxes, HungarianAssignmentMatchesBruteForce) {
  Rng rng(99);
  const double forbidden = -std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t rows = 1 + rng.uniform_index(5), cols = 1 + rng.uniform_index(4);
    std::vector<double> scores(rows * cols);
    for (auto& s : scores) s = rng.uniform_index(5) == 0 ? forbidden : rng.uniform(-3.0, 3.0);
    // Brute force: each row takes a distinct column or none, never a -infinity pair; the most
    // pairs first, then the highest sum.
    std::pair<int, double> best{0, 0.0};
    const std::function<void(std::size_t, int, double, unsigned)> search = [&](std::size_t row, int pairs, double total, unsigned used) {
      if (row == rows) {
        if (pairs > best.first || (pairs == best.first && total > best.second)) best = {pairs, total};
        return;
      }
      search(row + 1, pairs, total, used);
      for (std::size_t c = 0; c < cols; ++c) {
        if ((used >> c) & 1u || !std::isfinite(scores[row * cols + c])) continue;
        search(row + 1, pairs + 1, total + scores[row * cols + c], used | (1u << c));
      }
    };
    search(0, 0, 0.0, 0u);
    const auto got = max_score_assignment(scores, rows, cols);
    double total = 0;
    int pairs = 0;
    std::set<int> columns;
    for (std::size_t r = 0; r < rows; ++r) {
      if (got[r] < 0) continue;
      EXPECT_TRUE(columns.insert(got[r]).second) << "trial " << trial;
      EXPECT_TRUE(std::isfinite(scores[r * cols + static_cast<std::size_t>(got[r])])) << "trial " << trial;
      total += scores[r * cols + static_cast<std::size_t>(got[r])];
      ++pairs;
    }
    EXPECT_EQ(pairs, best.first) << "trial " << trial;
    EXPECT_NEAR(total, best.second, 1e-9) << "trial " << trial;
  }
}

// On real packings, the close-pair test agrees with brute force over dense surface samples
// wherever the sampled distance is clearly on one side of d_close.
TEST(Metrics, ClosePairsMatchBruteForceSamples) {
  const PackingModel& model = builtin_model();
  Rng rng(5);
  auto policy = make_heuristic("minz");
  NoPhysics physics;
  const auto episode = run_episode(model, make_sequence(model.indices(), 30, rng), *policy, physics);
  const auto& placed = episode.final_state.placed();
  const auto fast = close_pairs(model, placed, 0.01);
  std::set<std::pair<int, int>> close;
  for (const auto& p : fast) close.insert({p.a, p.b});
  std::vector<std::vector<Vector3d>> samples;
  for (const auto& p : placed) {
    const auto& object = *model.object(p.placement.object).object;
    std::vector<const geometry::TriangleMesh*> parts;
    for (const auto& part : object.convex_parts) parts.push_back(&part);
    auto points = geometry::sample_surface(parts, 1500, rng);
    for (auto& q : points) q = p.pose * q;
    samples.push_back(std::move(points));
  }
  int checked = 0;
  for (std::size_t a = 0; a < placed.size(); ++a) {
    for (std::size_t b = a + 1; b < placed.size(); ++b) {
      double d2 = std::numeric_limits<double>::infinity();
      for (const auto& p : samples[a]) {
        for (const auto& q : samples[b]) d2 = std::min(d2, (p - q).squaredNorm());
      }
      const double d = std::sqrt(d2);
      const bool is_close = close.count({static_cast<int>(a), static_cast<int>(b)}) != 0;
      if (d < 0.01 - 1e-9) {
        EXPECT_TRUE(is_close) << a << "," << b << " sampled " << d;  // samples lie on the surfaces
        ++checked;
      } else if (d > 0.018) {
        EXPECT_FALSE(is_close) << a << "," << b << " sampled " << d;  // 8 mm sampling slack
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Container, ValidationNamesTheValue) {
  ContainerConfig c;
  c.width_m = -0.3;
  try {
    c.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("container width -0.3"), std::string::npos) << e.what();
  }
  c = ContainerConfig{};
  c.cell_m = 0.5;
  EXPECT_THROW(c.validate(), Error);
  c = ContainerConfig{};
  c.z_step_m = c.height_m / kMaxLevels;  // the finest step allowed
  EXPECT_NO_THROW(c.validate());
  c.z_step_m = 1e-7;
  try {
    c.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("container z step 1e-07 m gives more than 4096 level sets in a height of 0.3 m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace opapack::packing

namespace opapack::packing {
namespace {

TEST(PropertyMaps, FragilityAndAvoidanceHeights) {
  properties::Properties glass, knife, bread;
  glass.fragile = true;
  knife.sharp = true;
  bread.soft = true;
  catalog::Catalog c;
  c.add(test::box_object("glass", {0.02, 0.02, 0.05}, glass));
  c.add(test::box_object("knife", {0.03, 0.02, 0.01}, knife));
  c.add(test::box_object("bread", {0.03, 0.03, 0.03}, bread));
  c.add(test::box_object("plain", {0.03, 0.03, 0.03}, {}));
  const PackingModel model(c, ContainerConfig{0.1, 0.1, 0.1, 0.01});
  PackingState state(model, {});
  const int og = find_orientation(model, 0, 2, 2, 0.05), ok = find_orientation(model, 1, 3, 2, 0.01);
  ASSERT_GE(og, 0);
  ASSERT_GE(ok, 0);
  state.apply(model, {0, og, 0, 0, 0.0f});
  state.apply(model, {1, ok, 5, 5, 0.0f});
  const auto footprints = scene_footprints(model, state.placed());
  const auto hg = fragility_heightmap(model, state.placed(), footprints);
  const auto hd = avoidance_heightmap(model, state.placed(), footprints, 2);  // for the bread
  const int ny = model.config().ny();
  EXPECT_NEAR(hg[0], 0.05, 1e-6);
  EXPECT_NEAR(hg[static_cast<std::size_t>(1 * ny + 1)], 0.05, 1e-6);
  EXPECT_EQ(hg[static_cast<std::size_t>(5 * ny + 5)], 0.0f);
  EXPECT_NEAR(hd[static_cast<std::size_t>(5 * ny + 5)], 0.01, 1e-6);  // the knife, for a soft candidate
  EXPECT_EQ(hd[0], 0.0f);                                              // the glass is no threat to bread
  EXPECT_EQ(avoidance_heightmap(model, state.placed(), footprints, 3), std::vector<float>(model.config().cells(), 0.0f));
}

}  // namespace
}  // namespace opapack::packing

namespace opapack::packing {
namespace {

// A scene given by poses is the state its placements make: same placements, same heightmap.
TEST(Scene, PosesOfPlacementsGiveThePlacedState) {
  const auto catalog = boxes({{0.04, 0.04, 0.02}, {0.06, 0.03, 0.05}});
  const PackingModel model(catalog, ContainerConfig{0.20, 0.20, 0.20, 0.01});
  PackingState applied(model, {}, 0);
  const Placement a{0, find_orientation(model, 0, 4, 4, 0.02), 2, 3, 0.0f};
  applied.apply(model, a);
  const Placement b{1, find_orientation(model, 1, 6, 3, 0.05), 1, 4, 0.02f};
  ASSERT_GE(a.orientation, 0);
  ASSERT_GE(b.orientation, 0);
  applied.apply(model, b);
  const PackingState scene = state_from_scene(model, {{0, placement_pose(model, a)}, {1, placement_pose(model, b)}}, {0, 1});
  ASSERT_EQ(scene.placed().size(), 2u);
  EXPECT_EQ(scene.placed()[0].placement, a);
  EXPECT_EQ(scene.placed()[1].placement, b);
  EXPECT_FALSE(scene.placed()[1].settled_maps);  // on its placement: planned maps
  EXPECT_EQ(scene.heightmap(), applied.heightmap());
  ASSERT_EQ(scene.buffer().size(), 2u);
  EXPECT_EQ(scene.buffer()[1].object, 1u);
}

// A box turned 45 degrees about z at the middle of the floor covers its rotated footprint.
TEST(Scene, AnOffGridPoseKeepsItsOwnMaps) {
  const auto catalog = boxes({{0.04, 0.04, 0.02}});
  const PackingModel model(catalog, ContainerConfig{0.20, 0.20, 0.20, 0.01});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Vector3d(0.10, 0.10, 0.0));
  pose.rotate(Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ()));
  pose.translate(Vector3d(-0.02, -0.02, 0.0));  // the box's centre on (0.10, 0.10)
  const PackingState scene = state_from_scene(model, {{0, pose}}, {0});
  ASSERT_TRUE(scene.placed()[0].settled_maps);
  const auto& hc = scene.heightmap();
  const auto at = [&](double x, double y) { return hc[static_cast<std::size_t>(x / 0.01) * 20 + static_cast<std::size_t>(y / 0.01)]; };
  EXPECT_NEAR(at(0.105, 0.105), 0.02f, 1e-6);  // under the centre
  EXPECT_NEAR(at(0.125, 0.105), 0.02f, 1e-6);  // a corner reaches 2.8 cm out along x
  EXPECT_NEAR(at(0.125, 0.125), 0.0f, 1e-6);   // the diagonal reaches only 1.4 cm
  EXPECT_NEAR(at(0.035, 0.035), 0.0f, 1e-6);
  EXPECT_EQ(scene_heightmap(model, scene.placed()), hc);
}

}  // namespace
}  // namespace opapack::packing
