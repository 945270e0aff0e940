#pragma once
/// @file
/// Triangle meshes. Vertices are in metres in the mesh's own frame; faces index vertices
/// counter-clockwise seen from outside (outward normals by the right-hand rule).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace opapack::geometry {

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return (max.array() < min.array()).any(); }
  Eigen::Vector3d extents() const { return empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(max - min); }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& other) {
    if (other.empty()) return;
    extend(other.min);
    extend(other.max);
  }
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< metres
  std::vector<std::array<int, 3>> faces;      ///< indices into vertices, CCW from outside

  Aabb bounds() const;
  /// Surface area in m^2.
  double area() const;
  /// The mesh with every vertex mapped by `transform`.
  TriangleMesh transformed(const Eigen::Isometry3d& transform) const;
  /// Appends another mesh's vertices and faces.
  void append(const TriangleMesh& other);
  /// Merges vertices closer than `tolerance_m` (file formats such as STL store each triangle's
  /// corners separately) and drops faces that reference one vertex twice.
  void weld(double tolerance_m = 1e-9);
};

/// The mesh with at most `max_faces` faces, by vertex clustering: vertices are grouped on a grid
/// (cells from 1/200 of the longest extent up, 25% larger each try, until the faces fit), each
/// group becomes its mean, and faces that collapse or repeat are dropped. Orientation is kept;
/// the result is within one cell diagonal of the mesh. A mesh that fits is returned as it is.
TriangleMesh simplified(const TriangleMesh& mesh, std::size_t max_faces);

/// A triangle's area-weighted normal (length = 2 x area).
Eigen::Vector3d face_cross(const TriangleMesh& mesh, std::size_t face);

}  // namespace opapack::geometry
