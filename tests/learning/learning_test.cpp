// The learning module: network shapes and dueling identities, observations, the OPA reward on
// hand-built scenes, prioritised replay, model files, deterministic inference and a tiny
// training run that must learn.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <functional>
#include <map>

#include "model_file.hpp"
#include "opa_net.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/learning/observation.hpp"
#include "opapack/packing/property_maps.hpp"
#include "opapack/learning/policy.hpp"
#include "opapack/learning/replay.hpp"
#include "opapack/learning/reward.hpp"
#include "opapack/learning/trainer.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/runner.hpp"
#include "opapack/sim/bullet_simulator.hpp"
#include "opapack/catalog/shapes.hpp"
#include "loopback_job.hpp"
#include "test_support.hpp"

namespace opapack::learning {
namespace {

using Eigen::Vector3d;

// A random batch of B states with K slots and N candidates per state (n_valid valid).
struct RandomInputs {
  ObjectBatch objects;
  PlacementBatch placements;
};

RandomInputs random_inputs(std::int64_t b, std::int64_t k, std::int64_t n, int nx, int ny, std::uint64_t seed) {
  torch::manual_seed(seed);
  RandomInputs r;
  r.objects.maps = torch::rand({b, kMaps, nx, ny});
  r.objects.points = torch::randn({b, k, 8, 3}) * 0.1;
  r.objects.props = torch::rand({b, k, kProps});
  r.objects.partners = (torch::rand({b, k, kPartnerFlagCount}) > 0.5).to(torch::kFloat);
  r.objects.summary = torch::rand({b, k, kSummary});
  r.objects.fits = torch::rand({b, k}) > 0.3;
  r.objects.fits.select(1, 0).fill_(true);  // every state has an object that fits
  r.placements.pose = torch::rand({b, n, kPose});
  r.placements.place = torch::rand({b, n, kPlace});
  r.placements.mask = torch::rand({b, n}) > 0.2;
  r.placements.mask.select(1, 0).fill_(true);
  return r;
}

RC_GTEST_PROP(OpaNet, OutputShapesForAnyBufferAndCandidateCount, ()) {
  const auto b = *rc::gen::inRange<std::int64_t>(1, 4);
  const auto k = *rc::gen::inRange<std::int64_t>(1, 11);
  const auto n = *rc::gen::inRange<std::int64_t>(1, 501);
  const int nx = *rc::gen::inRange(4, 40), ny = *rc::gen::inRange(4, 40);
  const bool props = *rc::gen::arbitrary<bool>(), maps = *rc::gen::arbitrary<bool>();
  NetConfig config;
  config.property_embedding = props;
  config.map_encoders = maps;
  OpaNet net(config, nx, ny);
  torch::NoGradGuard guard;
  const auto in = random_inputs(b, k, n, nx, ny, *rc::gen::arbitrary<std::uint32_t>());
  const auto objects = net->objects(in.objects);
  RC_ASSERT(objects.q.sizes() == torch::IntArrayRef({b, k}));
  RC_ASSERT(objects.tokens.sizes() == torch::IntArrayRef({b, k, config.hidden}));
  const auto placements = net->placements(objects.tokens.select(1, 0), in.placements);
  RC_ASSERT(placements.q.sizes() == torch::IntArrayRef({b, n}));
  RC_ASSERT(placements.value.sizes() == torch::IntArrayRef({b}));
  // Masked entries hold the masked value, valid ones are finite.
  RC_ASSERT(torch::all(objects.q.masked_select(in.objects.fits.logical_not()) == kMaskedQ).item<bool>());
  RC_ASSERT(torch::all(torch::isfinite(objects.q.masked_select(in.objects.fits))).item<bool>());
  RC_ASSERT(torch::all(placements.q.masked_select(in.placements.mask.logical_not()) == kMaskedQ).item<bool>());
}

TEST(OpaNet, RejectsInputsOfTheWrongShape) {
  OpaNet net(NetConfig{}, 8, 8);
  auto in = random_inputs(2, 3, 5, 8, 8, 1);
  in.objects.maps = torch::rand({2, kMaps, 9, 8});
  EXPECT_THROW(net->objects(in.objects), c10::Error);
  in = random_inputs(2, 3, 5, 8, 8, 1);
  in.placements.place = torch::rand({2, 5, kPlace - 1});
  torch::NoGradGuard guard;
  EXPECT_THROW(net->placements(torch::rand({2, NetConfig{}.hidden}), in.placements), c10::Error);
  EXPECT_THROW(OpaNet(NetConfig{}, 3, 8), Error);
}

TEST(OpaNet, DuelingHeadsAverageToTheirValueOverValidEntries) {
  OpaNet net(NetConfig{}, 10, 12);
  torch::NoGradGuard guard;
  const auto in = random_inputs(3, 10, 50, 10, 12, 7);
  const auto objects = net->objects(in.objects);
  const auto placements = net->placements(objects.tokens.select(1, 0), in.placements);
  for (std::int64_t i = 0; i < 3; ++i) {
    const auto object_mean = objects.q[i].masked_select(in.objects.fits[i]).mean().item<float>();
    EXPECT_NEAR(object_mean, objects.value[i].item<float>(), 1e-4);
    const auto placement_mean = placements.q[i].masked_select(in.placements.mask[i]).mean().item<float>();
    EXPECT_NEAR(placement_mean, placements.value[i].item<float>(), 1e-4);
  }
}

TEST(OpaNet, MaskedCandidatesDoNotChangeTheValidOnes) {
  OpaNet net(NetConfig{}, 8, 8);
  torch::NoGradGuard guard;
  auto in = random_inputs(1, 4, 20, 8, 8, 3);
  const auto token = torch::rand({1, NetConfig{}.hidden});
  const auto before = net->placements(token, in.placements).q;
  in.placements.place.masked_fill_(in.placements.mask.logical_not().unsqueeze(-1), 123.0);
  const auto after = net->placements(token, in.placements).q;
  EXPECT_TRUE(torch::allclose(before, after));
}

TEST(OpaNet, GeometryOnlyNetIgnoresPropertyInputs) {
  NetConfig geometry;
  geometry.property_embedding = false;
  geometry.map_encoders = false;
  OpaNet net(geometry, 8, 8);
  torch::NoGradGuard guard;
  auto in = random_inputs(2, 5, 30, 8, 8, 11);
  const auto objects = net->objects(in.objects);
  const auto before = net->placements(objects.tokens.select(1, 1), in.placements).q;
  in.objects.props = torch::rand({2, 5, kProps});
  in.objects.partners = torch::rand({2, 5, kPartnerFlagCount});
  in.objects.maps.slice(1, 1, kMaps).uniform_();
  in.placements.place.slice(2, kGeometricPlace, kPlace).uniform_();
  in.objects.summary.slice(2, kGeometricSummary, kSummary).uniform_();
  const auto objects2 = net->objects(in.objects);
  EXPECT_TRUE(torch::allclose(objects.q, objects2.q));
  EXPECT_TRUE(torch::allclose(before, net->placements(objects2.tokens.select(1, 1), in.placements).q));
}

NetConfig parts(bool property_embedding, bool map_encoders) {
  NetConfig c;
  c.property_embedding = property_embedding;
  c.map_encoders = map_encoders;
  return c;
}

// Both nets' object and placement Q-values on the same inputs, each with its own tokens.
void expect_same_q(OpaNet& a, OpaNet& b, const RandomInputs& in) {
  torch::NoGradGuard guard;
  const auto oa = a->objects(in.objects), ob = b->objects(in.objects);
  EXPECT_TRUE(torch::allclose(oa.q, ob.q, 1e-5, 1e-5));
  for (std::int64_t slot = 0; slot < in.objects.fits.size(1); ++slot) {
    EXPECT_TRUE(torch::allclose(a->placements(oa.tokens.select(1, slot), in.placements).q,
                                b->placements(ob.tokens.select(1, slot), in.placements).q, 1e-5, 1e-5))
        << "slot " << slot;
  }
}

TEST(OpaNet, InitFromASmallerNetComputesItsQValues) {
  const std::pair<NetConfig, NetConfig> ladder[] = {{parts(false, false), parts(true, true)},
                                                    {parts(false, false), parts(true, false)},
                                                    {parts(true, false), parts(true, true)},
                                                    {parts(false, true), parts(true, true)}};
  for (const auto& [from, to] : ladder) {
    torch::manual_seed(1);
    OpaNet source(from, 12, 10);
    torch::manual_seed(2);
    OpaNet target(to, 12, 10);
    const auto in = random_inputs(3, 6, 40, 12, 10, 5);
    init_from(*target, *source);
    expect_same_q(source, target, in);
    // The zeroed weights that silence the added inputs are ordinary parameters: they get gradients.
    target->zero_grad();
    const auto objects = target->objects(in.objects);
    (objects.q.masked_select(in.objects.fits).sum() +
     target->placements(objects.tokens.select(1, 0), in.placements).q.masked_select(in.placements.mask).sum())
        .backward();
    for (const auto& p : target->named_parameters()) {
      const auto silenced = p.value() == 0;
      if (!silenced.any().item<bool>() || p.value().dim() < 2) continue;
      EXPECT_TRUE((p.value().grad().masked_select(silenced) != 0).any().item<bool>()) << p.key();
    }
  }
}

TEST(OpaNet, InitFromRejectsALargerOrDifferentlyShapedNet) {
  OpaNet full(parts(true, true), 8, 8), geometry(parts(false, false), 8, 8), other_grid(parts(false, false), 8, 9);
  NetConfig wide = parts(false, false);
  wide.hidden = 32;
  OpaNet narrow(wide, 8, 8);
  for (auto* source : {&full, &other_grid, &narrow}) {
    try {
      init_from(*geometry, **source);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("cannot start a network with property embedding off"), std::string::npos) << e.what();
    }
  }
}

// --- Scenes of boxes ---------------------------------------------------------------------

struct Scene {
  catalog::Catalog catalog;
  std::unique_ptr<packing::PackingModel> model;
  std::unique_ptr<packing::PackingState> state;
  void finish(double side_m = 0.10, double height_m = 0.10) {
    packing::ContainerConfig c;
    c.width_m = c.length_m = side_m;
    c.height_m = height_m;
    model = std::make_unique<packing::PackingModel>(catalog, c, std::vector<std::size_t>{}, 1);
    std::vector<std::size_t> sequence;
    for (std::size_t i = 0; i < catalog.size(); ++i) sequence.push_back(i);
    state = std::make_unique<packing::PackingState>(*model, sequence, catalog.size());
  }
  // Places object `index` in its flat orientation (height = its z size) at cell (x, y).
  void place(std::size_t index, int x, int y) {
    const auto& om = model->object(index);
    int orientation = 0;
    for (std::size_t o = 0; o < om.orientations.size(); ++o) {
      if (std::abs(om.orientations[o].maps.height_m - static_cast<float>(catalog.objects()[index].mesh.bounds().extents().z())) < 1e-6f &&
          om.orientations[o].yaw == 0) {
        orientation = static_cast<int>(o);
        break;
      }
    }
    const auto& maps = om.orientations[static_cast<std::size_t>(orientation)].maps;
    packing::Placement p{index, orientation, x, y, packing::placement_height(state->heightmap(), state->ny(), maps, x, y)};
    ASSERT_TRUE(state->is_valid(*model, p));
    state->apply(*model, p);
  }
};

TEST(Reward, CompactnessTermIsThetaTimesTheVolumeShare) {
  Scene s;
  s.catalog.add(test::box_object("box", {0.04, 0.05, 0.02}));
  s.finish();
  s.place(0, 0, 0);
  AvoidancePairs pairs;
  const auto r = step_reward(*s.model, s.state->placed(), 0, pairs, RewardConfig{});
  EXPECT_NEAR(r.compactness, 10.0 * 0.04 * 0.05 * 0.02 / 0.001, 1e-9);
  EXPECT_EQ(r.fragile_loaded, 0);
  EXPECT_FALSE(r.avoidance_broken);
  EXPECT_NEAR(r.total(), r.compactness, 1e-12);
}

TEST(Reward, WeightOnAFragileObjectCostsLambdaTimesTheNormalisedWeight) {
  Scene s;
  s.catalog.add(test::box_object("glass", {0.04, 0.04, 0.02}, test::with_flags({properties::Flag::kFragile}, 3)));
  s.catalog.add(test::box_object("plate", {0.04, 0.04, 0.01}));  // not fragile, between
  s.catalog.add(test::box_object("steel", {0.04, 0.04, 0.02}, test::with_flags({}, 5)));
  s.finish();
  s.place(0, 0, 0);
  s.place(1, 0, 0);
  s.place(2, 0, 0);
  const RewardConfig reward;
  AvoidancePairs pairs;
  const auto r = step_reward(*s.model, s.state->placed(), 2, pairs, reward);
  EXPECT_EQ(r.fragile_loaded, 1);  // through the plate
  const double w = s.model->object(2).weight_kg / (0.001 * 1000.0);
  EXPECT_NEAR(r.fragility, 20.0 * w, 1e-9);
  EXPECT_NEAR(s.model->object(2).weight_kg, 0.04 * 0.04 * 0.02 * 7800.0, 1e-9);
  // The plate rests directly on the glass; switching lambda off removes the term.
  EXPECT_EQ(step_reward(*s.model, s.state->placed(), 1, pairs, reward).fragile_loaded, 1);
  EXPECT_EQ(step_reward(*s.model, s.state->placed(), 2, pairs, {10, 0, 0.2}).fragility, 0.0);
}

TEST(Reward, AvoidanceTermNeedsAnAvoidedObjectWithinDClose) {
  Scene s;
  s.catalog.add(test::box_object("knife", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("towel", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSoft})));
  s.catalog.add(test::box_object("towel_far", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSoft})));
  s.catalog.add(test::box_object("cup", {0.03, 0.03, 0.02}));
  s.finish();
  const RewardConfig reward;
  AvoidancePairs pairs;
  const auto step = [&](std::size_t index, int x, int y) {
    s.place(index, x, y);
    return step_reward(*s.model, s.state->placed(), s.state->placed().size() - 1, pairs, reward);
  };
  EXPECT_FALSE(step(0, 0, 0).avoidance_broken);  // knife at x 0-3 cm
  EXPECT_FALSE(step(3, 3, 0).avoidance_broken);  // cup touching the knife: no rule relates them
  const auto near = step(1, 0, 3);               // towel touching the knife along y
  EXPECT_TRUE(near.avoidance_broken);
  EXPECT_NEAR(near.avoidance, 0.2, 1e-12);
  EXPECT_FALSE(step(2, 5, 5).avoidance_broken);  // towel 2 cm from the knife diagonally and more
  EXPECT_EQ(pairs.size(), 1u);
  EXPECT_THROW(step_reward(*s.model, s.state->placed(), 4, pairs, reward), Error);
}

