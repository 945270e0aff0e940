#include "opapack/geometry/validation.hpp"

#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/geometry/self_intersection.hpp"

namespace opapack::geometry {
namespace {

std::string format_m(double value) { return fmt::format("{:.6g} m", value); }

}  // namespace

void check_finite(const TriangleMesh& mesh, const std::string& source) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    for (int axis = 0; axis < 3; ++axis) {
      if (!std::isfinite(v[axis])) {
        throw_input(source, "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                                fmt::format("{:g}, {:g}, {:g}", v.x(), v.y(), v.z()) + ")");
      }
    }
  }
}

MeshReport validate_mesh(const TriangleMesh& mesh, const std::string& source, const SizeLimits& limits) {
  if (mesh.faces.empty()) throw_input(source, "mesh has no faces");
  check_finite(mesh, source);
  const auto vertex_count = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int index : mesh.faces[f]) {
      if (index < 0 || index >= vertex_count) {
        throw_input(source, "face " + std::to_string(f) + " references vertex " + std::to_string(index) +
                                " but the mesh has " + std::to_string(vertex_count));
      }
    }
  }
  const double extent = mesh.bounds().extents().maxCoeff();
  if (extent > limits.max_extent_m) {
    throw_input(source, "absurd size: largest extent " + format_m(extent) + " exceeds " +
                            format_m(limits.max_extent_m) + " (is the mesh in millimetres?)");
  }
  if (extent < limits.min_extent_m) {
    throw_input(source, "absurd size: largest extent " + format_m(extent) + " is below " +
                            format_m(limits.min_extent_m));
  }

  MeshReport report;
  // A face is degenerate when its area is negligible against the mesh's scale.
  const double area_floor = 1e-12 * extent * extent;
  // Directed edge counts: key (a, b) for the edge a->b; manifold closed meshes have each
  // undirected edge once in each direction.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.faces.size() * 3);
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  };
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3d cross = face_cross(mesh, f);
    if (0.5 * cross.norm() <= area_floor) {
      ++report.degenerate_faces;
      continue;
    }
    const auto& face = mesh.faces[f];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    report.signed_volume_m3 += a.dot(cross) / 6.0;
    for (int e = 0; e < 3; ++e) ++directed[key(face[static_cast<std::size_t>(e)], face[static_cast<std::size_t>((e + 1) % 3)])];
  }
  if (report.degenerate_faces == mesh.faces.size()) {
    throw_input(source, "all " + std::to_string(mesh.faces.size()) + " faces are degenerate (zero area)");
  }
  for (const auto& [edge, count] : directed) {
    const int a = static_cast<int>(edge >> 32), b = static_cast<int>(edge & 0xffffffffu);
    if (a > b && directed.count(key(b, a)) != 0) continue;  // counted from the other side
    const auto reverse = directed.find(key(b, a));
    const int back = reverse == directed.end() ? 0 : reverse->second;
    const int uses = count + back;
    if (uses == 1) {
      ++report.open_edges;
    } else if (uses > 2) {
      ++report.nonmanifold_edges;
    } else if (count != 1) {
      ++report.inconsistent_edges;
    }
  }
  if (report.open_edges > 0) {
    report.warnings.push_back(source + ": mesh is open (" + std::to_string(report.open_edges) +
                              " boundary edges); volume and maps use the fallback");
  }
  if (report.nonmanifold_edges > 0) {
    report.warnings.push_back(source + ": mesh has " + std::to_string(report.nonmanifold_edges) +
                              " non-manifold edges; volume and maps use the fallback");
  }
  if (report.inconsistent_edges > 0) {
    report.warnings.push_back(source + ": " + std::to_string(report.inconsistent_edges) +
                              " edges have inconsistently oriented faces; volume uses the fallback");
  }
  report.self_intersections = count_self_intersections(mesh);
  if (report.self_intersections > 0) {
    report.warnings.push_back(source + ": mesh self-intersects (" + std::to_string(report.self_intersections) +
                              " crossing triangle pairs); volume and maps use the fallback");
  }
  if (report.degenerate_faces > 0) {
    report.warnings.push_back(source + ": " + std::to_string(report.degenerate_faces) + " degenerate faces ignored");
  }
  if (report.open_edges == 0 && report.nonmanifold_edges == 0 && report.inconsistent_edges == 0 &&
      report.signed_volume_m3 <= 0) {
    report.warnings.push_back(source + ": closed mesh has non-positive volume (inverted faces); volume uses the fallback");
  }
  return report;
}

}  // namespace opapack::geometry
