// learning::Environment: steps, rewards, the flat candidate set and its errors, on boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/learning/environment.hpp"
#include "opapack/packing/property_maps.hpp"
#include "opapack/packing/metrics.hpp"
#include "test_support.hpp"

namespace opapack::learning {
namespace {

struct Boxes {
  catalog::Catalog catalog;
  std::shared_ptr<const packing::PackingModel> model;
  explicit Boxes(const std::vector<Eigen::Vector3d>& sizes, double side_m = 0.10, double height_m = 0.10) {
    for (std::size_t i = 0; i < sizes.size(); ++i) catalog.add(test::box_object("box" + std::to_string(i), sizes[i]));
    packing::ContainerConfig c;
    c.width_m = c.length_m = side_m;
    c.height_m = height_m;
    model = std::make_shared<const packing::PackingModel>(catalog, c, std::vector<std::size_t>{}, 1);
  }
  Environment environment(std::size_t buffer = 10) const {
    EnvironmentOptions options;
    options.buffer_size = buffer;
    return Environment(model, std::make_unique<packing::NoPhysics>(), options);
  }
  // The orientation that stands the box on its largest face, unrotated.
  int flat(std::size_t index) const {
    const auto& om = model->object(index);
    for (std::size_t o = 0; o < om.orientations.size(); ++o) {
      const float height = static_cast<float>(catalog.objects()[index].mesh.bounds().extents().z());
      if (std::abs(om.orientations[o].maps.height_m - height) < 1e-6f && om.orientations[o].yaw == 0) return static_cast<int>(o);
    }
    return -1;
  }
};

TEST(Environment, ABoxOnABoxEarnsItsVolumeShareAndRaisesTheHeightmap) {
  const Boxes b({{0.04, 0.04, 0.02}, {0.04, 0.04, 0.03}});
  Environment env = b.environment();
  env.reset({0, 1});
  ASSERT_FALSE(env.terminated());
  const auto first = env.step(0, b.flat(0), 0, 0);
  EXPECT_NEAR(first.reward.compactness, 10.0 * 0.04 * 0.04 * 0.02 / 0.001, 1e-9);
  EXPECT_NEAR(first.reward.total(), first.reward.compactness, 1e-12);
  EXPECT_FALSE(first.terminated);
  // The second box is now slot 0; on the first one it stands at z = 2 cm.
  const auto second = env.step(0, b.flat(1), 0, 0);
  EXPECT_FLOAT_EQ(env.state().placed()[1].placement.z_m, 0.02f);
  EXPECT_NEAR(env.state().heightmap()[0], 0.05, 1e-6);
  EXPECT_NEAR(env.state().heightmap()[static_cast<std::size_t>(4 * env.state().ny() + 4)], 0.0, 1e-9);  // beside the stack
  EXPECT_TRUE(second.terminated);  // the sequence is packed
  EXPECT_EQ(env.steps(), 2u);
  EXPECT_EQ(env.candidates().size(), 0u);
}

TEST(Environment, CandidatesAreEverySlotsObserverCandidatesInBufferOrder) {
  const Boxes b({{0.04, 0.03, 0.02}, {0.05, 0.02, 0.02}, {0.03, 0.03, 0.04}, {0.02, 0.02, 0.06}});
  Environment env = b.environment(3);
  Rng rng(5);
  env.reset({0, 1, 2, 3, 0, 1, 2, 3});
  for (int step = 0; step < 3 && !env.terminated(); ++step) env.step(rng.uniform_index(env.candidates().size()));
  ASSERT_FALSE(env.terminated());

  // The reference: an observer of its own over the same state, slot by slot.
  const ObjectTable table = build_object_table(*b.model, 32);
  Observer observer(*b.model, table);
  observer.reset(env.state());
  BufferObservation observation;
  observer.observe(env.state(), observation);
  CandidateSet expected;
  CandidateFeatures expected_features;
  for (std::size_t slot = 0; slot < observation.count; ++slot) {
    if (!observation.fits[slot]) continue;
    CandidateObservation c;
    observer.observe_candidates(env.state(), observation, slot, c);
    expected.slots.insert(expected.slots.end(), c.placements.size(), slot);
    expected.placements.insert(expected.placements.end(), c.placements.begin(), c.placements.end());
    expected_features.pose.insert(expected_features.pose.end(), c.pose.begin(), c.pose.end());
    expected_features.place.insert(expected_features.place.end(), c.place.begin(), c.place.end());
  }
  EXPECT_EQ(env.candidates().slots, expected.slots);
  EXPECT_EQ(env.candidates().placements, expected.placements);
  EXPECT_EQ(env.candidate_features().pose, expected_features.pose);
  EXPECT_EQ(env.candidate_features().place, expected_features.place);
  EXPECT_EQ(env.observation().maps, observation.maps);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(env.candidates().find(expected.slots[i], expected.placements[i]), i);
}

TEST(Environment, TheSameSequenceAndActionsGiveTheSameEpisodeToTheByte) {
  const Boxes b({{0.04, 0.03, 0.02}, {0.05, 0.02, 0.02}, {0.03, 0.03, 0.04}});
  std::vector<std::vector<float>> maps[2];
  std::vector<double> rewards[2];
  for (int run = 0; run < 2; ++run) {
    Environment env = b.environment(2);
    Rng rng(11);
    env.reset({0, 1, 2, 2, 1, 0, 0, 1, 2});
    while (!env.terminated()) {
      rewards[run].push_back(env.step(rng.uniform_index(env.candidates().size())).reward.total());
      maps[run].push_back(env.observation().maps);
    }
  }
  EXPECT_EQ(rewards[0], rewards[1]);
  EXPECT_EQ(maps[0], maps[1]);
  EXPECT_GE(rewards[0].size(), 3u);
}

// Each slot's H_D^b is packing's reference map for its object, also where several buffered
// objects share a class (the environment makes one map per class and copies it).
TEST(Environment, EverySlotsAvoidanceMapIsThePackingReference) {
  catalog::Catalog catalog;
  catalog.add(test::box_object("knife", {0.03, 0.02, 0.02}, test::with_flags({properties::Flag::kSharp})));
  catalog.add(test::box_object("towel", {0.03, 0.03, 0.01}, test::with_flags({properties::Flag::kSoft})));
  catalog.add(test::box_object("bread", {0.04, 0.03, 0.03}, test::with_flags({properties::Flag::kEdible})));
  catalog.add(test::box_object("bleach", {0.02, 0.02, 0.05}, test::with_flags({properties::Flag::kHouseholdChemical})));
  catalog.add(test::box_object("block", {0.03, 0.03, 0.03}));
  packing::ContainerConfig c;
  c.width_m = c.length_m = c.height_m = 0.12;
  const auto model = std::make_shared<const packing::PackingModel>(catalog, c, std::vector<std::size_t>{}, 1);
  EnvironmentOptions options;
  options.buffer_size = 6;
  Environment env(model, std::make_unique<packing::NoPhysics>(), options);
  env.reset({0, 3, 1, 1, 2, 2, 4, 3, 0, 1, 2, 2, 1, 3, 4, 0});
  Rng rng(3);
  const std::size_t cells = c.cells();
  int checked_shared = 0;
  for (int step = 0; step < 8 && !env.terminated(); ++step) {
    env.step(rng.uniform_index(env.candidates().size()));
    const auto& state = env.state();
    const auto footprints = packing::scene_footprints(*model, state.placed());
    ASSERT_EQ(env.avoidance().size(), options.buffer_size * cells);
    for (std::size_t slot = 0; slot < options.buffer_size; ++slot) {
      const float* map = env.avoidance().data() + slot * cells;
      if (slot >= state.buffer().size()) {
        EXPECT_TRUE(std::all_of(map, map + cells, [](float v) { return v == 0.0f; })) << "empty slot " << slot;
        continue;
      }
      const std::size_t object = state.buffer()[slot].object;
      const auto reference = packing::avoidance_heightmap(*model, state.placed(), footprints, object);
      for (std::size_t k = 0; k < cells; ++k) ASSERT_NEAR(map[k], static_cast<double>(reference[k]) / c.height_m, 1e-6) << "slot " << slot << " cell " << k;
      for (std::size_t other = 0; other < slot; ++other) checked_shared += state.buffer()[other].object == object ? 1 : 0;
    }
  }
  EXPECT_GT(checked_shared, 0);  // some steps had two buffered objects of one class
}

void expect_usage_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one with '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Environment, BadActionsAreUsageErrorsNamingTheValue) {
  const Boxes b({{0.04, 0.04, 0.02}, {0.04, 0.04, 0.09}});
  Environment env = b.environment();
  expect_usage_error([&] { env.step(0); }, "reset() it before step()");
  expect_usage_error([&] { env.reset({7}); }, "catalog index 7 is not in the packing model");
  expect_usage_error([&] { env.reset({}); }, "the sequence is empty");
  env.reset({0, 1});
  expect_usage_error([&] { env.step(env.candidates().size()); }, "action " + std::to_string(env.candidates().size()) + " is outside");
  expect_usage_error([&] { env.step(5, 0, 0, 0); }, "slot 5 is outside the buffer of 2");
  expect_usage_error([&] { env.step(0, 99, 0, 0); }, "orientation 99 is outside");
  expect_usage_error([&] { env.step(0, b.flat(0), 8, 0); }, "cell (8, 0) puts the footprint of 4 x 4 cells outside the 10 x 10 grid");
  env.step(0, b.flat(0), 0, 0);
  expect_usage_error([&] { env.step(0, b.flat(1), 0, 0); }, "would stand above the lid");  // 9 cm on 2 cm in a 10 cm box
  EnvironmentOptions bad;
  bad.reward.beta = -1;
  expect_usage_error([&] { Environment(b.model, std::make_unique<packing::NoPhysics>(), bad); }, "reward weight beta");
  bad = {};
  bad.buffer_size = 0;
  expect_usage_error([&] { Environment(b.model, std::make_unique<packing::NoPhysics>(), bad); }, "buffer size 0");
}

}  // namespace
}  // namespace opapack::learning
