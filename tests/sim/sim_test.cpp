#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>

#include "opapack/catalog/shapes.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/mass.hpp"
#include "opapack/packing/metrics.hpp"
#include "opapack/packing/property_maps.hpp"
#include "opapack/packing/runner.hpp"
#include "opapack/sim/bullet_simulator.hpp"
#include "test_support.hpp"

namespace opapack::sim {
namespace {

using Eigen::Vector3d;
using packing::ContainerConfig;
using packing::PackingModel;
using packing::PackingState;
using packing::Placement;

catalog::CatalogObject ball(const std::string& id, double radius) {
  catalog::CatalogObject o;
  o.id = id;
  o.name = id;
  o.category = "ball";
  o.subset = "kitchen";
  o.source = "test";
  o.convex_parts.push_back(catalog::shapes::ellipsoid(radius, radius, radius, Vector3d::Zero(), 10, 20));
  o.mesh = o.convex_parts.front();
  catalog::finalize_object(o);
  return o;
}

int axis_aligned(const PackingModel& model, std::size_t object, int nx, int ny) {
  const auto& os = model.object(object).orientations;
  for (std::size_t o = 0; o < os.size(); ++o) {
    if (os[o].maps.nx == nx && os[o].maps.ny == ny && os[o].yaw % 2 == 0) return static_cast<int>(o);
  }
  return -1;
}

// Places an object where a planner would: at its placement height.
Placement at(const PackingModel& model, const PackingState& state, std::size_t object, int orientation, int x, int y) {
  const auto& maps = model.object(object).orientations[static_cast<std::size_t>(orientation)].maps;
  return {object, orientation, x, y, packing::placement_height(state.heightmap(), state.ny(), maps, x, y)};
}

double lowest_point(const catalog::CatalogObject& o, const Eigen::Isometry3d& pose) { return o.mesh.transformed(pose).bounds().min.z(); }

std::string settle_mode_name(const ::testing::TestParamInfo<bool>& mode) { return mode.param ? "frozen_at_rest" : "full"; }

// Every analytic case runs in both settle modes: objects at rest frozen (the default) and the
// full reference, so the speed-up is held to the same rest heights.
class Physics : public ::testing::TestWithParam<bool> {
 protected:
  BulletConfig config() const {
    BulletConfig c;
    c.freeze_at_rest = GetParam();
    return c;
  }
  void SetUp() override {
    properties::Properties heavy, plate_props;
    heavy.density_level = 5;
    plate_props.fragile = true;
    plate_props.density_level = 4;
    catalog.add(test::box_object("box", {0.04, 0.04, 0.02}));
    catalog.add(test::box_object("cube", {0.03, 0.03, 0.03}));
    catalog.add(ball("ball", 0.02));
    catalog.add(test::box_object("plate", {0.12, 0.12, 0.01}, plate_props));
    catalog.add(test::box_object("weight", {0.06, 0.06, 0.06}, heavy));
  }
  // Resets `sim` and drops the 4 x 4 x 2 cm box flat at cell (8, 8) of the empty container.
  packing::StepOutcome drop_box(const PackingModel& model, PackingState& state, BulletSimulator& sim) {
    sim.reset(model, state);
    const int o = axis_aligned(model, 0, 4, 4);
    if (o < 0) throw std::logic_error("the box has no 4 x 4 footprint");
    return sim.place(model, state, at(model, state, 0, o, 8, 8));
  }
  catalog::Catalog catalog;
};

TEST_P(Physics, ABoxDroppedOnTheFloorRestsAtTheAnalyticHeight) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim(config());
  const auto outcome = drop_box(model, state, sim);
  EXPECT_EQ(outcome.fallen, 0);
  EXPECT_EQ(outcome.moved, 0);
  EXPECT_NEAR(lowest_point(catalog.objects()[0], state.placed()[0].pose), 0.0, 1e-3);
  EXPECT_NEAR(state.placed()[0].pose.translation().x(), packing::placement_pose(model, state.placed()[0].placement).translation().x(), 1e-3);
  EXPECT_LT(sim.last_settle_steps(), 1200);
}

// Bullet keeps its sleep time in a process-wide global (2 s); opapack's worlds apply their own
// 0.1 s and leave the global to the other Bullet users of the process.
TEST_P(Physics, LeavesBulletsProcessWideSleepTimeAlone) {
  const btScalar before = gDeactivationTime;
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim(config());
  drop_box(model, state, sim);
  EXPECT_EQ(gDeactivationTime, before);
  EXPECT_EQ(before, btScalar(2.0));
  // The box still fell asleep or froze well before Bullet's 2 s default would have let it.
  EXPECT_LT(sim.last_settle_steps(), 240);
}

TEST_P(Physics, ABoxOnABoxStaysAndTheMapsMatchTheCore) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState physical(model, {}), planned(model, {});
  BulletSimulator sim(config());
  sim.reset(model, physical);
  const int o = axis_aligned(model, 0, 4, 4);
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{2, 2}, {2, 2}, {6, 2}, {3, 3}}) {
    const Placement p = at(model, planned, 0, o, x, y);
    planned.apply(model, p);
    EXPECT_EQ(sim.place(model, physical, p).moved, 0);
  }
  EXPECT_NEAR(lowest_point(catalog.objects()[0], physical.placed()[1].pose), 0.02, 1e-3);
  EXPECT_NEAR(lowest_point(catalog.objects()[0], physical.placed()[3].pose), 0.04, 1e-3);
  EXPECT_EQ(physical.heightmap(), planned.heightmap());
  // So do the property maps the learned policy sees.
  const auto settled = packing::scene_footprints(model, physical.placed());
  const auto plan = packing::scene_footprints(model, planned.placed());
  EXPECT_EQ(packing::avoidance_heightmap(model, physical.placed(), settled, 0),
            packing::avoidance_heightmap(model, planned.placed(), plan, 0));
  EXPECT_EQ(packing::fragility_heightmap(model, physical.placed(), settled), std::vector<float>(model.config().cells(), 0.0f));
}