TEST(Reward, AStepThatPushesTwoPackedObjectsTogetherIsCharged) {
  Scene s;
  s.catalog.add(test::box_object("knife", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("towel", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSoft})));
  s.catalog.add(test::box_object("cup", {0.03, 0.03, 0.02}));
  s.finish();
  const RewardConfig reward;
  AvoidancePairs pairs;
  s.place(0, 0, 0);
  EXPECT_FALSE(step_reward(*s.model, s.state->placed(), 0, pairs, reward).avoidance_broken);
  s.place(1, 6, 0);  // 3 cm from the knife
  EXPECT_FALSE(step_reward(*s.model, s.state->placed(), 1, pairs, reward).avoidance_broken);
  // The cup lands far from both, but settling pushes the towel to 5 mm from the knife, as a
  // physics simulator records it: the step that did it is charged, once.
  s.place(2, 0, 6);
  s.state->placed_mutable()[1].pose.translation().x() -= 0.025;
  const auto pushed = step_reward(*s.model, s.state->placed(), 2, pairs, reward);
  EXPECT_TRUE(pushed.avoidance_broken);
  EXPECT_NEAR(pushed.avoidance, reward.beta, 1e-12);
  EXPECT_EQ(pairs.size(), 1u);
  // Nothing changes in the next step: no new pair, no charge.
  EXPECT_FALSE(step_reward(*s.model, s.state->placed(), 2, pairs, reward).avoidance_broken);
  // The towel falls out of the box: its pair is gone.
  s.state->placed_mutable()[1].inside = false;
  EXPECT_FALSE(step_reward(*s.model, s.state->placed(), 2, pairs, reward).avoidance_broken);
  EXPECT_EQ(pairs.size(), 0u);
}

