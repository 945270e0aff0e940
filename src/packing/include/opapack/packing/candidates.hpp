#pragma once
/// @file
/// Candidate placements after IR-BPP (Zhao et al. 2023), the action set of the learned policies.
///
/// For each orientation, the map of placement heights over all footprint offsets is cut into
/// level sets (z quantised to the container's z step; offsets over the lid dropped); each level
/// set's outer contours are traced, simplified (Douglas-Peucker, one cell; both as OpenCV 4.6
/// does them, contours.hpp), and their convex vertices become candidates at their exact
/// placement height. All orientations are merged, duplicates removed, and at most
/// `max_candidates` kept, lowest z first.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "opapack/packing/contours.hpp"
#include "opapack/packing/state.hpp"

namespace opapack::packing {

struct CandidateOptions {
  std::size_t max_candidates = 500;
  double simplify_cells = 1.0;  ///< Douglas-Peucker tolerance, in cells
};

/// Appends the candidates of catalog object `object` in `state` to `out` (cleared first),
/// sorted by (z, orientation, x, y).
void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         std::vector<Placement>& out, const CandidateOptions& options = {});

/// The same candidates from placement heights already computed: `z_of(o)` returns orientation
/// o's raw placement heights (nx x ny, index x * ny + y, valid over offset_range()), as
/// BufferOffsetMaps keeps them, so no offset is evaluated twice.
void generate_candidates(const PackingModel& model, const PackingState& state, std::size_t object,
                         const std::function<const float*(std::size_t)>& z_of, std::vector<Placement>& out,
                         const CandidateOptions& options = {});

/// Working memory of a candidate trace, kept by a CandidateCache so that a step allocates nothing.
struct CandidateScratch {
  OuterBorders borders;
  std::vector<BorderPoint> simplified, vertices;  ///< one border after Douglas-Peucker, its convex vertices
  std::vector<std::array<std::size_t, 2>> dp_stack;
  std::vector<char> changed;                      ///< per level: whether it must be traced again
  std::vector<std::int8_t> grid;                  ///< one level set's window, framed, for tracing
  std::vector<std::uint64_t> keys;                ///< the candidates' sort keys
};

/// generate_candidates for the buffered objects of one episode, step after step: an
/// orientation's level set is traced again only when its cells changed since the last call for
/// the same buffered object (BufferEntry::serial); the other level sets keep their contour
/// corners, at their current heights. The placements are exactly generate_candidates' (a test
/// compares them). One per episode and thread; allocates only for objects it has not seen.
class CandidateCache {
 public:
  /// Forgets every object (a new episode).
  void reset();
  /// generate_candidates(model, state, state.buffer()[slot].object, z_of, out, options).
  void generate(const PackingModel& model, const PackingState& state, std::size_t slot,
                const std::function<const float*(std::size_t)>& z_of, std::vector<Placement>& out, const CandidateOptions& options = {});

  /// What is kept of one orientation: each offset's height and level (-1: over the lid) when
  /// last traced, and per level a window of offsets that holds it and its contour corners
  /// (cells x, y).
  struct OrientationLevels {
    bool traced = false;
    std::vector<float> z;
    std::vector<int> level;
    std::size_t levels = 0;  ///< levels in use: the first of `corners` (the rest keep their memory)
    std::vector<CellRect> windows;
    std::vector<int> members;  ///< offsets at each level
    std::vector<std::vector<std::array<int, 2>>> corners;
  };

 private:
  struct Entry {
    std::uint64_t serial = 0;
    bool in_use = false;
    std::vector<OrientationLevels> orientations;
  };
  std::vector<Entry> entries_;
  CandidateScratch scratch_;
};

}  // namespace opapack::packing
