#include "opapack/geometry/hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "opapack/core/error.hpp"
#include "opapack/geometry/mass.hpp"

namespace opapack::geometry {

double ConvexHull::volume_m3() const { return surface_mass_properties(mesh).volume_m3; }

ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points, const std::string& source) {
  if (points.size() < 4) throw_input(source, "convex hull needs at least 4 points, got " + std::to_string(points.size()));
  std::vector<coordT> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const auto& p : points) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});

  qhT qh_storage;
  qhT* qh = &qh_storage;
  std::unique_ptr<FILE, int (*)(FILE*)> sink(std::fopen("/dev/null", "w"), &std::fclose);
  qh_zero(qh, sink.get());
  char options[] = "qhull Qs";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, options,
                                  nullptr, sink.get());
  ConvexHull hull;
  if (status == 0) {
    std::map<int, int> vertex_index;  // qhull point id -> hull vertex
    auto hull_vertex = [&](vertexT* vertex) {
      const int id = qh_pointid(qh, vertex->point);
      const auto [it, inserted] = vertex_index.emplace(id, static_cast<int>(hull.mesh.vertices.size()));
      if (inserted) hull.mesh.vertices.push_back(points[static_cast<std::size_t>(id)]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      HullFacet out;
      out.normal = Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]);
      out.offset = -facet->offset;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) { out.polygon.push_back(hull_vertex(vertex)); }
      hull.facets.push_back(std::move(out));
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_count = 0, long_bytes = 0;
  qh_memfreeshort(qh, &long_count, &long_bytes);
  if (status != 0) throw_input(source, "points span no volume (flat or collinear); cannot build a convex hull");

  // Order each facet's vertices counter-clockwise around its outward normal, then fan-triangulate.
  for (auto& facet : hull.facets) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : facet.polygon) centre += hull.mesh.vertices[static_cast<std::size_t>(v)];
    centre /= static_cast<double>(facet.polygon.size());
    const Eigen::Vector3d u = facet.normal.unitOrthogonal();
    const Eigen::Vector3d w = facet.normal.cross(u);
    std::vector<std::pair<double, int>> by_angle;
    for (int v : facet.polygon) {
      const Eigen::Vector3d d = hull.mesh.vertices[static_cast<std::size_t>(v)] - centre;
      by_angle.emplace_back(std::atan2(d.dot(w), d.dot(u)), v);
    }
    std::sort(by_angle.begin(), by_angle.end());
    facet.polygon.clear();
    for (const auto& [angle, v] : by_angle) facet.polygon.push_back(v);
    for (std::size_t k = 1; k + 1 < facet.polygon.size(); ++k) {
      hull.mesh.faces.push_back({facet.polygon[0], facet.polygon[k], facet.polygon[k + 1]});
    }
  }
  return hull;
}

}  // namespace opapack::geometry