TEST_P(Physics, ABallAtTheEdgeOfATowerRollsOffAndTheStateShowsWhereItLies) {
  const PackingModel model(catalog, ContainerConfig{0.3, 0.3, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim(config());
  sim.reset(model, state);
  const int cube = axis_aligned(model, 1, 3, 3);
  for (int k = 0; k < 3; ++k) sim.place(model, state, at(model, state, 1, cube, 13, 13));
  // The ball's 4-cell footprint overlaps the tower's corner by one cell.
  const Placement over = at(model, state, 2, 0, 15, 15);
  ASSERT_GT(over.z_m, 0.08f);  // on the tower
  EXPECT_EQ(sim.place(model, state, over).moved, 1);
  const auto& ball_placed = state.placed()[3];
  EXPECT_TRUE(ball_placed.inside);
  EXPECT_NEAR(lowest_point(catalog.objects()[2], ball_placed.pose), 0.0, 1e-3);  // it rolled off the 9 cm tower onto the floor
  // The state holds the maps of where it lies, and the heightmap shows it there, 4 cm high,
  // beside the tower, which still stands 9 cm high.
  ASSERT_NE(ball_placed.settled_maps, nullptr);
  EXPECT_EQ(packing::scene_footprints(model, state.placed())[3].maps, &ball_placed.settled_maps->maps);
  const Eigen::Vector3d centre = ball_placed.pose.translation();
  const auto cell = [&](double x, double y) {
    return static_cast<std::size_t>(static_cast<int>(x / 0.01) * state.ny() + static_cast<int>(y / 0.01));
  };
  EXPECT_NEAR(state.heightmap()[cell(centre.x(), centre.y())], 0.04, 2e-3);
  EXPECT_NEAR(state.heightmap()[cell(0.145, 0.145)], 0.09, 2e-3);
  EXPECT_GT((centre.head<2>() - Eigen::Vector2d(0.145, 0.145)).norm(), 0.035);  // clear of the tower
}

// A prediction shows where a placement would come to rest (the ball rolls off the tower in the
// prediction as it does for real), changes neither the state nor the simulator's own world (the
// real placements after it settle to the byte as without it), and without physics the plan is
// the prediction.
TEST_P(Physics, PredictionShowsTheSettleAndLeavesTheWorldAlone) {
  const PackingModel model(catalog, ContainerConfig{0.3, 0.3, 0.2, 0.01});
  const int cube = axis_aligned(model, 1, 3, 3);
  std::vector<Eigen::Isometry3d> final_poses[2];
  for (const bool predicting : {false, true}) {
    PackingState state(model, {});
    BulletSimulator sim(config());
    sim.reset(model, state);
    for (int k = 0; k < 3; ++k) sim.place(model, state, at(model, state, 1, cube, 13, 13));
    const Placement over = at(model, state, 2, 0, 15, 15);
    if (predicting) {
      const auto before = state.placed().size();
      const auto heights = state.heightmap();
      PackingState predicted(model, {});
      EXPECT_TRUE(sim.predict(model, state, over, predicted));
      EXPECT_EQ(state.placed().size(), before);
      EXPECT_EQ(state.heightmap(), heights);
      ASSERT_EQ(predicted.placed().size(), before + 1);
      EXPECT_NEAR(lowest_point(catalog.objects()[2], predicted.placed().back().pose), 0.0, 1e-3);  // rolled off, as for real
      for (std::size_t i = 0; i < before; ++i) {
        EXPECT_LT((predicted.placed()[i].pose.translation() - state.placed()[i].pose.translation()).norm(), 2e-3) << i;
      }
    }
    sim.place(model, state, over);
    sim.place(model, state, at(model, state, 0, axis_aligned(model, 0, 4, 4), 2, 2));
    for (const auto& p : state.placed()) final_poses[predicting ? 1 : 0].push_back(p.pose);
  }
  ASSERT_EQ(final_poses[0].size(), final_poses[1].size());
  for (std::size_t i = 0; i < final_poses[0].size(); ++i) EXPECT_EQ(final_poses[0][i].matrix(), final_poses[1][i].matrix()) << i;
  packing::NoPhysics none;
  PackingState state(model, {}), predicted(model, {});
  const Placement first = at(model, state, 1, cube, 0, 0);
  EXPECT_FALSE(none.predict(model, state, first, predicted));
  ASSERT_EQ(predicted.placed().size(), 1u);
  EXPECT_EQ(predicted.placed()[0].placement, first);
  EXPECT_TRUE(state.placed().empty());
}

TEST_P(Physics, AnObjectReleasedOverTheWallFallsOut) {
  const PackingModel model(catalog, ContainerConfig{0.1, 0.1, 0.1, 0.01});
  PackingState state(model, {});
  BulletSimulator sim(config());
  sim.reset(model, state);
  const int o = axis_aligned(model, 1, 3, 3);
  // Hanging 2 of its 3 cells over the wall, on top of it.
  const auto outcome = sim.place(model, state, Placement{1, o, -2, 4, 0.1f});
  EXPECT_EQ(outcome.fallen, 1);
  EXPECT_FALSE(state.placed()[0].inside);
  EXPECT_TRUE(packing::scene_footprints(model, state.placed())[0].nx == 0);
  for (float h : state.heightmap()) EXPECT_EQ(h, 0.0f);
}

TEST_P(Physics, ContactLoadOnAPlateMatchesTheWeightOnIt) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim(config());
  sim.reset(model, state);
  sim.place(model, state, at(model, state, 3, axis_aligned(model, 3, 12, 12), 4, 4));
  sim.place(model, state, at(model, state, 4, axis_aligned(model, 4, 6, 6), 7, 7));
  const auto loads = sim.contact_loads(model, state);
  ASSERT_TRUE(loads.has_value());
  const double weight = model.object(4).weight_kg;
  EXPECT_NEAR(weight, 0.216e-3 * 7800, 1e-9);
  EXPECT_NEAR((*loads)[0], weight, 0.05 * weight);
  EXPECT_NEAR((*loads)[1], 0.0, 1e-9);
  // The geometric load from the settled scene agrees.
  packing::EpisodeResult episode{state, {}, {}, {}, 0, 0, loads, false};
  const auto metrics = packing::compute_metrics(model, episode);
  EXPECT_NEAR(metrics.pressure_fragile_kg, weight, 1e-6);
  EXPECT_NEAR(metrics.pressure_fragile_contact_kg, weight, 0.05 * weight);
}

INSTANTIATE_TEST_SUITE_P(SettleModes, Physics, ::testing::Values(true, false),
                         settle_mode_name);

class PhysicsEpisodes : public ::testing::TestWithParam<bool> {};

TEST_P(PhysicsEpisodes, SameSequenceSameSettledPosesToTheByte) {
  const catalog::Catalog builtin = catalog::builtin_catalog();
  const PackingModel model(builtin, ContainerConfig{}, builtin.subset_indices("kitchen"));
  Rng rng(4);
  const auto sequence = packing::make_sequence(model.indices(), 25, rng);
  std::vector<std::vector<Eigen::Isometry3d>> runs;
  BulletConfig config;
  config.freeze_at_rest = GetParam();
  for (int run = 0; run < 2; ++run) {
    auto policy = packing::make_heuristic("minz");
    BulletSimulator sim(config);
    const auto episode = packing::run_episode(model, sequence, *policy, sim);
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& p : episode.final_state.placed()) poses.push_back(p.pose);
    runs.push_back(poses);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  ASSERT_GT(runs[0].size(), 5u);
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i].matrix(), runs[1][i].matrix()) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(SettleModes, PhysicsEpisodes, ::testing::Values(true, false),
                         settle_mode_name);

