#pragma once
/// @file
/// What the learned policies observe, as flat float arrays with documented shapes (torch-free,
/// so the features can be tested and stored in the replay memory without LibTorch).
///
/// Every height is divided by the container height H and every volume by the container volume
/// V (times 10, so a typical object is near 0.1-1). Grids are nx x ny, row-major over x.
///
/// Per state (BufferObservation):
///  - maps [kMaps, nx, ny]: H_C, H_G (highest packed fragile object), then one map per partner
///    class (kPartnerFlags: highest packed object with that flag). The avoidance map of buffered
///    object b is H_D^b = max over the classes b must avoid (its `partners` row) of those maps;
///    this equals the definition because avoidance is an OR over rules. Partners come from the
///    model's rules that pair two of these flags; category and id rules have no map.
///  - per buffer slot (rows beyond the buffered objects are zero): the catalog object, whether
///    any placement fits, and a fit summary [kSummary]: fits, lowest placement height / H,
///    smallest heightmap increase / object volume / 4, share of orientations that fit,
///    volume * 10 / V (kGeometricSummary columns); then (zero unless
///    ObserverOptions::clearance_summary) its clearance from what it must avoid,
///    over every fitting offset of every orientation, with the test of place feature 12 (a
///    must-avoid top above z - d_close within the footprint grown by ceil(d_close / cell)):
///    whether any offset is clear, the share of clear offsets, and the smallest heightmap
///    increase of a clear offset / object volume / 4 (1 when none is clear).
/// Per object (ObjectTable, constant): kPoints surface points [points, 3] (object frame,
///  centred on its bounding box, divided by the container's largest side), properties
///  [kProps] = fragile, soft, sharp, density level / 5, volume * 10 / V, and partners
///  [kPartnerFlags] (1 where b must avoid objects with that flag).
/// Per candidate of the chosen object (CandidateObservation):
///  - pose [kPose]: footprint x and y extent / container side, height / H, stable-pose
///    probability, pose index / 4;
///  - place [kPlace]: kGeometricPlace geometric features (footprint centre x, y / side, z / H,
///    top / H, heightmap increase * 10 / V, increase minus object volume * 10 / V, share of
///    covered cells in contact, mean gap under the object / H, walls touched / 4, on the
///    floor), then the property features read from the maps (share of covered cells resting
///    on a fragile top, share above any fragile object, whether and where within d_close
///    (footprint grown by ceil(d_close / cell)) a must-avoid object reaches z - d_close, the
///    same one cell farther, and the highest such excess / H).

#include <array>
#include <cstdint>
#include <vector>

#include "opapack/packing/candidates.hpp"
#include "opapack/packing/model.hpp"
#include "opapack/packing/offsets.hpp"
#include "opapack/packing/state.hpp"
#include "opapack/properties/properties.hpp"