TEST(Observation, PropertyMapsAndCandidateFeaturesSeeTheScene) {
  Scene s;
  s.catalog.add(test::box_object("knife", {0.03, 0.03, 0.02}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("egg", {0.05, 0.05, 0.03}, test::with_flags({properties::Flag::kFragile})));
  s.catalog.add(test::box_object("towel", {0.03, 0.03, 0.01}, test::with_flags({properties::Flag::kSoft})));
  s.finish();
  const ObjectTable table = build_object_table(*s.model, 8);
  Observer observer(*s.model, table);
  observer.reset(*s.state);
  s.place(0, 0, 0);
  s.place(1, 5, 5);
  s.state->consume(0);
  s.state->consume(0);
  BufferObservation o;
  observer.observe(*s.state, o);
  const int ny = s.model->config().ny();
  const std::size_t cells = s.model->config().cells();
  ASSERT_EQ(o.maps.size(), kMaps * cells);
  EXPECT_NEAR(o.maps[0], 0.02 / 0.10, 1e-6);                         // H_C over the knife
  EXPECT_NEAR(o.maps[cells + static_cast<std::size_t>(6 * ny + 6)], 0.03 / 0.10, 1e-6);        // H_G over the egg
  EXPECT_NEAR(o.maps[2 * cells + 1 * cells], 0.02 / 0.10, 1e-6);     // the sharp map over the knife
  EXPECT_EQ(o.maps[2 * cells], 0.0f);                                // no soft object packed
  // H_G and the towel's H_D^b agree with packing's reference maps (metres there, units of H here).
  const auto planned = packing::scene_footprints(*s.model, s.state->placed());
  const auto hg = packing::fragility_heightmap(*s.model, s.state->placed(), planned);
  const auto hd = packing::avoidance_heightmap(*s.model, s.state->placed(), planned, 2);
  for (std::size_t k = 0; k < cells; ++k) {
    EXPECT_NEAR(o.maps[cells + k], static_cast<double>(hg[k]) / 0.10, 1e-6) << k;
    EXPECT_NEAR(o.maps[(2 + 1) * cells + k], static_cast<double>(hd[k]) / 0.10, 1e-6) << k;  // the towel avoids only the sharp class
  }
  ASSERT_EQ(o.count, 1u);                                            // the towel
  EXPECT_EQ(o.fits[0], 1);
  EXPECT_EQ(table.partners[static_cast<std::size_t>(o.object_rows[0]) * kPartnerFlagCount + 1], 1.0f);  // towel avoids sharp
  CandidateObservation c;
  observer.observe_candidates(*s.state, o, 0, c);
  ASSERT_GT(c.size(), 0u);
  std::vector<packing::Placement> from_scratch;  // the observer reuses its offset maps: same candidates
  packing::generate_candidates(*s.model, *s.state, s.state->buffer()[0].object, from_scratch);
  EXPECT_EQ(c.placements, from_scratch);
  bool saw_near = false, saw_far = false, saw_on_fragile = false;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto& p = c.placements[i];
    const float* f = c.place.data() + i * kPlace;
    const bool next_to_knife = p.x <= 3 && p.y <= 3 && p.z_m < 0.005f;  // on the floor within one cell of the knife
    if (next_to_knife) {
      EXPECT_EQ(f[12], 1.0f) << p.x << "," << p.y;
    }
    saw_near = saw_near || f[12] == 1.0f;
    saw_far = saw_far || f[12] == 0.0f;
    if (p.x >= 5 && p.x <= 7 && p.y >= 5 && p.y <= 7 && std::abs(p.z_m - 0.03f) < 1e-5f) {
      EXPECT_NEAR(f[10], 1.0f, 1e-6);  // the towel's whole footprint rests on the egg's top
      saw_on_fragile = true;
    }
    if (p.z_m < 1e-6f) {
      EXPECT_EQ(f[10], 0.0f);
    }
    EXPECT_NEAR(f[2], p.z_m / 0.10f, 1e-6);
  }
  EXPECT_TRUE(saw_near);
  EXPECT_TRUE(saw_far);
  EXPECT_TRUE(saw_on_fragile);

  EXPECT_LT(o.summary[kGeometricSummary + 1], 1.0f);  // the spots beside the knife are not clear
  EXPECT_GT(o.summary[kGeometricSummary + 1], 0.0f);
}