TEST(PhysicsRandomization, DrawsStayInsideTheRangesAndFollowTheSeed) {
  PhysicsRandomization ranges;
  ranges.friction_min = 0.3;
  ranges.friction_max = 0.9;
  ranges.restitution_min = 0.0;
  ranges.restitution_max = 0.2;
  ranges.mass_scale_min = 0.8;
  ranges.mass_scale_max = 1.25;
  ASSERT_TRUE(ranges.varies());
  double lowest = 1, highest = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const BulletConfig c = randomized({}, ranges, seed);
    EXPECT_GE(c.friction, 0.3);
    EXPECT_LT(c.friction, 0.9);
    EXPECT_GE(c.restitution, 0.0);
    EXPECT_LT(c.restitution, 0.2);
    lowest = std::min(lowest, c.friction);
    highest = std::max(highest, c.friction);
    const BulletConfig again = randomized({}, ranges, seed);
    EXPECT_EQ(c.friction, again.friction);
    EXPECT_EQ(c.restitution, again.restitution);
    EXPECT_EQ(c.mass_seed, again.mass_seed);
  }
  EXPECT_LT(lowest, 0.35);  // the draws cover the range
  EXPECT_GT(highest, 0.85);
  EXPECT_NE(randomized({}, ranges, 1).friction, randomized({}, ranges, 2).friction);

  // Each object's mass is its weight times a scale in range, the same for the same seed.
  catalog::Catalog catalog;
  catalog.add(test::box_object("box", {0.04, 0.04, 0.02}));
  const PackingModel model(catalog, ContainerConfig{0.3, 0.3, 0.2, 0.01});
  const auto masses = [&](std::uint64_t seed) {
    PackingState state(model, {});
    BulletSimulator sim(randomized({}, ranges, seed));
    sim.reset(model, state);
    std::vector<double> out;
    for (int k = 0; k < 6; ++k) {
      sim.place(model, state, at(model, state, 0, 0, 4 * k, 4 * k));
      out.push_back(sim.body_mass_kg(static_cast<std::size_t>(k)));
    }
    return out;
  };
  const auto first = masses(7);
  EXPECT_EQ(first, masses(7));
  EXPECT_NE(first, masses(8));
  const double weight = model.object(0).weight_kg;
  for (const double m : first) {
    EXPECT_GE(m, 0.8 * weight);
    EXPECT_LT(m, 1.25 * weight);
  }
  ranges.friction_min = 1.0;  // min above max
  EXPECT_THROW(randomized({}, ranges, 0), Error);
}

