// The simulated cell and its pipeline: perception rules, picking, recovery, and a whole sequence.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "opapack/catalog/catalog_io.hpp"
#include "opapack/cell/cell_run.hpp"
#include "opapack/cell/perception.hpp"
#include "opapack/cell/pipeline.hpp"
#include "opapack/cell/world.hpp"
#include "opapack/core/error.hpp"
#include "test_support.hpp"

namespace opapack::cell {
namespace {

// A few YCB scans, imported from a folder of links to the dataset's own (nothing is copied).
const catalog::Catalog* ycb_few() {
  static const std::unique_ptr<catalog::Catalog> catalog = []() -> std::unique_ptr<catalog::Catalog> {
    const auto ycb = test::ycb_dir();
    if (ycb.empty()) return nullptr;
    static test::TempDir dir;
    const std::vector<std::string> names = {"003_cracker_box", "005_tomato_soup_can", "006_mustard_bottle", "009_gelatin_box",
                                            "021_bleach_cleanser", "025_mug"};
    nlohmann::json index = nlohmann::json::array();
    std::ifstream in(ycb / "index.json");
    for (const auto& entry : nlohmann::json::parse(in)) {
      if (std::find(names.begin(), names.end(), entry["name"].get<std::string>()) == names.end()) continue;
      index.push_back(entry);
      std::filesystem::create_directory_symlink(ycb / entry["name"].get<std::string>(), dir / entry["name"].get<std::string>());
    }
    test::write_file(dir / "index.json", index.dump());
    return std::make_unique<catalog::Catalog>(catalog::import_ycb(dir.path(), catalog::default_ycb_properties()));
  }();
  return catalog.get();
}

std::vector<std::size_t> all_of(const catalog::Catalog& c) {
  std::vector<std::size_t> out(c.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = i;
  return out;
}

// A short run of one heuristic, one worker, no progress bar.
CellRunConfig short_run(const std::string& method, std::size_t objects, std::uint64_t seed) {
  CellRunConfig config;
  config.methods = {method};
  config.sequences = 1;
  config.objects = objects;
  config.seed = seed;
  config.workers = 1;
  config.progress = false;
  return config;
}

std::unique_ptr<packing::Policy> heuristic(const std::string& method) { return packing::make_heuristic(method); }

TEST(CellPerception, ARegionHoldsAnObjectFrom150Points) {
  RegionScan scan;
  scan.object_points.assign(149, Eigen::Vector3d::Zero());
  EXPECT_FALSE(scan.occupied());
  scan.object_points.emplace_back(Eigen::Vector3d::Zero());
  EXPECT_TRUE(scan.occupied());
  // Rendered: a 12 mm cube seen from 90 cm covers about 15 x 15 pixels, a 6 mm one about 7 x 7.
  const CellLayout layout;
  const Eigen::Vector2d c = layout.regions[2].centre();
  for (const auto& [side, occupied] : {std::pair{0.012, true}, std::pair{0.006, false}}) {
    const auto table = test::box_mesh({2.0, 2.0, 0.01}, {-1.0, -1.0, -0.01});
    const auto cube = test::box_mesh({side, side, side}, {c.x(), c.y(), 0.0});
    const auto scans = scan_regions(render_depth({PosedMesh(table), PosedMesh(cube)}, layout.buffer_intrinsics, layout.buffer_camera), layout);
    ASSERT_EQ(scans.size(), layout.regions.size());
    EXPECT_EQ(scans[2].occupied(), occupied) << side << " m: " << scans[2].object_points.size() << " points";
    for (const int r : {0, 1, 3, 4}) EXPECT_TRUE(scans[static_cast<std::size_t>(r)].object_points.empty());
  }
}

TEST(CellPerception, ARegionUnder80PercentOfANormalScanIsIncomplete) {
  const CellLayout layout;
  const auto table = test::box_mesh({2.0, 2.0, 0.01}, {-1.0, -1.0, -0.01});
  const DepthImage clean = render_depth({PosedMesh(table)}, layout.buffer_intrinsics, layout.buffer_camera);
  DepthNoise noise;
  noise.dropout = 0.01;
  const auto normal = scan_regions(with_noise(clean, noise, 3), layout);
  for (const auto& s : normal) {
    EXPECT_GT(s.pixels, 100000u);
    EXPECT_FALSE(s.incomplete(0.97)) << s.region;
  }
  // The arm's reflection over about a third of region 1: under 80% of the normal returns.
  const auto& r = layout.regions[1];
  noise.occluded = PixelRect{0, 0, 0, 0};
  const Eigen::Vector2d a = pixel_of({r.x0, r.y1, 0}, layout.buffer_intrinsics, layout.buffer_camera);
  const Eigen::Vector2d b = pixel_of({r.x1, r.y0, 0}, layout.buffer_intrinsics, layout.buffer_camera);
  const auto u = [](const Eigen::Vector2d& p) { return static_cast<int>(p.x()); };
  const auto v = [](const Eigen::Vector2d& p) { return static_cast<int>(p.y()); };
  const int u0 = std::min(u(a), u(b)), u1 = std::max(u(a), u(b)), v0 = std::min(v(a), v(b)), v1 = std::max(v(a), v(b));
  for (const auto& [share, incomplete] : {std::pair{0.15, false}, std::pair{0.3, true}}) {
    noise.occluded = PixelRect{u0, v0, u0 + static_cast<int>(share * (u1 - u0)), v1};
    const auto scans = scan_regions(with_noise(clean, noise, 3), layout);
    EXPECT_EQ(scans[1].incomplete(0.97), incomplete) << share;
    EXPECT_FALSE(scans[0].incomplete(0.97));
  }
}

TEST(CellPerception, TheBoxHeightmapIsTheHeightOfWhatIsInIt) {
  const CellLayout layout;
  const auto& box = layout.box;
  const auto floor = test::box_mesh({2.0, 2.0, 0.01}, {-1.0, -1.0, -0.01});
  // A 9.4 x 9.4 x 5 cm block on cells [10, 20) x [5, 15) of the container grid.
  const Eigen::Vector3d corner = layout.box_origin + Eigen::Vector3d(10 * box.cell_m, 5 * box.cell_m, 0);
  const auto block = test::box_mesh({10 * box.cell_m, 10 * box.cell_m, 0.05}, corner);
  const DepthImage image = render_depth({PosedMesh(floor), PosedMesh(block)}, layout.box_intrinsics, layout.box_camera);
  const std::vector<float> previous(box.cells(), 0.5f);
  const auto h = box_heightmap(image, layout, previous);
  const auto at = [&](int x, int y) { return h[static_cast<std::size_t>(x) * static_cast<std::size_t>(box.ny()) + static_cast<std::size_t>(y)]; };
  EXPECT_NEAR(at(15, 10), 0.05, 1e-4);
  EXPECT_NEAR(at(11, 6), 0.05, 1e-4);
  EXPECT_NEAR(at(25, 25), 0.0, 1e-4);
  EXPECT_NEAR(at(0, 31), 0.0, 1e-4);
  EXPECT_THROW(box_heightmap(image, layout, std::vector<float>(3, 0.0f)), Error);
}

TEST(CellPerception, PickPointsAreOnTheFlatTopNotOverAnEdge) {
  // A 6 cm cube's top seen from above, and the cloud's centre near one edge: the pick point
  // stays a patch radius inside the top, with an upward normal.
  const CellLayout layout;
  const auto cube = test::box_mesh({0.06, 0.06, 0.06}, {-0.03, 0.27, 0.0});
  const DepthImage image = render_depth({PosedMesh(cube)}, layout.buffer_intrinsics, layout.buffer_camera);
  const auto points = world_points(image, layout.buffer_intrinsics, layout.buffer_camera);
  const auto picks = pick_points(points, {0.025, 0.30, 0.06}, 3);
  ASSERT_FALSE(picks.empty());
  for (const auto& p : picks) {
    EXPECT_NEAR(p.point.z(), 0.06, 1e-4);
    EXPECT_GT(p.normal.z(), 0.999);
    EXPECT_LT(p.curvature, 1e-3);
    EXPECT_LE(std::abs(p.point.x()), 0.03 - 0.011);  // the whole 1 cm lip on the top
  }
  EXPECT_TRUE(pick_points(points, {0.5, 0.5, 0.0}, 3).empty());
}

TEST(CellWorld, TheCupSealsOnAFlatTopAndNotOverItsEdge) {
  const auto* ycb = ycb_few();
  if (ycb == nullptr) GTEST_SKIP() << "YCB meshes not found";
  const packing::PackingModel model(*ycb, CellLayout{}.box);
  const std::size_t box = static_cast<std::size_t>(&ycb->at("ycb_003_cracker_box") - ycb->objects().data());
  SimulatedCellConfig config;
  config.faults = {0.0, 0.0};
  config.sensor_noise = false;
  SimulatedCell world(model, {box}, config);
  int region = -1;
  for (int r = 0; r < 5; ++r) {
    if (world.region_object(r)) region = r;
  }
  ASSERT_GE(region, 0);
  const Eigen::Isometry3d pose = world.region_pose(region);
  // The top face: the vertices within 2 mm of the highest.
  double top_z = -1;
  for (const auto& v : ycb->objects()[box].mesh.vertices) top_z = std::max(top_z, (pose * v).z());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), far_side = Eigen::Vector3d::Constant(-1);
  int on_top = 0;
  for (const auto& v : ycb->objects()[box].mesh.vertices) {
    const Eigen::Vector3d p = pose * v;
    if (p.z() < top_z - 0.002) continue;
    centre += p;
    ++on_top;
    if (p.x() > far_side.x()) far_side = p;
  }
  centre /= on_top;
  const PickPoint edge{Eigen::Vector3d(far_side.x() - 0.003, far_side.y(), top_z), Eigen::Vector3d::UnitZ(), 0};
  EXPECT_LT(world.gripper().pick(cup_pose_at(edge), 0).vacuum_kpa, kSealedVacuumKpa);
  const PickPoint air{Eigen::Vector3d(centre.x(), centre.y(), top_z + 0.05), Eigen::Vector3d::UnitZ(), 0};
  EXPECT_LT(world.gripper().pick(cup_pose_at(air), 0).vacuum_kpa, kSealedVacuumKpa);
  EXPECT_EQ(world.log().seal_failures, 2);
  ASSERT_TRUE(world.region_object(region));
  const PickPoint flat{Eigen::Vector3d(centre.x(), centre.y(), top_z), Eigen::Vector3d::UnitZ(), 0};
  EXPECT_GE(world.gripper().pick(cup_pose_at(flat), 0).vacuum_kpa, kSealedVacuumKpa);
  EXPECT_FALSE(world.region_object(region));  // lifted out of its region
}

// The whole pipeline on a short sequence: every object ends in the box, identified right, with a
// small pose error, though a third of the picks lose their vacuum and a third of the scans are
// occluded.
TEST(CellPipeline, PacksASequenceAndRecoversFromEveryFault) {
  const auto* ycb = ycb_few();
  if (ycb == nullptr) GTEST_SKIP() << "YCB meshes not found";
  const packing::PackingModel model(*ycb, CellLayout{}.box);
  CellRunConfig config = short_run("dbl", 6, 5);
  config.world.faults = {0.3, 0.3};
  std::string steps;
  config.on_step = [&](const nlohmann::json& step) { steps += step.dump() + "\n"; };
  const CellReport report = run_cell(model, all_of(*ycb), heuristic, config);
  SCOPED_TRACE(cell_table(report) + steps);
  EXPECT_EQ(report.sequences_completed, 1u);
  EXPECT_EQ(report.objects_lost, 0);
  EXPECT_GT(report.faults_injected, 0);
  EXPECT_EQ(report.faults_recovered, report.faults_injected);
  EXPECT_GT(report.repicks, 0);
  EXPECT_DOUBLE_EQ(report.identification_accuracy, 1.0);
  EXPECT_LT(report.pose_error_translation_mm_median, 5.0);
  EXPECT_LT(report.pose_error_rotation_deg_median, 5.0);
  EXPECT_GE(report.methods[0].objects_packed, 5.0);
}

// No stage reads the world's truth: identification built from a catalog whose objects carry other
// ids, in another order, still names the mesh that lies in each region, from the clouds alone.
TEST(CellPipeline, IdentificationWorksFromTheCloudsAlone) {
  const auto* ycb = ycb_few();
  if (ycb == nullptr) GTEST_SKIP() << "YCB meshes not found";
  const packing::PackingModel model(*ycb, CellLayout{}.box);
  catalog::Catalog relabelled;
  for (std::size_t k = ycb->size(); k-- > 0;) {
    catalog::CatalogObject o = ycb->objects()[k];
    o.id = "object_" + std::to_string(ycb->size() - k);
    o.name = o.category = "unknown";
    relabelled.add(std::move(o));
  }
  const CellLayout layout;
  const TemplateIdentifier identifier(relabelled, all_of(relabelled), layout);
  SimulatedCellConfig config;
  config.faults = {0.0, 0.0};
  config.seed = 9;
  SimulatedCell world(model, {0, 1, 2, 3, 4}, config);
  const auto scans = scan_regions(world.buffer_camera().capture(), layout);
  int identified = 0;
  for (const auto& scan : scans) {
    const auto truth = world.region_object(scan.region);
    ASSERT_EQ(scan.occupied(), truth.has_value()) << scan.region;
    if (!truth) continue;
    const Identification id = identifier.identify(scan.object_points);
    EXPECT_EQ(relabelled.objects()[id.catalog_index].mesh.vertices, ycb->objects()[*truth].mesh.vertices)
        << ycb->objects()[*truth].id << " taken for " << relabelled.objects()[id.catalog_index].id;
    ++identified;
  }
  EXPECT_EQ(identified, 5);
}

// The same seed gives the same run: poses in the buffer, noise, faults, picks and settling, also
// with two workers estimating poses at once (Open3D's generator is shared by the process).
TEST(CellPipeline, TheSameSeedGivesTheSameRun) {
  const auto* ycb = ycb_few();
  if (ycb == nullptr) GTEST_SKIP() << "YCB meshes not found";
  const packing::PackingModel model(*ycb, CellLayout{}.box);
  CellRunConfig config = short_run("minz", 4, 21);
  config.sequences = 2;
  config.workers = 2;
  const auto without_times = [](nlohmann::json j) {
    j.erase("stage_s");
    j.erase("wall_s");
    for (auto& [name, m] : j["methods"].items()) m.erase("step_s");
    return j;
  };
  const auto a = without_times(run_cell(model, all_of(*ycb), heuristic, config).to_json());
  const auto b = without_times(run_cell(model, all_of(*ycb), heuristic, config).to_json());
  EXPECT_EQ(a.dump(), b.dump());
  config.seed = 22;
  EXPECT_NE(without_times(run_cell(model, all_of(*ycb), heuristic, config).to_json()).dump(), a.dump());
}

// A PNG's width, height and bit depth, from its IHDR chunk.
std::array<unsigned, 3> png_header(const std::filesystem::path& path) {
  const std::string bytes = test::read_file(path);
  EXPECT_EQ(bytes.substr(1, 3), "PNG") << path;
  if (bytes.size() < 25) return {0, 0, 0};
  const auto u32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {u32(16), u32(20), static_cast<unsigned char>(bytes[24])};
}

TEST(CellRun, FramesHoldEachStepsDepthImagesAndItsFigure) {
  const auto* ycb = ycb_few();
  if (ycb == nullptr) GTEST_SKIP() << "YCB meshes not found";
  const packing::PackingModel model(*ycb, CellLayout{}.box);
  test::TempDir dir;
  CellRunConfig config = short_run("hm", 2, 4);
  config.world.faults = {0.0, 0.0};
  config.frames_dir = dir / "frames";
  const CellReport report = run_cell(model, all_of(*ycb), heuristic, config);
  ASSERT_EQ(report.methods[0].objects_packed, 2.0);
  const CellLayout layout;
  for (const std::string step : {"00", "01"}) {
    const auto stem = dir / "frames" / ("hm_000_" + step);
    EXPECT_EQ(png_header(stem.string() + "_buffer_depth.png"), (std::array<unsigned, 3>{1280, 960, 16}));
    EXPECT_EQ(png_header(stem.string() + "_box_depth.png"), (std::array<unsigned, 3>{640, 480, 16}));
    EXPECT_EQ(png_header(stem.string() + ".png"), (std::array<unsigned, 3>{1280 + 1280, 960, 8}));
  }
}

TEST(CellRun, BadSettingsAreUsageErrorsNamingTheValue) {
  CellRunConfig config;
  config.world.faults.suction = 1.5;
  try {
    config.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("suction fault rate 1.5 is outside [0, 1)"), std::string::npos) << e.what();
  }
  config = {};
  config.methods.clear();
  EXPECT_THROW(config.validate(), Error);
  config = {};
  config.world.cups.clear();
  EXPECT_THROW(config.validate(), Error);
}

}  // namespace
}  // namespace opapack::cell
