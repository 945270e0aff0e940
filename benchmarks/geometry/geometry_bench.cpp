// Rasterisation and orientation building: the one-off cost of bringing an object into a model.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "bench_context.hpp"
#include "opapack/catalog/catalog.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/raster.hpp"

namespace opapack {
namespace {

const catalog::Catalog& builtin() {
  static const catalog::Catalog c = catalog::builtin_catalog();
  return c;
}

// One orientation's bottom and top maps at 1 cm, for a small builtin object (the mug, 2 parts).
void BM_RasterizeBuiltinMug(benchmark::State& state) {
  const auto& mug = builtin().at("mug_01");
  const auto orientations = mug.orientations(0.01);
  const auto moved = mug.mesh.transformed(orientations[0].transform());
  for (auto _ : state) benchmark::DoNotOptimize(geometry::rasterize({&moved}, 0.01));
  state.counters["triangles"] = static_cast<double>(moved.faces.size());
}
BENCHMARK(BM_RasterizeBuiltinMug)->Unit(benchmark::kMicrosecond);

// A 4000-triangle YCB scan (the mustard bottle), at 1 cm and at 5 mm cells.
void BM_RasterizeYcbScan(benchmark::State& state) {
  const std::filesystem::path file = std::filesystem::path(OPAPACK_YCB_DIR) / "006_mustard_bottle" / "mesh.obj";
  if (!std::filesystem::exists(file)) {
    state.SkipWithError("YCB meshes not found");
    return;
  }
  auto mesh = geometry::load_mesh(file);
  const auto box = mesh.bounds();
  mesh = mesh.transformed(Eigen::Isometry3d(Eigen::Translation3d(-box.min)));
  const double cell = static_cast<double>(state.range(0)) * 1e-4;
  for (auto _ : state) benchmark::DoNotOptimize(geometry::rasterize({&mesh}, cell));
  state.counters["triangles"] = static_cast<double>(mesh.faces.size());
  char label[32];
  std::snprintf(label, sizeof label, "cell %.1f mm", static_cast<double>(state.range(0)) / 10.0);
  state.SetLabel(label);
}
BENCHMARK(BM_RasterizeYcbScan)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

// Every orientation (stable poses x 8 yaws, merged) with maps, for one builtin object.
void BM_BuildOrientationsBuiltin(benchmark::State& state) {
  const auto& bottle = builtin().at("olive_oil_01");
  for (auto _ : state) benchmark::DoNotOptimize(bottle.orientations(0.01));
}
BENCHMARK(BM_BuildOrientationsBuiltin)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace opapack