// The clearance summary, brute force: every orientation and offset, the place-feature test on the
// grown footprint, against the observer's windowed maxima.
// In physics mode the next decision sees where things came to rest: a fragile, edible ball put on
// the edge of a tower rolls off, and the observation shows it on the floor in H_C, H_G and the
// edible partner map, and nothing of it where it was planned.
TEST(Observation, AnObjectThatRollsAwayIsSeenWhereItCameToRest) {
  catalog::Catalog catalog;
  catalog.add(test::box_object("cube", {0.03, 0.03, 0.03}));
  catalog::CatalogObject ball;
  ball.id = ball.name = "egg";
  ball.category = "ball";
  ball.subset = "kitchen";
  ball.source = "test";
  ball.properties = test::with_flags({properties::Flag::kFragile, properties::Flag::kEdible});
  ball.convex_parts.push_back(catalog::shapes::ellipsoid(0.02, 0.02, 0.02, Vector3d::Zero(), 10, 20));
  ball.mesh = ball.convex_parts.front();
  catalog::finalize_object(ball);
  catalog.add(ball);
  catalog.add(test::box_object("bleach", {0.03, 0.03, 0.03}, test::with_flags({properties::Flag::kHouseholdChemical})));
  packing::ContainerConfig container;
  container.width_m = container.length_m = 0.30;
  container.height_m = 0.20;
  const packing::PackingModel model(catalog, container, std::vector<std::size_t>{}, 1);
  packing::PackingState state(model, {0, 0, 0, 1, 2}, 5);
  sim::BulletSimulator simulator;
  simulator.reset(model, state);
  const auto place = [&](std::size_t object, int orientation, int x, int y) {
    const auto& maps = model.object(object).orientations[static_cast<std::size_t>(orientation)].maps;
    simulator.place(model, state, {object, orientation, x, y, packing::placement_height(state.heightmap(), state.ny(), maps, x, y)});
    state.consume(0);
  };
  for (int k = 0; k < 3; ++k) place(0, 0, 13, 13);  // a 9 cm tower over cells 13-15
  place(1, 0, 15, 15);                              // the egg overlaps its corner by one cell
  const auto& egg = state.placed()[3];
  ASSERT_NE(egg.settled_maps, nullptr);
  const Vector3d rest = egg.pose.translation();
  ASSERT_LT(rest.z(), 0.025);  // on the floor

  const ObjectTable table = build_object_table(model, 8);
  Observer observer(model, table);
  observer.reset(state);
  BufferObservation o;
  observer.observe(state, o);
  const int ny = model.config().ny();
  const std::size_t cells = model.config().cells();
  const auto cell = [&](int x, int y) { return static_cast<std::size_t>(x * ny + y); };
  const int rx = static_cast<int>(rest.x() / 0.01), ry = static_cast<int>(rest.y() / 0.01);
  const std::size_t edible = 2 + 3;  // kPartnerFlags: soft, sharp, medicine, edible, ...
  ASSERT_EQ(kPartnerFlags[3], properties::Flag::kEdible);
  for (const std::size_t map : {std::size_t{0}, std::size_t{1}, edible}) {
    EXPECT_NEAR(o.maps[map * cells + cell(rx, ry)], 0.04 / 0.20, 0.01) << "map " << map << " at the egg's rest";
  }
  // Where it was planned (cells 15-18, beyond the tower), H_G and the edible map are empty.
  for (int x = 16; x < 19; ++x) {
    for (int y = 16; y < 19; ++y) {
      if (std::abs(x - rx) <= 2 && std::abs(y - ry) <= 2) continue;
      EXPECT_EQ(o.maps[1 * cells + cell(x, y)], 0.0f) << x << "," << y;
      EXPECT_EQ(o.maps[edible * cells + cell(x, y)], 0.0f) << x << "," << y;
    }
  }
  // The observation's maps are packing's maps of the scene as it is.
  const auto hg = packing::fragility_heightmap(model, state.placed(), packing::scene_footprints(model, state.placed()));
  for (std::size_t k = 0; k < cells; ++k) ASSERT_NEAR(o.maps[cells + k], static_cast<double>(hg[k]) / 0.20, 1e-6) << k;
}

