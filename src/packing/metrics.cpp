#include "opapack/packing/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "opapack/geometry/distance.hpp"
#include "opapack/packing/candidates.hpp"
#include "opapack/packing/property_maps.hpp"

namespace opapack::packing {

SupportGraph support_graph(const std::vector<GridFootprint>& objects, const std::vector<double>& weights_kg,
                           double contact_tolerance_m) {
  const auto n = objects.size();
  SupportGraph graph;
  graph.support.resize(n);
  graph.load_kg.assign(n, 0.0);
  const auto tol = static_cast<float>(contact_tolerance_m);
  // Highest first: an object only rests on objects later in this order, so loads flow one way.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return objects[static_cast<std::size_t>(a)].z > objects[static_cast<std::size_t>(b)].z ||
           (objects[static_cast<std::size_t>(a)].z == objects[static_cast<std::size_t>(b)].z && a > b);
  });
  std::vector<int> rank(n);
  for (std::size_t r = 0; r < n; ++r) rank[static_cast<std::size_t>(order[r])] = static_cast<int>(r);

  std::vector<std::pair<int, double>> contacts;  // (supporter, contact cells)
  std::vector<std::size_t> below;               // lower objects whose cells overlap the top one's, by index
  for (std::size_t r = 0; r < n; ++r) {
    const int b = order[r];
    const GridFootprint& top_object = objects[static_cast<std::size_t>(b)];
    contacts.clear();
    below.clear();
    for (std::size_t a = 0; a < n; ++a) {
      const GridFootprint& o = objects[a];
      if (rank[a] > static_cast<int>(r) && o.x < top_object.x + top_object.nx && top_object.x < o.x + o.nx && o.y < top_object.y + top_object.ny &&
          top_object.y < o.y + o.ny) {
        below.push_back(a);
      }
    }
    auto add = [&](int supporter) {
      for (auto& c : contacts) {
        if (c.first == supporter) {
          c.second += 1;
          return;
        }
      }
      contacts.emplace_back(supporter, 1.0);
    };
    for (int i = 0; i < top_object.nx; ++i) {
      for (int j = 0; j < top_object.ny; ++j) {
        if (!top_object.maps->covers(i, j)) continue;
        const float bottom = top_object.bottom(i, j);
        const int cx = top_object.x + i, cy = top_object.y + j;
        if (bottom <= tol) add(-1);
        for (const std::size_t a : below) {
          const GridFootprint& lower = objects[a];
          const int ai = cx - lower.x, aj = cy - lower.y;
          if (ai < 0 || aj < 0 || ai >= lower.nx || aj >= lower.ny || !lower.maps->covers(ai, aj)) continue;
          if (std::abs(bottom - lower.top(ai, aj)) <= tol) add(static_cast<int>(a));
        }
      }
    }
    const double total_cells = std::accumulate(contacts.begin(), contacts.end(), 0.0,
                                               [](double s, const auto& c) { return s + c.second; });
    const double passed = weights_kg[static_cast<std::size_t>(b)] + graph.load_kg[static_cast<std::size_t>(b)];
    for (const auto& [supporter, cells] : contacts) {
      const double share = cells / total_cells;
      graph.support[static_cast<std::size_t>(b)].supporters.emplace_back(supporter, share);
      if (supporter >= 0) graph.load_kg[static_cast<std::size_t>(supporter)] += share * passed;
    }
  }
  return graph;
}

SupportGraph scene_support_graph(const PackingModel& model, const std::vector<PlacedObject>& placed,
                                 double contact_tolerance_m) {
  std::vector<double> weights;
  weights.reserve(placed.size());
  for (const auto& p : placed) weights.push_back(p.inside ? model.object(p.placement.object).weight_kg : 0.0);
  return support_graph(scene_footprints(model, placed), weights, contact_tolerance_m);
}

std::vector<int> load_receivers(const SupportGraph& graph, int b) {
  std::vector<int> out, stack{b};
  std::vector<char> seen(graph.support.size(), 0);
  while (!stack.empty()) {
    const int current = stack.back();
    stack.pop_back();
    for (const auto& [supporter, share] : graph.support[static_cast<std::size_t>(current)].supporters) {
      if (supporter < 0 || share <= 0 || seen[static_cast<std::size_t>(supporter)]) continue;
      seen[static_cast<std::size_t>(supporter)] = 1;
      out.push_back(supporter);
      stack.push_back(supporter);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

geometry::Aabb world_bounds(const geometry::Aabb& local, const Eigen::Isometry3d& pose) {
  geometry::Aabb out;
  for (int corner = 0; corner < 8; ++corner) {
    out.extend(pose * Eigen::Vector3d(corner & 1 ? local.max.x() : local.min.x(), corner & 2 ? local.max.y() : local.min.y(),
                                      corner & 4 ? local.max.z() : local.min.z()));
  }
  return out;
}

double aabb_gap(const geometry::Aabb& a, const geometry::Aabb& b) {
  const Eigen::Vector3d gap = (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0);
  return gap.norm();
}

}  // namespace

double object_distance(const PackingModel& model, const PlacedObject& a, const PlacedObject& b, double cutoff_m) {
  const ObjectModel& oa = model.object(a.placement.object);
  const ObjectModel& ob = model.object(b.placement.object);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pa : oa.part_shapes) {
    const geometry::Aabb box_a = world_bounds(pa.bounds(), a.pose);
    for (const auto& pb : ob.part_shapes) {
      if (aabb_gap(box_a, world_bounds(pb.bounds(), b.pose)) > cutoff_m) continue;
      best = std::min(best, geometry::convex_distance(pa, a.pose, pb, b.pose));
      if (best <= 0) return 0;
    }
  }
  return best;
}

std::vector<ClosePair> close_pairs(const PackingModel& model, const std::vector<PlacedObject>& placed, double close_distance_m) {
  std::vector<ClosePair> out;
  const std::size_t n = placed.size();
  std::vector<geometry::Aabb> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& part : model.object(placed[i].placement.object).part_shapes) {
      boxes[i].extend(world_bounds(part.bounds(), placed[i].pose));
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (!placed[a].inside) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!placed[b].inside || aabb_gap(boxes[a], boxes[b]) > close_distance_m) continue;
      const double distance = object_distance(model, placed[a], placed[b], close_distance_m);
      if (distance <= close_distance_m) {
        out.push_back({static_cast<int>(a), static_cast<int>(b), std::max(0.0, distance),
                       model.avoidance_mask(placed[a].placement.object, placed[b].placement.object)});
      }
    }
  }
  return out;
}

