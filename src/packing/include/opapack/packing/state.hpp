#pragma once
/// @file
/// The mutable state of one episode: the container heightmap, the placed objects, the buffer
/// and the position in the sequence. Small and copyable; owned by one episode.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/core/rng.hpp"
#include "opapack/geometry/raster.hpp"
#include "opapack/packing/model.hpp"

namespace opapack::packing {

/// A placement: an object in one of its orientations with its footprint's first cell at
/// (x, y) and its lowest point at height z_m (container frame).
struct Placement {
  std::size_t object = 0;  ///< catalog index
  int orientation = 0;     ///< index into ObjectModel::orientations
  int x = 0, y = 0;        ///< cell offset of the footprint
  float z_m = 0;           ///< height of the object's lowest point, metres
  bool operator==(const Placement&) const = default;
};

/// Object frame -> container frame for a placement.
Eigen::Isometry3d placement_pose(const PackingModel& model, const Placement& p);

struct PlacedObject {
  Placement placement;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< object frame -> container frame
  bool inside = true;  ///< false once it fell out of the container (physics mode)
  /// Where a physics simulator saw it come to rest: the maps of its settled convex parts on the
  /// container grid (geometry::rasterize_on_grid). Null while the planned maps at the placement
  /// describe it (no physics, or it settled within 2 mm and 1 degree of its plan). Shared, so
  /// copying a state stays cheap.
  std::shared_ptr<const geometry::GridMaps> settled_maps;
};

/// Cells [x0, x1) x [y0, y1) of the container grid.
struct CellRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

/// The smallest rectangle that holds `a` and `b`. An empty rectangle that starts at the grid's
/// far corner, {nx, ny, 0, 0}, holds nothing and adds nothing: rectangles grow from it.
inline CellRect bounding_union(const CellRect& a, const CellRect& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

/// An object waiting in the buffer. `serial` is unique within an episode, so policies can keep
/// per-object caches across steps.
struct BufferEntry {
  std::size_t object = 0;  ///< catalog index
  std::uint64_t serial = 0;
};

/// Placement height of orientation `maps` with footprint offset (x, y) on heightmap `hc`
/// (nx x ny, row-major over x): max over footprint cells of hc - bottom. The caller checks the
/// footprint is inside the grid.
float placement_height(const std::vector<float>& hc, int ny, const geometry::HeightMaps& maps, int x, int y);

/// Draws `length` catalog indices uniformly with replacement from `pool`.
std::vector<std::size_t> make_sequence(const std::vector<std::size_t>& pool, std::size_t length, Rng& rng);

class PackingState {
 public:
  /// An empty container, the buffer filled with the first `buffer_size` objects of `sequence`.
  PackingState(const PackingModel& model, std::vector<std::size_t> sequence, std::size_t buffer_size = 10);

  const std::vector<float>& heightmap() const { return hc_; }  ///< nx x ny, metres
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  const std::vector<PlacedObject>& placed() const { return placed_; }
  std::vector<PlacedObject>& placed_mutable() { return placed_; }
  const std::vector<BufferEntry>& buffer() const { return buffer_; }
  const std::vector<std::size_t>& sequence() const { return sequence_; }
  std::size_t next_in_sequence() const { return next_; }

  /// Whether a placement is inside the grid and under the lid, at its true placement height.
  bool is_valid(const PackingModel& model, const Placement& p, float tolerance_m = 1e-5f) const;
  /// Raises the heightmap to z + top over the placement's footprint (the part inside the grid)
  /// and records the object.
  void apply(const PackingModel& model, const Placement& p);
  /// Replaces the heightmap wholesale (a simulator rebuilding it from a settled scene).
  void set_heightmap(std::vector<float> hc);
  /// Removes buffer entry `slot` (placed) and appends the next object of the sequence.
  void consume(std::size_t slot);
  /// Removes buffer entry `slot` without taking the next object of the sequence in: a search
  /// that plans over the visible buffer only.
  void remove_from_buffer(std::size_t slot);
  /// Replaces the buffer: a runner that shares one buffer between several containers keeps
  /// each container's state showing it (the state's own sequence is then not used).
  void set_buffer(const std::vector<BufferEntry>& entries) { buffer_ = entries; }

 private:
  void refill();
  std::vector<float> hc_;
  int nx_, ny_;
  std::vector<PlacedObject> placed_;
  std::vector<BufferEntry> buffer_;
  std::vector<std::size_t> sequence_;
  std::size_t next_ = 0;
  std::size_t buffer_size_;
  std::uint64_t next_serial_ = 0;
};

}  // namespace opapack::packing