TEST(SimulationParts, MergesThePartsWhoseJointHullAddsTheLeastVolume) {
  const auto cube = [](double x) { return catalog::shapes::box(0.01, 0.01, 0.01, Vector3d(x, 0, 0)); };
  // Two touching cubes and one 4 cm away: merging the touching pair adds nothing.
  const std::vector<geometry::TriangleMesh> parts = {cube(0.0), cube(0.05), cube(0.01)};
  EXPECT_EQ(simulation_parts(parts, 3).size(), 3u);  // at most max_parts: unchanged
  const auto merged = simulation_parts(parts, 2);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_NEAR(merged[0].bounds().extents().x(), 0.02, 1e-9);  // the touching pair
  EXPECT_NEAR(merged[0].bounds().min.x(), 0.0, 1e-9);
  EXPECT_NEAR(merged[1].bounds().min.x(), 0.05, 1e-9);       // the far cube, untouched
  EXPECT_EQ(merged[1].vertices, parts[1].vertices);
  // A row of six touching cubes merged into three keeps its volume, the same way every time.
  std::vector<geometry::TriangleMesh> row;
  for (int k = 0; k < 6; ++k) row.push_back(cube(0.01 * k));
  const auto three = simulation_parts(row, 3);
  ASSERT_EQ(three.size(), 3u);
  double volume = 0;
  for (const auto& part : three) volume += geometry::surface_mass_properties(part).volume_m3;
  EXPECT_NEAR(volume, 6e-6, 1e-12);
  const auto again = simulation_parts(row, 3);
  for (std::size_t i = 0; i < three.size(); ++i) EXPECT_EQ(three[i].vertices, again[i].vertices);
  EXPECT_THROW(simulation_parts(row, 0), Error);
}

}  // namespace
}  // namespace opapack::sim