bool near_avoided_object(const PackingModel& model, const PlacedObject& object, const std::vector<PlacedObject>& placed,
                         double close_distance_m, std::size_t skip) {
  if (!model.has_partners(object.placement.object)) return false;
  for (std::size_t j = 0; j < placed.size(); ++j) {
    if (j == skip || !placed[j].inside || !model.must_avoid(object.placement.object, placed[j].placement.object)) continue;
    if (object_distance(model, object, placed[j], close_distance_m) <= close_distance_m) return true;
  }
  return false;
}

bool breaks_avoidance(const PackingModel& model, const PackingState& state, const Placement& placement,
                      double close_distance_m) {
  return near_avoided_object(model, {placement, placement_pose(model, placement), true, nullptr}, state.placed(), close_distance_m);
}

bool safe_placement_exists(const PackingModel& model, const PackingState& state, double close_distance_m,
                           std::vector<Placement>& scratch) {
  for (const auto& entry : state.buffer()) {
    generate_candidates(model, state, entry.object, scratch);
    for (const auto& placement : scratch) {
      if (!breaks_avoidance(model, state, placement, close_distance_m)) return true;
    }
  }
  return false;
}

void AvoidanceAudit::record(const PackingModel& model, const PackingState& state, const Decision& decision) {
  if (decision.status != DecisionStatus::kPlace || !breaks_avoidance(model, state, decision.placement, close_distance_m_)) return;
  ++(safe_placement_exists(model, state, close_distance_m_, scratch_) ? avoidable_ : forced_);
}

GridFootprint footprint_of(const PackingModel& model, const PlacedObject& placed) {
  if (placed.settled_maps) {
    const auto& s = *placed.settled_maps;
    return {s.x, s.y, s.maps.nx, s.maps.ny, s.z, &s.maps};
  }
  const auto& p = placed.placement;
  const auto& maps = model.object(p.object).orientations[static_cast<std::size_t>(p.orientation)].maps;
  return {p.x, p.y, maps.nx, maps.ny, p.z_m, &maps};
}

std::vector<GridFootprint> scene_footprints(const PackingModel& model, const std::vector<PlacedObject>& placed) {
  std::vector<GridFootprint> out;
  out.reserve(placed.size());
  for (const auto& p : placed) {
    out.push_back(footprint_of(model, p));
    if (!p.inside) out.back().nx = out.back().ny = 0;
  }
  return out;
}

SequenceMetrics compute_metrics(const PackingModel& model, const EpisodeResult& episode, const MetricsConfig& config) {
  SequenceMetrics m;
  const auto& placed = episode.final_state.placed();
  m.sequence_length = static_cast<int>(episode.final_state.sequence().size());
  double volume = 0;
  for (const auto& p : placed) {
    const ObjectModel& object = model.object(p.placement.object);
    if (!p.inside) continue;
    volume += object.volume_m3;
    ++m.objects_packed;
  }
  m.compactness = volume / model.config().volume_m3();
  m.close_pairs_by_rule.assign(model.rules().avoid.size(), 0);
  for (const auto& pair : close_pairs(model, placed, config.close_distance_m)) {
    ++m.close_pairs;
    if (pair.avoidance_mask != 0) ++m.close_avoidance_pairs;
    for (std::size_t r = 0; r < m.close_pairs_by_rule.size(); ++r) m.close_pairs_by_rule[r] += static_cast<int>((pair.avoidance_mask >> r) & 1u);
  }
  m.avoidance_ok = m.close_avoidance_pairs == 0;
  const SupportGraph graph = scene_support_graph(model, placed, config.contact_tolerance_m);
  double fragile_load = 0, fragile_contact = 0;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    if (!placed[i].inside || !model.object(placed[i].placement.object).object->properties.fragile) continue;
    ++m.fragile_packed;
    fragile_load += graph.load_kg[i];
    if (episode.contact_load_kg) fragile_contact += (*episode.contact_load_kg)[i];
    m.max_load_fragile_kg = std::max(m.max_load_fragile_kg, graph.load_kg[i]);
  }
  if (m.fragile_packed > 0) {
    m.pressure_fragile_kg = fragile_load / m.fragile_packed;
    if (episode.contact_load_kg) m.pressure_fragile_contact_kg = fragile_contact / m.fragile_packed;
  }
  m.decisions = static_cast<int>(episode.decision_ms.size());
  if (m.decisions > 0) {
    m.decision_ms = std::accumulate(episode.decision_ms.begin(), episode.decision_ms.end(), 0.0) / m.decisions;
  }
  m.settles = static_cast<int>(episode.settle_ms.size());
  if (m.settles > 0) m.settle_ms = std::accumulate(episode.settle_ms.begin(), episode.settle_ms.end(), 0.0) / m.settles;
  m.fallen = episode.fallen;
  m.moved = episode.moved;
  return m;
}

}  // namespace opapack::packing
