#include "opapack/geometry/orientations.hpp"

#include <numbers>

namespace opapack::geometry {

std::vector<Orientation> build_orientations(const std::vector<StablePose>& poses,
                                            const std::vector<const TriangleMesh*>& solid, double cell_m, int max_poses) {
  std::vector<Orientation> out;
  std::vector<TriangleMesh> moved(solid.size());
  std::vector<const TriangleMesh*> moved_pointers;
  for (const auto& mesh : moved) moved_pointers.push_back(&mesh);
  int used_poses = 0;
  for (std::size_t p = 0; p < poses.size() && used_poses < max_poses; ++p) {
    const std::size_t before = out.size();
    for (int yaw = 0; yaw < kYawsPerPose; ++yaw) {
      Orientation o;
      o.pose = static_cast<int>(p);
      o.yaw = yaw;
      o.probability = poses[p].probability;
      o.rotation = Eigen::AngleAxisd(yaw * std::numbers::pi / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                   poses[p].rotation;
      Aabb box;
      for (const auto* mesh : solid) {
        for (const auto& v : mesh->vertices) box.extend(o.rotation * v);
      }
      o.translation = -box.min;
      const Eigen::Isometry3d t = o.transform();
      for (std::size_t m = 0; m < solid.size(); ++m) moved[m] = solid[m]->transformed(t);
      o.maps = rasterize(moved_pointers, cell_m);
      bool duplicate = false;
      for (const auto& kept : out) duplicate = duplicate || kept.maps.same_as(o.maps);
      if (!duplicate) out.push_back(std::move(o));
    }
    if (out.size() > before) ++used_poses;
  }
  return out;
}

}  // namespace opapack::geometry