namespace opapack::learning {

inline constexpr int kPartnerFlagCount = 7;
/// The flags that take part in an avoidance rule, in the order of the partner maps.
inline constexpr std::array<properties::Flag, kPartnerFlagCount> kPartnerFlags = {
    properties::Flag::kSoft,   properties::Flag::kSharp,    properties::Flag::kMedicine,
    properties::Flag::kEdible, properties::Flag::kHouseholdChemical, properties::Flag::kIgnition,
    properties::Flag::kFlammable};
inline constexpr int kMaps = 2 + kPartnerFlagCount;
inline constexpr int kGeometricSummary = 5;
inline constexpr int kSummary = kGeometricSummary + 3;
inline constexpr int kProps = 5;
inline constexpr int kPose = 5;
inline constexpr int kGeometricPlace = 10;
inline constexpr int kPlace = kGeometricPlace + 6;

/// The constant per-object inputs, one row per object of the packing model.
struct ObjectTable {
  int points = 0;
  std::vector<float> surface_points;  ///< [rows, points, 3]
  std::vector<float> props;           ///< [rows, kProps]
  std::vector<float> partners;        ///< [rows, kPartnerFlagCount]
  std::vector<int> row_of;            ///< catalog index -> row, -1 when not in the model
  std::size_t rows() const { return props.size() / kProps; }
};

/// Samples `points` surface points per object with a generator seeded from the catalog index,
/// so the table is the same for every run and thread count.
/// @throws Error(kUsage) when points < 1.
ObjectTable build_object_table(const packing::PackingModel& model, int points);

struct BufferObservation {
  std::size_t slots = 0;           ///< buffer capacity k; arrays are sized for it
  std::size_t count = 0;           ///< buffered objects, <= slots
  std::vector<float> maps;         ///< [kMaps, nx, ny]
  std::vector<int> object_rows;    ///< [slots], ObjectTable row or -1
  std::vector<std::uint8_t> fits;  ///< [slots]
  std::vector<float> summary;      ///< [slots, kSummary]
  bool any_fits() const;
};

/// H_D^b of every buffer slot of `observation`: [observation.slots, nx, ny], divided by H like
/// its maps; zero for empty slots and where nothing the slot's object must avoid is packed.
void avoidance_maps(const BufferObservation& observation, const ObjectTable& table, std::vector<float>& out);

struct CandidateObservation {
  std::vector<packing::Placement> placements;  ///< n, from packing::generate_candidates (the replay memory drops them)
  std::vector<float> pose;                     ///< [n, kPose]
  std::vector<float> place;                    ///< [n, kPlace]
  std::size_t size() const { return pose.size() / kPose; }
};

struct ObserverOptions {
  double close_distance_m = 0.01;      ///< d_close of the avoidance features
  double contact_tolerance_m = 0.001;  ///< a bottom this close to H_C is in contact
  std::size_t max_candidates = 500;
  /// Fill the clearance summary columns (about half of an observation's time); nets without map
  /// encoders ignore them, so their policies leave this off.
  bool clearance_summary = true;
};

/// Builds observations for one episode at a time; keeps incremental offset maps between calls.
class Observer {
 public:
  /// Keeps references to `model` and `table`, which must outlive it.
  Observer(const packing::PackingModel& model, const ObjectTable& table, const ObserverOptions& options = {});
  /// Starts an episode.
  void reset(const packing::PackingState& state);
  /// The state's maps and buffer features. H_C is the state's heightmap and H_G and the partner
  /// maps come from packing::scene_footprints, so in physics mode all of them show the settled
  /// scene.
  void observe(const packing::PackingState& state, BufferObservation& out);
  /// The candidate placements of buffer slot `slot` and their features; empty when none fits.
  /// `observation` must come from observe() of the same state (its offset maps are reused).
  void observe_candidates(const packing::PackingState& state, const BufferObservation& observation, std::size_t slot,
                          CandidateObservation& out) const;
  /// observe_candidates' placements alone, without their features (about a third of its time).
  void candidate_placements(const packing::PackingState& state, std::size_t slot, std::vector<packing::Placement>& out) const;

 private:
  const packing::PackingModel& model_;
  const ObjectTable& table_;
  ObserverOptions options_;
  /// Window maxima of the dilated H_D^b over a footprint of fx x fy cells, for objects avoiding
  /// the classes `partners`; nullptr when none of those classes is packed. Buffered objects share
  /// partner sets and footprint sizes, so observe() computes each once per step.
  const float* clearance_window(std::uint32_t partners, int fx, int fy, const std::vector<float>& maps);

  struct WindowKey {
    std::uint32_t partners;
    int fx, fy;
  };
  packing::BufferOffsetMaps offsets_{true};
  // This step's caches; clear() keeps their capacity, so steady steps do not allocate.
  std::vector<std::uint32_t> dilated_keys_;  ///< partner sets with something packed
  std::vector<std::uint32_t> empty_keys_;    ///< partner sets with nothing packed
  std::vector<float> dilated_;               ///< [dilated_keys_, nx, ny]
  std::vector<WindowKey> window_keys_;
  std::vector<float> windows_;         ///< [window_keys_, nx, ny]
  std::vector<float> windows_source_;  ///< the partner maps the keys above were made from
  std::vector<float> avoid_, window_rows_, window_scratch_;
  mutable std::vector<float> candidate_avoid_;  ///< observe_candidates' H_D^b, kept to allocate once
  mutable packing::CandidateCache candidates_;  ///< level sets traced at earlier steps of the episode
};

}  // namespace opapack::learning
