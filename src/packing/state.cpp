#include "opapack/packing/state.hpp"

#include <algorithm>

#include "opapack/core/error.hpp"

namespace opapack::packing {

Eigen::Isometry3d placement_pose(const PackingModel& model, const Placement& p) {
  const double cell = model.config().cell_m;
  const auto& orientation = model.object(p.object).orientations[static_cast<std::size_t>(p.orientation)];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(p.x * cell, p.y * cell, static_cast<double>(p.z_m));
  return pose * orientation.transform();
}

float placement_height(const std::vector<float>& hc, int ny, const geometry::HeightMaps& maps, int x, int y) {
  float z = -geometry::kNoBottom;
  for (int i = 0; i < maps.nx; ++i) {
    const float* row = hc.data() + static_cast<std::ptrdiff_t>(x + i) * ny + y;
    const float* bottom = maps.bottom.data() + static_cast<std::ptrdiff_t>(i) * maps.ny;
    for (int j = 0; j < maps.ny; ++j) z = std::max(z, row[j] - bottom[j]);
  }
  return std::max(z, 0.0f);
}

std::vector<std::size_t> make_sequence(const std::vector<std::size_t>& pool, std::size_t length, Rng& rng) {
  if (pool.empty()) throw_internal("make_sequence: empty pool");
  std::vector<std::size_t> out(length);
  for (auto& index : out) index = pool[rng.uniform_index(pool.size())];
  return out;
}

PackingState::PackingState(const PackingModel& model, std::vector<std::size_t> sequence, std::size_t buffer_size)
    : hc_(model.config().cells(), 0.0f), nx_(model.config().nx()), ny_(model.config().ny()),
      sequence_(std::move(sequence)), buffer_size_(buffer_size) {
  for (std::size_t index : sequence_) {
    if (!model.has(index)) throw_internal("PackingState: sequence holds an object the model was not built for");
  }
  placed_.reserve(sequence_.size());
  buffer_.reserve(buffer_size_);
  refill();
}

void PackingState::refill() {
  while (buffer_.size() < buffer_size_ && next_ < sequence_.size()) {
    buffer_.push_back({sequence_[next_++], next_serial_++});
  }
}

bool PackingState::is_valid(const PackingModel& model, const Placement& p, float tolerance_m) const {
  const ObjectModel& object = model.object(p.object);
  if (p.orientation < 0 || static_cast<std::size_t>(p.orientation) >= object.orientations.size()) return false;
  const auto& maps = object.orientations[static_cast<std::size_t>(p.orientation)].maps;
  if (p.x < 0 || p.y < 0 || p.x + maps.nx > nx_ || p.y + maps.ny > ny_) return false;
  const float z = placement_height(hc_, ny_, maps, p.x, p.y);
  if (std::abs(z - p.z_m) > tolerance_m) return false;
  return static_cast<double>(z + maps.height_m) <= model.config().height_m + static_cast<double>(tolerance_m);
}

void PackingState::apply(const PackingModel& model, const Placement& p) {
  const auto& maps = model.object(p.object).orientations[static_cast<std::size_t>(p.orientation)].maps;
  // Clipped to the grid: a simulator may be handed a placement that hangs over the wall.
  const int i0 = std::max(0, -p.x), i1 = std::min(maps.nx, nx_ - p.x);
  const int j0 = std::max(0, -p.y), j1 = std::min(maps.ny, ny_ - p.y);
  for (int i = i0; i < i1; ++i) {
    float* row = hc_.data() + static_cast<std::ptrdiff_t>(p.x + i) * ny_ + p.y;
    const float* top = maps.top.data() + static_cast<std::ptrdiff_t>(i) * maps.ny;
    for (int j = j0; j < j1; ++j) row[j] = std::max(row[j], p.z_m + top[j]);
  }
  placed_.push_back({p, placement_pose(model, p), true, nullptr});
}

void PackingState::set_heightmap(std::vector<float> hc) {
  if (hc.size() != hc_.size()) throw_internal("PackingState::set_heightmap: wrong size");
  hc_ = std::move(hc);
}

void PackingState::consume(std::size_t slot) {
  remove_from_buffer(slot);
  refill();
}

void PackingState::remove_from_buffer(std::size_t slot) {
  if (slot >= buffer_.size()) throw_internal("PackingState: no buffer slot " + std::to_string(slot));
  buffer_.erase(buffer_.begin() + static_cast<std::ptrdiff_t>(slot));
}

}  // namespace opapack::packing