TEST(Observation, ClearanceSummaryMatchesABruteForceOverEveryOffset) {
  Scene s;
  s.catalog.add(test::box_object("knife", {0.03, 0.01, 0.02}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("scissors", {0.02, 0.02, 0.04}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("plate", {0.04, 0.03, 0.01}, test::with_flags({})));
  s.catalog.add(test::box_object("towel", {0.03, 0.02, 0.01}, test::with_flags({properties::Flag::kSoft})));
  s.catalog.add(test::box_object("sponge", {0.02, 0.01, 0.02}, test::with_flags({properties::Flag::kSoft})));
  s.finish(0.09, 0.08);
  const ObjectTable table = build_object_table(*s.model, 8);
  Observer observer(*s.model, table);
  observer.reset(*s.state);
  s.place(0, 1, 0);
  s.place(1, 6, 3);
  s.place(2, 0, 4);
  for (int i = 0; i < 3; ++i) s.state->consume(0);
  BufferObservation o;
  observer.observe(*s.state, o);
  const auto& config = s.model->config();
  const int nx = config.nx(), ny = config.ny();
  const double h = config.height_m;
  ASSERT_EQ(o.count, 2u);
  for (std::size_t slot = 0; slot < o.count; ++slot) {
    const auto& object = s.model->object(s.state->buffer()[slot].object);
    std::size_t fitting = 0, clear = 0;
    double best_clear = 1e9;
    for (std::size_t r = 0; r < object.orientations.size(); ++r) {
      const auto& maps = object.orientations[r].maps;
      for (int x = 0; x + maps.nx <= nx; ++x) {
        for (int y = 0; y + maps.ny <= ny; ++y) {
          const float z = packing::placement_height(s.state->heightmap(), ny, maps, x, y);
          if (!s.state->is_valid(*s.model, {object.catalog_index, static_cast<int>(r), x, y, z})) continue;
          ++fitting;
          bool near = false;
          for (int u = std::max(0, x - 1); u < std::min(nx, x + maps.nx + 1); ++u) {
            for (int v = std::max(0, y - 1); v < std::min(ny, y + maps.ny + 1); ++v) {
              const float sharp_top = o.maps[(2 + 1) * config.cells() + static_cast<std::size_t>(u * ny + v)];
              near = near || (sharp_top > 0.0f && sharp_top > static_cast<float>((static_cast<double>(z) - 0.01) / h));
            }
          }
          if (near) continue;
          ++clear;
          double increase = 0;
          for (const auto& cell : object.footprints[r].cells) {
            increase += static_cast<double>(z + cell.top - s.state->heightmap()[static_cast<std::size_t>((x + cell.i) * ny + y + cell.j)]);
          }
          best_clear = std::min(best_clear, increase * config.cell_m * config.cell_m / object.volume_m3 / 4.0);
        }
      }
    }
    const float* summary = o.summary.data() + slot * kSummary;
    ASSERT_GT(fitting, 0u);
    ASSERT_GT(clear, 0u);
    ASSERT_LT(clear, fitting);  // the scene has both kinds
    EXPECT_EQ(summary[kGeometricSummary], 1.0f) << slot;
    EXPECT_NEAR(summary[kGeometricSummary + 1], static_cast<double>(clear) / static_cast<double>(fitting), 1e-6) << slot;
    EXPECT_NEAR(summary[kGeometricSummary + 2], std::min(best_clear, 1.0), 1e-4) << slot;
  }
  // Off (the geometry-only nets): the columns stay zero and the rest is unchanged.
  ObserverOptions off;
  off.clearance_summary = false;
  Observer plain(*s.model, table, off);
  plain.reset(*s.state);
  BufferObservation p;
  plain.observe(*s.state, p);
  for (std::size_t slot = 0; slot < o.count; ++slot) {
    for (std::size_t k = 0; k < kSummary; ++k) {
      EXPECT_EQ(p.summary[slot * kSummary + k], k < kGeometricSummary ? o.summary[slot * kSummary + k] : 0.0f) << slot << "," << k;
    }
  }
}

TEST(Observation, ClearanceSummaryIsZeroWhenEverySpotIsNearAnAvoidedObject) {
  Scene s;
  // A 4 x 4 cm box with a knife along one side: every spot left for the towel is 0.5 cm from it
  // or on it.
  s.catalog.add(test::box_object("knife", {0.04, 0.025, 0.02}, test::with_flags({properties::Flag::kSharp})));
  s.catalog.add(test::box_object("towel", {0.02, 0.02, 0.01}, test::with_flags({properties::Flag::kSoft})));
  s.finish(0.04, 0.04);
  const ObjectTable table = build_object_table(*s.model, 8);
  Observer observer(*s.model, table);
  observer.reset(*s.state);
  s.place(0, 0, 0);
  s.state->consume(0);
  BufferObservation o;
  observer.observe(*s.state, o);
  ASSERT_EQ(o.fits[0], 1);
  EXPECT_EQ(o.summary[kGeometricSummary + 1], 0.0f);
  EXPECT_EQ(o.summary[kGeometricSummary + 2], 1.0f);
}

// --- Replay --------------------------------------------------------------------------------

TEST(Replay, SamplesInProportionToPriorityAndWeighsTheRareOnesMost) {
  PrioritizedReplay replay(4, 1.0);
  for (int i = 0; i < 4; ++i) replay.push();
  replay.update(0, 1.0 - 1e-3);
  replay.update(1, 2.0 - 1e-3);
  replay.update(2, 3.0 - 1e-3);
  replay.update(3, 4.0 - 1e-3);
  EXPECT_NEAR(replay.probability(3), 0.4, 1e-9);
  Rng rng(5);
  std::map<std::size_t, int> counts;
  std::vector<std::size_t> slots;
  std::vector<double> weights;
  for (int round = 0; round < 5000; ++round) {
    replay.sample(8, 1.0, rng, slots, weights);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      ++counts[slots[i]];
      EXPECT_LE(weights[i], 1.0 + 1e-12);
      if (slots[i] == 0) {
        EXPECT_NEAR(weights[i], 1.0, 1e-12);  // the rarest slot weighs most
      }
    }
  }
  const double total = 40000;
  for (std::size_t s = 0; s < 4; ++s) EXPECT_NEAR(counts[s] / total, static_cast<double>(s + 1) / 10.0, 0.01) << s;
}

TEST(Replay, OverwritesTheOldestAndStartsNewEntriesAtTheHighestPriority) {
  PrioritizedReplay replay(3, 0.6);
  EXPECT_EQ(replay.push(), 0u);
  EXPECT_EQ(replay.push(), 1u);
  replay.update(0, 10.0);
  EXPECT_EQ(replay.push(), 2u);
  EXPECT_EQ(replay.push(), 0u);  // wrapped
  EXPECT_EQ(replay.size(), 3u);
  EXPECT_NEAR(replay.probability(0), replay.probability(2), 1e-12);  // both at the max priority
  Rng rng(1);
  std::vector<std::size_t> slots;
  std::vector<double> weights;
  PrioritizedReplay empty(2);
  EXPECT_THROW(empty.sample(1, 0.4, rng, slots, weights), Error);
  EXPECT_THROW(PrioritizedReplay(0), Error);
  EXPECT_THROW(PrioritizedReplay(2, 1.5), Error);
}

// --- Model files, inference ------------------------------------------------------------------

TEST(ModelFile, RoundTripKeepsOutputsAndMetadata) {
  test::TempDir dir;
  NetConfig config;
  config.map_encoders = false;
  OpaNet net(config, 8, 8);
  save_model(net, {{"method", "opa-prop"}, {"command", "opapack train ..."}}, dir / "m.pt");
  auto loaded = load_model(dir / "m.pt");
  EXPECT_EQ(loaded.metadata.json.at("method"), "opa-prop");
  EXPECT_EQ(net_config_from_json(loaded.metadata.json.at("net"), "m.pt"), config);
  torch::NoGradGuard guard;
  net->eval();
  const auto in = random_inputs(2, 4, 9, 8, 8, 2);
  EXPECT_TRUE(torch::equal(net->objects(in.objects).q, loaded.net->objects(in.objects).q));
}

TEST(LearnedPolicy, FeaturesKeepTheWiderGapAModelWasTrainedFor) {
  // Trained at 1.5 cm, measured at 1 cm: the features keep showing the 1.5 cm band it learned.
  EXPECT_DOUBLE_EQ(feature_close_distance(0.015, 0.01), 0.015);
  // A run that counts wider pairs than the model was trained for widens the features with it.
  EXPECT_DOUBLE_EQ(feature_close_distance(0.01, 0.02), 0.02);
  // Models from before d_close was recorded take the run's.
  EXPECT_DOUBLE_EQ(feature_close_distance(std::nullopt, 0.01), 0.01);
}

TEST(ModelMetadata, ReadsTheFieldsThatLoadingAndPoliciesUse) {
  NetConfig net;
  net.hidden = 32;
  const nlohmann::json meta = {{"format", kModelFormat}, {"format_version", kModelFormatVersion}, {"net", to_json(net)},
                               {"grid", {{"nx", 32}, {"ny", 30}}}, {"method", "opa"}, {"close_distance_m", 0.015},
                               {"container", packing::to_json(packing::ContainerConfig{})}};
  const ModelMetadata m = parse_model_metadata(meta.dump(), "m.pt");
  EXPECT_EQ(m.net, net);
  EXPECT_EQ(m.nx, 32);
  EXPECT_EQ(m.ny, 30);
  EXPECT_EQ(m.method, "opa");
  EXPECT_EQ(m.close_distance_m, 0.015);
  ASSERT_TRUE(m.container.has_value());
  EXPECT_DOUBLE_EQ(m.container->width_m, packing::ContainerConfig{}.width_m);
  EXPECT_EQ(m.json, meta);

  nlohmann::json minimal = meta;
  for (const char* optional : {"method", "close_distance_m", "container"}) minimal.erase(optional);
  const ModelMetadata old = parse_model_metadata(minimal.dump(), "m.pt");
  EXPECT_TRUE(old.method.empty());
  EXPECT_FALSE(old.close_distance_m.has_value());
  EXPECT_FALSE(old.container.has_value());
}

TEST(ModelMetadata, BadFieldsAreInputErrorsNamingTheFieldAndValue) {
  const nlohmann::json good = {{"format", kModelFormat}, {"format_version", kModelFormatVersion}, {"net", to_json(NetConfig{})},
                               {"grid", {{"nx", 32}, {"ny", 32}}}};
  const auto refused = [&](const nlohmann::json& patch, const std::string& expected) {
    nlohmann::json meta = good;
    meta.merge_patch(patch);
    try {
      parse_model_metadata(meta.dump(), "m.pt");
      ADD_FAILURE() << "accepted " << patch.dump();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << patch.dump();
      EXPECT_NE(std::string(e.what()).find("m.pt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  // Numbers that a narrowing conversion would have wrapped into range, or cut to a whole number.
  refused({{"net", {{"points", 4294967328LL}}}}, "4294967328");
  refused({{"net", {{"hidden", 1e300}}}}, "net.hidden");
  refused({{"net", {{"points", 3.5}}}}, "net.points");
  refused({{"grid", {{"nx", 4294967328LL}}}}, "grid.nx");
  refused({{"grid", {{"ny", 0}}}}, "grid.ny");
  refused({{"grid", 7}}, "grid");
  refused({{"net", nullptr}}, "net");
  refused({{"method", 3}}, "method");
  refused({{"close_distance_m", -0.01}}, "close_distance_m");
  refused({{"close_distance_m", "1 cm"}}, "close_distance_m");
  refused({{"container", {{"width_m", "wide"}}}}, "m.pt");
  refused({{"format_version", 2}}, "format_version 2");
  refused({{"format", "other"}}, "format");
  try {
    parse_model_metadata("{\"format\": ", "m.pt");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
  }
}

TEST(ModelFile, BadFilesAreInputErrorsNamingTheFile) {
  test::TempDir dir;
  test::write_file(dir / "junk.pt", "not a model");
  try {
    load_model(dir / "junk.pt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("junk.pt"), std::string::npos);
  }
  EXPECT_THROW(load_model(dir / "missing.pt"), Error);
  EXPECT_THROW(load_policy(dir / "missing.pt", "opa"), Error);

  // Weights of one layout under metadata of another (as a model from an older opapack): an input
  // error naming the parameter, not a failure inside the first forward pass.
  NetConfig narrow;
  narrow.hidden = 32;
  OpaNet net(narrow, 8, 8);
  torch::serialize::OutputArchive archive;
  net->save(archive);
  NetConfig full;
  const nlohmann::json meta = {{"format", kModelFormat}, {"format_version", kModelFormatVersion}, {"net", to_json(full)},
                               {"grid", {{"nx", 8}, {"ny", 8}}}};
  archive.write("opapack_metadata", c10::IValue(meta.dump()));
  archive.save_to((dir / "old.pt").string());
  try {
    load_model(dir / "old.pt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("old.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("parameter '"), std::string::npos) << e.what();
  }
}

// --- Training ----------------------------------------------------------------------------

// One object fits in the container per episode: a 5 cm cube or a 3 cm one in a 6 cm box. The
// reward is the packed volume, so the only thing to learn is to pick the big cube.
struct TinyProblem {
  catalog::Catalog catalog;
  TrainConfig config;
  explicit TinyProblem(const std::filesystem::path& out) {
    catalog.add(test::box_object("big", {0.05, 0.05, 0.05}));
    catalog.add(test::box_object("small", {0.03, 0.03, 0.03}));
    config = make_train_config("irbpp");
    config.subset = "kitchen";
    config.out = out;
    config.container.width_m = config.container.length_m = config.container.height_m = 0.06;
    config.sequence_length = 2;
    config.buffer_size = 2;
    config.envs = 4;
    config.workers = 1;
    config.batch_size = 16;
    config.warmup = 64;
    config.replay_capacity = 2000;
    config.learning_rate = 1e-3;
    config.epsilon_decay_steps = 600;
    config.target_update = 50;
    config.max_env_steps = 1500;
    config.progress = false;
    config.seed = 3;
  }
};

// Share of sequences starting with one big and one small cube where the policy packs the big one.
double big_cube_rate(const catalog::Catalog& catalog, const TrainConfig& config, packing::Policy& policy) {
  const packing::PackingModel model(catalog, config.container, {}, 1);
  packing::NoPhysics physics;
  int big = 0, total = 0;
  for (const auto& sequence : {std::vector<std::size_t>{0, 1}, std::vector<std::size_t>{1, 0}}) {
    for (int repeat = 0; repeat < 5; ++repeat) {
      const auto episode = packing::run_episode(model, sequence, policy, physics, {2});
      big += episode.placements.front().object == 0 ? 1 : 0;
      ++total;
    }
  }
  return static_cast<double>(big) / total;
}

TEST(Training, LearnsToPackTheBigCube) {
  test::TempDir dir;
  TinyProblem tiny(dir.path());
  const auto summary = train(tiny.catalog, tiny.config);
  EXPECT_GE(summary.env_steps, 1500u);
  EXPECT_GT(summary.learn_steps, 100u);
  auto policy = load_policy(dir / "model.pt", "irbpp");
  EXPECT_EQ(big_cube_rate(tiny.catalog, tiny.config, *policy), 1.0);
  for (const double bad : {0.0, -0.01, std::nan("")}) {
    try {
      load_policy(dir / "model.pt", "irbpp", bad);
      ADD_FAILURE() << "close distance " << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find("close distance"), std::string::npos) << e.what();
    }
  }
  // The curve was written: a header and at least one row with the step counts.
  const auto csv = test::read_file(dir / "metrics.csv");
  EXPECT_EQ(csv.rfind("elapsed_s,env_steps,learn_steps", 0), 0u);
  EXPECT_GE(std::count(csv.begin(), csv.end(), '\n'), 2);
  // A second run into the same folder without --resume would lose it.
  EXPECT_THROW(train(tiny.catalog, tiny.config), Error);
}

TEST(Training, RunsWithPhysics) {
  test::TempDir dir;
  TinyProblem tiny(dir.path());
  tiny.config.physics = "bullet";
  tiny.config.max_env_steps = 80;
  const auto summary = train(tiny.catalog, tiny.config);
  EXPECT_GE(summary.env_steps, 80u);
  EXPECT_GT(summary.learn_steps, 0u);
  // One cube per episode, resting on the floor: every episode earns its cube's volume.
  EXPECT_GT(summary.recent_compactness, 0.1);
  EXPECT_EQ(summary.recent_avoidance_ok, 1.0);
}

TEST(Training, SameSeedSameModel) {
  test::TempDir a, b;
  TinyProblem first(a.path()), second(b.path());
  first.config.max_env_steps = second.config.max_env_steps = 300;
  train(first.catalog, first.config);
  train(second.catalog, second.config);
  auto ma = load_model(a / "model.pt"), mb = load_model(b / "model.pt");
  const auto pa = ma.net->parameters(), pb = mb.net->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;
}

// Two ranks on loopback, data-parallel: one model, written by rank 0 only, the same for the same
// seed and world; the job's counts are the sum of its ranks'.
TEST(Training, TwoRanksTrainOneModelTheSameForTheSameSeed) {
  const auto train_job = [](const std::filesystem::path& out0, const std::filesystem::path& out1) {
    std::vector<TrainSummary> summaries(2);
    test::run_loopback_job(2, 60, [&](std::size_t rank, Communicator& job) {
      TinyProblem tiny(rank == 0 ? out0 : out1);
      tiny.config.max_env_steps = 400;
      tiny.config.communicator = &job;
      summaries[rank] = train(tiny.catalog, tiny.config);
    });
    return summaries;
  };
  test::TempDir a0, a1, b0, b1;
  const auto first = train_job(a0.path(), a1.path());
  train_job(b0.path(), b1.path());
  EXPECT_EQ(first[0].env_steps, 400u);
  EXPECT_EQ(first[1].env_steps, 400u);
  EXPECT_GT(first[0].learn_steps, 0u);
  EXPECT_EQ(first[0].learn_steps, first[1].learn_steps);
  EXPECT_EQ(first[0].episodes, first[1].episodes);
  EXPECT_TRUE(std::filesystem::is_empty(a1.path()));
  const auto record = nlohmann::json::parse(test::read_file(a0 / "train.json"));
  EXPECT_EQ(record["env_steps"], 400);
  EXPECT_EQ(record["machine"]["ranks"], 2);
  auto ma = load_model(a0 / "model.pt"), mb = load_model(b0 / "model.pt");
  const auto pa = ma.net->parameters(), pb = mb.net->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;
}

// Physics training, with a randomised world per episode and both environments' settles on two
// threads, gives the same model for the same seed, and another model for another seed.
TEST(Training, SameSeedSameModelInRandomisedPhysics) {
  test::TempDir a, b, c;
  TinyProblem first(a.path()), second(b.path()), other(c.path());
  for (TinyProblem* run : {&first, &second, &other}) {
    run->config.physics = "bullet";
    run->config.workers = 2;
    run->config.max_env_steps = 300;
    run->config.randomization.friction_min = 0.3;
    run->config.randomization.friction_max = 0.9;
    run->config.randomization.mass_scale_min = 0.8;
    run->config.randomization.mass_scale_max = 1.2;
  }
  other.config.seed = 4;
  train(first.catalog, first.config);
  train(second.catalog, second.config);
  train(other.catalog, other.config);
  auto ma = load_model(a / "model.pt"), mb = load_model(b / "model.pt"), mc = load_model(c / "model.pt");
  const auto pa = ma.net->parameters(), pb = mb.net->parameters(), pc = mc.net->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  bool differs = false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;
    differs = differs || !torch::equal(pa[i], pc[i]);
  }
  EXPECT_TRUE(differs);
  const auto recorded = nlohmann::json::parse(test::read_file(a / "train.json"));
  EXPECT_EQ(recorded["hyperparameters"]["physics_randomization"]["friction"], nlohmann::json::array({0.3, 0.9}));
  // Randomising a world that is not simulated is refused.
  test::TempDir refused;
  TinyProblem no_physics(refused.path() / "run");
  no_physics.config.randomization.friction_max = 0.9;
  EXPECT_THROW(train(no_physics.catalog, no_physics.config), Error);
}

TEST(Training, InitFromStartsFromTheGivenModelAndRecordsIt) {
  test::TempDir geometry_dir, opa_dir;
  TinyProblem geometry(geometry_dir.path());
  geometry.config.max_env_steps = 100;
  train(geometry.catalog, geometry.config);
  TinyProblem opa(opa_dir.path());
  const TrainConfig opa_method = make_train_config("opa");
  opa.config.method = opa_method.method;
  opa.config.net = opa_method.net;
  opa.config.reward = opa_method.reward;
  opa.config.max_env_steps = 8;  // below the warmup: no learning step, the weights are the start's
  opa.config.init_from = geometry_dir / "model.pt";
  const auto summary = train(opa.catalog, opa.config);
  EXPECT_EQ(summary.learn_steps, 0u);
  auto start = load_model(geometry_dir / "model.pt"), trained = load_model(opa_dir / "model.pt");
  expect_same_q(start.net, trained.net, random_inputs(2, 2, 30, 6, 6, 9));
  EXPECT_EQ(trained.metadata.json["init_from"]["path"], (geometry_dir / "model.pt").string());
  EXPECT_EQ(trained.metadata.json["init_from"]["method"], "irbpp");
  const auto train_json = nlohmann::json::parse(test::read_file(opa_dir / "train.json"));
  EXPECT_EQ(train_json["init_from"]["method"], "irbpp");

  // A start cannot be combined with a resume, and a larger net cannot start a smaller one.
  opa.config.resume = true;
  EXPECT_THROW(train(opa.catalog, opa.config), Error);
  test::TempDir back_dir;
  geometry.config.out = back_dir / "run";
  geometry.config.init_from = opa_dir / "model.pt";
  try {
    train(geometry.catalog, geometry.config);
    ADD_FAILURE() << "an opa model started an irbpp run";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("--init-from " + (opa_dir / "model.pt").string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(back_dir / "run"));  // a refused start leaves no folder
}

// Demonstrations (DQfD): a teacher that always packs the small cube, though the reward is the
// packed volume, teaches a learner that sees only its episodes to pack the small cube too; the
// same learner alone learns the big one. The taught episodes stay out of the log's means.
TEST(Training, ATeacherIsImitatedAgainstTheReward) {
  test::TempDir teacher_dir, taught_dir, again_dir;
  TinyProblem contrary(teacher_dir.path());
  contrary.config.reward.theta = -10;  // the smaller the packed volume, the better
  train(contrary.catalog, contrary.config);
  auto teacher = load_policy(teacher_dir / "model.pt", "irbpp");
  ASSERT_EQ(big_cube_rate(contrary.catalog, contrary.config, *teacher), 0.0);

  TinyProblem taught(taught_dir.path());
  taught.config.teacher = teacher_dir / "model.pt";
  taught.config.teacher_share = 1.0;
  taught.config.expert_weight = 10.0;
  const auto summary = train(taught.catalog, taught.config);
  EXPECT_EQ(summary.taught_episodes, summary.episodes);
  EXPECT_EQ(summary.recent_compactness, 0.0);  // no episode of its own to average
  auto learner = load_policy(taught_dir / "model.pt", "irbpp");
  EXPECT_EQ(big_cube_rate(taught.catalog, taught.config, *learner), 0.0);
  const auto recorded = nlohmann::json::parse(test::read_file(taught_dir / "train.json"));
  EXPECT_EQ(recorded["hyperparameters"]["teacher"]["share"], 1.0);
  EXPECT_EQ(recorded["hyperparameters"]["teacher"]["path"], (teacher_dir / "model.pt").string());

  // The taught episodes are drawn from the seed: the same run gives the same model.
  TinyProblem again(again_dir.path());
  again.config.teacher = taught.config.teacher;
  again.config.teacher_share = 1.0;
  again.config.expert_weight = 10.0;
  train(again.catalog, again.config);
  auto ma = load_model(taught_dir / "model.pt"), mb = load_model(again_dir / "model.pt");
  const auto pa = ma.net->parameters(), pb = mb.net->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;

  // DAgger: the teacher plays no episode but labels every step of the learner's own, and the
  // learner follows the labels against the reward (untaught, it packs the big cube: the test above).
  test::TempDir labelled_dir;
  TinyProblem labelled(labelled_dir.path());
  labelled.config.teacher = teacher_dir / "model.pt";
  labelled.config.teacher_share = 0.0;
  labelled.config.teacher_labels = true;
  labelled.config.expert_weight = 10.0;
  const auto labelled_summary = train(labelled.catalog, labelled.config);
  EXPECT_EQ(labelled_summary.taught_episodes, 0u);
  EXPECT_GT(labelled_summary.recent_compactness, 0.0);  // its own episodes
  EXPECT_EQ(labelled_summary.labelled_steps, labelled_summary.env_steps);  // the teacher has a place at every step here
  EXPECT_LE(labelled_summary.label_placement_agreements, labelled_summary.label_object_agreements);
  EXPECT_GT(static_cast<double>(labelled_summary.label_object_agreements), 0.5 * static_cast<double>(labelled_summary.labelled_steps));
  auto corrected = load_policy(labelled_dir / "model.pt", "irbpp");
  EXPECT_EQ(big_cube_rate(labelled.catalog, labelled.config, *corrected), 0.0);
  const auto labelled_record = nlohmann::json::parse(test::read_file(labelled_dir / "train.json"))["hyperparameters"]["teacher"];
  EXPECT_EQ(labelled_record["labels"], true);
  EXPECT_TRUE(labelled_record["max_fragile_load_kg"].is_null());

  // A share outside [0, 1], a margin past 10 cm and a negative load limit are refused, naming
  // them; options that shape a teacher need one.
  test::TempDir refused;
  const auto expect_teacher_option_refused = [&](const std::function<void(TrainConfig&)>& set, const std::string& named) {
    TinyProblem bad(refused.path() / "run");
    set(bad.config);
    try {
      train(bad.catalog, bad.config);
      ADD_FAILURE() << named << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage);
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  };
  const auto with_teacher = [&](const std::function<void(TrainConfig&)>& set) {
    return [&, set](TrainConfig& c) {
      c.teacher = taught.config.teacher;
      set(c);
    };
  };
  expect_teacher_option_refused(with_teacher([](TrainConfig& c) { c.teacher_share = 1.5; }), "teacher share 1.5");
  expect_teacher_option_refused(with_teacher([](TrainConfig& c) { c.teacher_margin_m = 0.2; }), "teacher margin 20");
  expect_teacher_option_refused([](TrainConfig& c) { c.teacher_labels = true; }, "--teacher-labels needs a --teacher");
  expect_teacher_option_refused([](TrainConfig& c) { c.teacher_max_fragile_load_kg = 0.5; }, "--teacher-max-fragile-load-kg needs a --teacher");
  expect_teacher_option_refused(with_teacher([](TrainConfig& c) { c.teacher_max_fragile_load_kg = -1.0; }),
                                "teacher fragile load limit -1.000000 kg");
  EXPECT_FALSE(std::filesystem::exists(refused / "run"));  // a refused start leaves no folder
}

// A resume must train the same network on the same grid: another container or cell size is bad
// input naming both, and a checkpoint whose metadata has the wrong JSON types is bad input too.
TEST(Training, AResumeInAnotherContainerIsRefused) {
  test::TempDir dir;
  TinyProblem tiny(dir.path());
  tiny.config.max_env_steps = 70;
  train(tiny.catalog, tiny.config);
  tiny.config.resume = true;
  tiny.config.max_env_steps = 80;
  tiny.config.container.cell_m = 0.005;
  try {
    train(tiny.catalog, tiny.config);
    ADD_FAILURE() << "a resume at another cell size was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("at 1.0 cm cells; this run's is 6.0 x 6.0 x 6.0 cm at 0.5 cm"), std::string::npos) << e.what();
  }
  tiny.config.container.cell_m = 0.01;
  EXPECT_GE(train(tiny.catalog, tiny.config).env_steps, 80u);  // the same container resumes
}

TEST(ModelFile, MetadataOfTheWrongTypesIsBadInput) {
  test::TempDir dir;
  OpaNet net(NetConfig{}, 8, 8);
  for (const nlohmann::json& meta : {nlohmann::json{{"format", 3}},
                                     nlohmann::json{{"format", kModelFormat}, {"format_version", kModelFormatVersion}, {"net", 5}},
                                     nlohmann::json{{"format", kModelFormat}, {"format_version", kModelFormatVersion},
                                                    {"net", to_json(NetConfig{})}, {"grid", {{"nx", "eight"}, {"ny", 8}}}},
                                     nlohmann::json{{"format", kModelFormat}, {"format_version", kModelFormatVersion},
                                                    {"net", to_json(NetConfig{})}, {"grid", {{"nx", 0}, {"ny", 8}}}}}) {
    torch::serialize::OutputArchive archive;
    net->save(archive);
    archive.write("opapack_metadata", c10::IValue(meta.dump()));
    save_archive(archive, dir / "m.pt");
    try {
      load_model(dir / "m.pt");
      ADD_FAILURE() << meta.dump();
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << meta.dump() << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("m.pt"), std::string::npos) << e.what();
    }
  }
}

TEST(Inference, RankingStartsWithTheDecisionAndFollowsObjectThenPlacementValues) {
  // An untrained opa net: any weights must give a ranking consistent with its decisions.
  test::TempDir dir;
  catalog::Catalog catalog;
  catalog.add(test::box_object("cube", {0.04, 0.04, 0.04}));
  catalog.add(test::box_object("plank", {0.09, 0.03, 0.02}));
  catalog.add(test::box_object("bleach", {0.03, 0.05, 0.06}, test::with_flags({properties::Flag::kHouseholdChemical})));
  catalog.add(test::box_object("bread", {0.06, 0.05, 0.04}, test::with_flags({properties::Flag::kEdible, properties::Flag::kSoft})));
  packing::ContainerConfig container;
  container.width_m = container.length_m = 0.16;
  container.height_m = 0.12;
  torch::manual_seed(5);
  OpaNet net(make_train_config("opa").net, container.nx(), container.ny());
  save_model(net, {{"method", "opa"}, {"close_distance_m", 0.01}}, dir / "model.pt");
  auto policy = load_policy(dir / "model.pt", "opa");
  const packing::PackingModel model(catalog, container, std::vector<std::size_t>{}, 1);
  Rng rng(8);
  packing::PackingState state(model, packing::make_sequence(model.indices(), 20, rng), 4);
  policy->reset(model, state);
  packing::NoPhysics physics;
  std::vector<packing::ScoredChoice> ranked, refused_first;
  int steps = 0;
  while (!state.buffer().empty()) {
    policy->rank(model, state, 8, packing::admit_all(), ranked);
    const auto d = policy->decide(model, state);
    if (d.status != packing::DecisionStatus::kPlace) {
      EXPECT_TRUE(ranked.empty());
      break;
    }
    ASSERT_FALSE(ranked.empty());
    EXPECT_EQ(ranked[0].buffer_slot, d.buffer_slot) << "step " << steps;
    EXPECT_EQ(ranked[0].placement, d.placement) << "step " << steps;
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      EXPECT_TRUE(state.is_valid(model, ranked[i].placement));
      if (i > 0) {
        EXPECT_LE(ranked[i].score, ranked[i - 1].score);
      }
    }
    // Refusing the first choice moves the second up, with the same score.
    const auto first = ranked[0];
    policy->rank(model, state, 1,
                 [&](std::size_t slot, const packing::Placement& p) { return !(slot == first.buffer_slot && p == first.placement); },
                 refused_first);
    if (ranked.size() > 1) {
      ASSERT_EQ(refused_first.size(), 1u);
      EXPECT_EQ(refused_first[0].placement, ranked[1].placement) << "step " << steps;
      EXPECT_FLOAT_EQ(static_cast<float>(refused_first[0].score), static_cast<float>(ranked[1].score));
    }
    physics.place(model, state, d.placement);
    state.consume(d.buffer_slot);
    ++steps;
  }
  EXPECT_GT(steps, 5);
}

TEST(Inference, SameModelSameDecisions) {
  test::TempDir dir;
  TinyProblem tiny(dir.path());
  tiny.config.max_env_steps = 100;
  train(tiny.catalog, tiny.config);
  auto p1 = load_policy(dir / "model.pt", "irbpp");
  auto p2 = load_policy(dir / "model.pt", "irbpp");
  const packing::PackingModel model(tiny.catalog, tiny.config.container, {}, 1);
  packing::NoPhysics physics;
  const auto e1 = packing::run_episode(model, {1, 0, 1}, *p1, physics, {2});
  const auto e2 = packing::run_episode(model, {1, 0, 1}, *p2, physics, {2});
  EXPECT_EQ(e1.placements, e2.placements);
  const auto e3 = packing::run_episode(model, {1, 0, 1}, *p1, physics, {2});  // a reused policy too
  EXPECT_EQ(e1.placements, e3.placements);
}

}  // namespace
}  // namespace opapack::learning
