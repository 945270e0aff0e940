#pragma once
/// @file
/// Surface point sampling, area-weighted, from an explicit seeded generator.

#include <vector>

#include "opapack/core/rng.hpp"
#include "opapack/geometry/mesh.hpp"

namespace opapack::geometry {

/// `count` points uniformly distributed over the surface of `meshes` (m, their frame).
std::vector<Eigen::Vector3d> sample_surface(const std::vector<const TriangleMesh*>& meshes, std::size_t count, Rng& rng);

}  // namespace opapack::geometry
