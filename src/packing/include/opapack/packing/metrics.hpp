#pragma once
/// @file
/// Packing metrics, per sequence (see docs/metrics.md for the definitions).
///  - compactness: volume of the objects inside the container / container volume;
///  - close pairs: objects whose convex parts come within d_close (default 1 cm) of each other;
///  - avoidance: a sequence passes when no close pair is in an avoidance relation;
///  - support graph and loads: B rests on A where B's bottom meets A's top in a grid cell; each
///    object passes its weight plus its load to its supporters in proportion to contact cells;
///  - pressure on fragile objects: mean load (kg) over the fragile objects packed.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "opapack/packing/runner.hpp"

namespace opapack::packing {

struct MetricsConfig {
  double close_distance_m = 0.01;      ///< d_close
  double contact_tolerance_m = 0.001;  ///< a bottom within this of a top is in contact
};

/// An object's bottom and top surfaces on the container grid, container frame, metres: a view of
/// maps owned elsewhere (an orientation's planned maps, or a simulator's geometry::GridMaps),
/// placed at a cell offset and a height.
struct GridFootprint {
  int x = 0, y = 0, nx = 0, ny = 0;  ///< covered cells [x, x+nx) x [y, y+ny)
  float z = 0;                       ///< offset added to the maps below
  const geometry::HeightMaps* maps = nullptr;
  float bottom(int i, int j) const { return z + maps->bottom[maps->index(i, j)]; }
  float top(int i, int j) const { return z + maps->top[maps->index(i, j)]; }
};

/// One object's supporters with the share of its load each takes. -1 stands for the floor.
struct Support {
  std::vector<std::pair<int, double>> supporters;
};

struct SupportGraph {
  std::vector<Support> support;  ///< per placed object
  std::vector<double> load_kg;   ///< weight each object carries from the objects above it
};

/// Builds the support graph and the loads of `objects` (weights in kg, same order).
SupportGraph support_graph(const std::vector<GridFootprint>& objects, const std::vector<double>& weights_kg,
                           double contact_tolerance_m);

/// The support graph of the scene (scene_footprints: settled where a simulator moved objects);
/// objects that fell out weigh nothing and rest on nothing.
SupportGraph scene_support_graph(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                 double contact_tolerance_m);

/// Indices of the objects that receive any part of object `b`'s weight, directly or through
/// the objects below it (for the N_frag term of the reward).
std::vector<int> load_receivers(const SupportGraph& graph, int b);

struct ClosePair {
  int a = 0, b = 0;            ///< indices into the placed objects
  double distance_m = 0;
  std::uint32_t avoidance_mask = 0;  ///< bit r set when rule r of the model's rules().avoid relates them
};

/// Distance between two placed objects' convex parts, metres (0 when they touch or overlap), or
/// +infinity when their bounding boxes are already farther apart than `cutoff_m`.
double object_distance(const PackingModel& model, const PlacedObject& a, const PlacedObject& b, double cutoff_m);

/// Pairs of placed objects (inside the container) within `close_distance_m`, by convex parts.
std::vector<ClosePair> close_pairs(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                   double close_distance_m);

/// Whether `object` comes within `close_distance_m` of an object of `placed` (inside the
/// container, other than index `skip`) that it must avoid: the avoidance metric's test, by exact
/// distances of convex parts. The reward's avoidance term and the audit below share it.
bool near_avoided_object(const PackingModel& model, const PlacedObject& object, const std::vector<PlacedObject>& placed,
                         double close_distance_m, std::size_t skip = static_cast<std::size_t>(-1));

/// Whether `placement`, made in `state`, would bring its object within `close_distance_m` of a
/// packed object it must avoid (near_avoided_object).
bool breaks_avoidance(const PackingModel& model, const PackingState& state, const Placement& placement,
                      double close_distance_m);

/// Whether any candidate placement (generate_candidates) of any buffered object keeps clear of
/// every packed object it must avoid. `scratch` holds candidates between calls.
bool safe_placement_exists(const PackingModel& model, const PackingState& state, double close_distance_m,
                           std::vector<Placement>& scratch);

/// Tells a policy's avoidance mistakes from dead ends: each placement that breaks an avoidance
/// pair is avoidable when some buffered object had a candidate that keeps clear, else forced.
/// The search over candidates runs only for the placements that break a pair.
class AvoidanceAudit {
 public:
  explicit AvoidanceAudit(double close_distance_m) : close_distance_m_(close_distance_m) {}
  /// Records one decision made in `state` (before it is executed).
  void record(const PackingModel& model, const PackingState& state, const Decision& decision);
  int avoidable() const { return avoidable_; }
  int forced() const { return forced_; }

