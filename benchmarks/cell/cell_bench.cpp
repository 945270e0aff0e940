// Perception costs of the robot cell, per stage, on YCB scans as the buffer camera sees them:
// preparing a model for registration (once per object), estimating one pose, identifying one
// scan against the templates. Target: perception and planning at most 2 s per step on one core.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <numbers>

#include "bench_context.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/cell/identification.hpp"
#include "opapack/cell/pose_estimation.hpp"

namespace opapack::cell {
namespace {

const catalog::Catalog* ycb() {
  static const std::unique_ptr<catalog::Catalog> c = [] {
    const std::filesystem::path dir = OPAPACK_YCB_DIR;
    if (!std::filesystem::exists(dir)) return std::unique_ptr<catalog::Catalog>();
    return std::make_unique<catalog::Catalog>(catalog::import_ycb(dir, catalog::default_ycb_properties()));
  }();
  return c.get();
}

const char* const kObjects[] = {"ycb_003_cracker_box", "ycb_006_mustard_bottle", "ycb_035_power_drill"};

// The object in its most probable stable pose in the first region, as the buffer camera sees it.
std::vector<Eigen::Vector3d> scan_of(const catalog::CatalogObject& object, const CellLayout& layout) {
  const Eigen::Isometry3d pose = resting_pose(object, 0, 0.4, layout.regions.front().centre());
  const DepthImage image = render_depth({PosedMesh(object.mesh, pose)}, layout.buffer_intrinsics, layout.buffer_camera);
  return world_points(with_noise(image, DepthNoise{}, 1), layout.buffer_intrinsics, layout.buffer_camera);
}

void BM_PrepareModel(benchmark::State& state) {
  if (ycb() == nullptr) return state.SkipWithError("YCB meshes not found");
  const auto& object = ycb()->at(kObjects[state.range(0)]);
  for (auto _ : state) benchmark::DoNotOptimize(prepare_model({&object.mesh}));
  state.SetLabel(object.id);
}
BENCHMARK(BM_PrepareModel)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// Arguments: the object, the voxel (0.1 mm) and RANSAC's iteration cap (thousands).
void BM_EstimatePose(benchmark::State& state) {
  if (ycb() == nullptr) return state.SkipWithError("YCB meshes not found");
  const auto& object = ycb()->at(kObjects[state.range(0)]);
  const auto scan = scan_of(object, CellLayout{});
  PoseEstimationConfig config;
  config.voxel_m = static_cast<double>(state.range(1)) * 1e-4;
  config.ransac_iterations = static_cast<int>(state.range(2)) * 1000;
  const auto prepared = prepare_model({&object.mesh}, config);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_pose(scan, *prepared, config));
  state.SetLabel(object.id + ", " + std::to_string(scan.size()) + " scan points");
}
BENCHMARK(BM_EstimatePose)->ArgsProduct({{0, 1, 2}, {20, 30}, {200, 20}})->Unit(benchmark::kMillisecond);

void BM_Identify(benchmark::State& state) {
  if (ycb() == nullptr) return state.SkipWithError("YCB meshes not found");
  static const TemplateIdentifier identifier(*ycb(), [] {
    std::vector<std::size_t> all(ycb()->size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }(), CellLayout{});
  const auto scan = scan_of(ycb()->at(kObjects[0]), CellLayout{});
  for (auto _ : state) benchmark::DoNotOptimize(identifier.identify(scan));
  state.SetLabel(std::to_string(identifier.templates()) + " templates");
}
BENCHMARK(BM_Identify)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace opapack::cell
