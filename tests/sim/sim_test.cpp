#include <gtest/gtest.h>

#include "opapack/catalog/shapes.hpp"
#include "opapack/core/rng.hpp"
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

class Physics : public ::testing::Test {
 protected:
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
  catalog::Catalog catalog;
};

TEST_F(Physics, ABoxDroppedOnTheFloorRestsAtTheAnalyticHeight) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim;
  sim.reset(model, state);
  const int o = axis_aligned(model, 0, 4, 4);
  ASSERT_GE(o, 0);
  const auto outcome = sim.place(model, state, at(model, state, 0, o, 8, 8));
  EXPECT_EQ(outcome.fallen, 0);
  EXPECT_EQ(outcome.moved, 0);
  EXPECT_NEAR(lowest_point(catalog.objects()[0], state.placed()[0].pose), 0.0, 1e-3);
  EXPECT_NEAR(state.placed()[0].pose.translation().x(), packing::placement_pose(model, state.placed()[0].placement).translation().x(), 1e-3);
  EXPECT_LT(sim.last_settle_steps(), 1200);
}

TEST_F(Physics, ABoxOnABoxStaysAndTheMapsMatchTheCore) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState physical(model, {}), planned(model, {});
  BulletSimulator sim;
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
  const auto settled = packing::final_footprints(model, physical.placed(), sim.settled_scene(model, physical));
  const auto plan = packing::final_footprints(model, planned.placed(), std::nullopt);
  properties::Properties soft;
  soft.soft = true;
  EXPECT_EQ(packing::avoidance_heightmap(model, physical.placed(), settled, soft),
            packing::avoidance_heightmap(model, planned.placed(), plan, soft));
  EXPECT_EQ(packing::fragility_heightmap(model, physical.placed(), settled), std::vector<float>(model.config().cells(), 0.0f));
}

TEST_F(Physics, ABallAtTheEdgeOfATowerFallsOffAndCountsAsMoved) {
  const PackingModel model(catalog, ContainerConfig{0.3, 0.3, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim;
  sim.reset(model, state);
  const int cube = axis_aligned(model, 1, 3, 3);
  for (int k = 0; k < 3; ++k) sim.place(model, state, at(model, state, 1, cube, 13, 13));
  // The ball's 4-cell footprint overlaps the tower's corner by one cell.
  int moved = 0;
  moved += sim.place(model, state, at(model, state, 2, 0, 15, 15)).moved;
  EXPECT_EQ(moved, 1);
  EXPECT_LT(lowest_point(catalog.objects()[2], state.placed()[3].pose), 0.05);  // it rolled off the 9 cm tower
  EXPECT_TRUE(state.placed()[3].inside);
}

TEST_F(Physics, AnObjectReleasedOverTheWallFallsOut) {
  const PackingModel model(catalog, ContainerConfig{0.1, 0.1, 0.1, 0.01});
  PackingState state(model, {});
  BulletSimulator sim;
  sim.reset(model, state);
  const int o = axis_aligned(model, 1, 3, 3);
  // Hanging 2 of its 3 cells over the wall, on top of it.
  const auto outcome = sim.place(model, state, Placement{1, o, -2, 4, 0.1f});
  EXPECT_EQ(outcome.fallen, 1);
  EXPECT_FALSE(state.placed()[0].inside);
  const auto scene = sim.settled_scene(model, state);
  ASSERT_TRUE(scene.has_value());
  for (float h : state.heightmap()) EXPECT_EQ(h, 0.0f);
}

TEST_F(Physics, ContactLoadOnAPlateMatchesTheWeightOnIt) {
  const PackingModel model(catalog, ContainerConfig{0.2, 0.2, 0.2, 0.01});
  PackingState state(model, {});
  BulletSimulator sim;
  sim.reset(model, state);
  sim.place(model, state, at(model, state, 3, axis_aligned(model, 3, 12, 12), 4, 4));
  sim.place(model, state, at(model, state, 4, axis_aligned(model, 4, 6, 6), 7, 7));
  const auto scene = sim.settled_scene(model, state);
  ASSERT_TRUE(scene.has_value());
  const double weight = model.object(4).weight_kg;
  EXPECT_NEAR(weight, 0.216e-3 * 7800, 1e-9);
  EXPECT_NEAR(scene->contact_load_kg[0], weight, 0.05 * weight);
  EXPECT_NEAR(scene->contact_load_kg[1], 0.0, 1e-9);
  // The geometric load from the settled scene agrees.
  packing::EpisodeResult episode{state, state.placed().empty() ? std::vector<Placement>{} : std::vector<Placement>{}, {}, 0, 0, scene, false};
  const auto metrics = packing::compute_metrics(model, episode);
  EXPECT_NEAR(metrics.pressure_fragile_kg, weight, 1e-6);
  EXPECT_NEAR(metrics.pressure_fragile_contact_kg, weight, 0.05 * weight);
}

TEST(PhysicsEpisodes, SameSequenceSameSettledPosesToTheByte) {
  const catalog::Catalog builtin = catalog::builtin_catalog();
  const PackingModel model(builtin, ContainerConfig{}, builtin.subset_indices("kitchen"));
  Rng rng(4);
  const auto sequence = packing::make_sequence(model.indices(), 25, rng);
  std::vector<std::vector<Eigen::Isometry3d>> runs;
  for (int run = 0; run < 2; ++run) {
    auto policy = packing::make_heuristic("minz");
    BulletSimulator sim;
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

}  // namespace
}  // namespace opapack::sim