 private:
  double close_distance_m_;
  int avoidable_ = 0, forced_ = 0;
  std::vector<Placement> scratch_;
};

/// One box's figures in a packing into several boxes.
struct BoxMetrics {
  double compactness = 0;
  int objects_packed = 0;
  int close_avoidance_pairs = 0;
  bool avoidance_ok = true;
  double pressure_fragile_kg = std::numeric_limits<double>::quiet_NaN();  ///< NaN without fragile objects
};

struct SequenceMetrics {
  /// With several boxes: the mean over the boxes used (compute_box_metrics).
  double compactness = 0;
  int objects_packed = 0;
  int sequence_length = 0;
  int close_pairs = 0;
  int close_avoidance_pairs = 0;
  /// Per rule of the model's rules().avoid, in order: close pairs it relates.
  std::vector<int> close_pairs_by_rule;
  bool avoidance_ok = true;
  int fragile_packed = 0;
  /// Mean load on fragile objects, kg; NaN when none was packed (left out of averages).
  double pressure_fragile_kg = std::numeric_limits<double>::quiet_NaN();
  double max_load_fragile_kg = 0;
  /// Mean contact load on fragile objects from a physics simulator, kg; NaN without physics.
  double pressure_fragile_contact_kg = std::numeric_limits<double>::quiet_NaN();
  double decision_ms = 0;  ///< mean wall time per decision
  int decisions = 0;
  double settle_ms = 0;  ///< mean wall time of the simulator's execution of a placement (physics: the settle)
  int settles = 0;       ///< placements executed
  int fallen = 0;
  int moved = 0;
  /// From an AvoidanceAudit when the run audits avoidance, else -1: placements that broke an
  /// avoidance pair although a safe one existed, and those that had no safe option.
  int unsafe_avoidable = -1;
  int unsafe_forced = -1;
  /// Hard safety: objects left in the buffer at the end that had a valid placement but no safe
  /// one (unsafe_only_slots), by catalog id; always empty without hard safety.
  std::vector<std::string> set_aside_ids;
  /// Several boxes (`--boxes`; else 1, NaN and empty): the boxes used, the mean compactness of
  /// every box but the last, and each box's figures. Counts above sum over the boxes, and
  /// avoidance_ok holds when it holds in every box.
  int boxes_used = 1;
  double compactness_closed = std::numeric_limits<double>::quiet_NaN();
  std::vector<BoxMetrics> boxes;
};

/// Where a placed object is on the grid: its settled maps when a simulator recorded them
/// (PlacedObject::settled_maps), else its planned maps at its placement; the whole footprint,
/// fallen out or not. It points into `placed` and `model`.
GridFootprint footprint_of(const PackingModel& model, const PlacedObject& placed);

/// footprint_of every placed object, in order, with an empty footprint (nx = ny = 0) for the
/// objects that fell out.
std::vector<GridFootprint> scene_footprints(const PackingModel& model, const std::vector<PlacedObject>& placed);

SequenceMetrics compute_metrics(const PackingModel& model, const EpisodeResult& episode, const MetricsConfig& config = {});

}  // namespace opapack::packing
