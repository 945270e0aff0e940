#pragma once
/// @file
/// Placement height and covered-height sums over the footprint offsets of one orientation: the
/// inner loops shared by the heuristics and the candidate generator. Output arrays are
/// nx x ny (the container grid); the value for offset (x, y) is at x * ny + y.
///
/// The loops run over blocks of offsets along y outside and the footprint's covered cells
/// inside, each block's heights and sums held in vector registers.

#include <array>
#include <cstdint>
#include <vector>

#include "opapack/packing/model.hpp"
#include "opapack/packing/state.hpp"

namespace opapack::packing {

/// All offsets that keep the footprint inside the grid (empty when it does not fit at all).
CellRect offset_range(int nx, int ny, const geometry::HeightMaps& maps);

/// Offsets whose footprint overlaps the cells `changed`, within offset_range().
CellRect affected_offsets(int nx, int ny, const geometry::HeightMaps& maps, const CellRect& changed);

/// The highest placement height z that keeps an orientation under the lid (z + height <= lid),
/// with 10 um of slack for float rounding.
float z_limit(double lid_m, const geometry::HeightMaps& maps);

/// The hm score of a placement at height z: the sum over its covered cells of the heightmap's
/// rise (z + top - hc), from the orientation's cell count and sum of tops and the offset's
/// covered_sum (sum of hc), in metres x cells.
inline float heightmap_increase(const FootprintCells& footprint, float z, float covered_sum) {
  return static_cast<float>(footprint.cells.size()) * z + footprint.sum_top - covered_sum;
}

/// Fills z[x * ny + y] with the raw placement height max(0, max(hc - bottom)) for every offset
/// in `offsets`, and, when `covered_sum` is not null, the sum of hc over the covered cells, from
/// which heightmap_increase() gives the hm score (every covered cell ends at z + top >= hc); each
/// sum adds its cells in the footprint's cell order, so any rectangle of offsets gives the same
/// values as the whole offset_range(). Offsets outside `offsets` are left as they are.
/// Allocates nothing.
/// @throws Error(kInternal) when `footprint` was indexed for rows other than `ny` cells long.
void evaluate_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                      float* z, float* covered_sum);

/// The same values as evaluate_offsets() on `hc`, to the bit, when z already holds the heights
/// for the heightmap before a change whose cells all lie in `changed` and all rose: only the
/// footprint rows that can see a changed row are folded into the old heights (a max over the
/// other cells is the old one). The covered sums are added whole. Allocates nothing.
/// @throws Error(kInternal) when `footprint` was indexed for rows other than `ny` cells long.
void raise_offsets(const std::vector<float>& hc, int ny, const FootprintCells& footprint, const CellRect& offsets,
                   const CellRect& changed, float* z, float* covered_sum);

/// The offset maps of every buffered object (placement height z and, optionally, the covered-height
/// sum, per orientation, nx x ny each), kept across the decisions of one episode: after a
/// placement only the offsets whose footprint sees a changed cell are evaluated again, so the
/// maps equal a fresh evaluation wherever an orientation fits. Shared by the heuristics
/// and the learned policies' object features. All memory is allocated in reset(), none in update().
class BufferOffsetMaps {
 public:
  explicit BufferOffsetMaps(bool with_covered_sum) : with_covered_sum_(with_covered_sum) {}
  /// Sizes the scratch for `state`'s buffer and forgets every cached object.
  void reset(const PackingModel& model, const PackingState& state);
  /// Brings the maps of every buffered object up to date with `state`'s heightmap.
  /// @throws Error(kInternal) when the buffer grew past its size at reset().
  void update(const PackingModel& model, const PackingState& state);
  /// Raw placement heights of buffer slot `slot`'s orientation `o`, metres, index x * ny + y;
  /// valid after update() for offsets within offset_range() whose height is at most
  /// z_limit(lid, maps). A height above that limit may be lower than the true one but is still
  /// above the limit: while the heightmap only rises, offsets that cannot fit under the lid are
  /// no longer updated once a whole border row or column of them is. Read z > limit as "does
  /// not fit" and nothing more.
  const float* z(std::size_t slot, std::size_t o) const;
  /// A rectangle within offset_range() outside which no offset of slot `slot`'s orientation `o`
  /// fits under the lid: scans may start and end there.
  const CellRect& fitting_range(std::size_t slot, std::size_t o) const;
  /// Covered-height sums, same layout, valid where z() is at most the limit; nullptr when built
  /// without them.
  const float* covered_sum(std::size_t slot, std::size_t o) const;

 private:
  struct Entry {
    bool in_use = false;
    std::uint64_t serial = 0;
    std::vector<float> z, covered_sum;
    /// Per orientation, the offsets that rises still update: outside it, z is above the lid.
    std::array<CellRect, kMaxOrientations> live{};
  };
  void refresh(const ObjectModel& object, double lid_m, Entry& entry, bool fresh, const std::vector<float>& hc,
               const CellRect& changed, bool monotone);

  bool with_covered_sum_;
  int nx_ = 0, ny_ = 0;
  std::size_t cells_ = 0;
  std::vector<Entry> entries_;
  std::vector<std::size_t> slot_entry_;  ///< buffer slot -> entry, after update()
  std::vector<float> seen_hc_;
  CellRect occupied_;  ///< holds every cell of seen_hc_ that is not 0 (it may be larger)
};

}  // namespace opapack::packing
