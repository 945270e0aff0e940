#pragma once
/// @file
/// Identifying a buffered object from its scan alone. The paper matches CLIP features of RGB
/// patches against templates; offline, opapack matches a geometric descriptor of the object's
/// top-down cloud against templates rendered from the catalog's own meshes, each lying in each
/// of its stable poses under the buffer camera.
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "opapack/catalog/catalog.hpp"
#include "opapack/cell/layout.hpp"

namespace opapack::cell {

/// A descriptor of a top-down cloud that does not change when the object turns about the
/// vertical or moves on the table. Lengths in metres, measured on a 2 mm grid of the table plane.
struct ShapeDescriptor {
  double height_m = 0;   ///< the top's height above the table (98th percentile)
  double length_m = 0;   ///< the footprint's extent along its principal axis (1st to 99th percentile)
  double width_m = 0;    ///< ... and across it
  double area_m2 = 0;    ///< the area the object covers, seen from above
  double volume_m3 = 0;  ///< the volume under the seen surface
  /// Share of the covered area at each eighth of the height: the top's shape.
  std::array<double, 8> height_histogram{};
  /// Points it was computed from.
  std::size_t points = 0;
};

/// The descriptor of `object_points` (world frame, an object on the table at z = table_z).
ShapeDescriptor describe(const std::vector<Eigen::Vector3d>& object_points, double table_z = 0);

/// A dissimilarity of two descriptors: 0 for equal ones; sums the logarithmic ratios of the
/// sizes and the histogram's L1 distance.
double descriptor_distance(const ShapeDescriptor& a, const ShapeDescriptor& b);

struct Identification {
  std::size_t catalog_index = 0;
  double distance = 0;               ///< to the best template
  std::size_t runner_up = 0;         ///< the best other object
  double runner_up_distance = 0;     ///< its distance (infinite when there is no other)
  /// The points a complete scan of the matched template had: the "normal scan" of this object.
  std::size_t expected_points = 0;
};

/// The identification stage: an object's scan in, its catalog index out.
class Identifier {
 public:
  virtual ~Identifier() = default;
  /// @throws Error(kUsage) when the scan is empty.
  virtual Identification identify(const std::vector<Eigen::Vector3d>& object_points) const = 0;
};

struct TemplateConfig {
  int poses = 4;      ///< stable poses per object (most probable first)
  int yaws = 3;       ///< turns about the vertical per pose (the descriptor is nearly invariant)
  std::size_t workers = 0;  ///< threads that render templates (0: one per core)
};

/// Templates from the catalog's meshes, rendered with the buffer camera of `layout` at the centre
/// of its first region, without noise.
class TemplateIdentifier final : public Identifier {
 public:
  /// Renders the templates of the objects at `candidates` (catalog indices).
  /// @throws Error(kUsage) when `candidates` is empty or names an object not in `catalog`.
  TemplateIdentifier(const catalog::Catalog& catalog, const std::vector<std::size_t>& candidates, const CellLayout& layout,
                     const TemplateConfig& config = {});
  Identification identify(const std::vector<Eigen::Vector3d>& object_points) const override;
  std::size_t templates() const { return templates_.size(); }

 private:
  struct Template {
    std::size_t catalog_index = 0;
    ShapeDescriptor descriptor;
  };
  std::vector<Template> templates_;
};

/// Where an object of `catalog` lies on the table in stable pose `pose` turned by `yaw_rad` about
/// the vertical, with its footprint's bounding box centred on `centre` (x, y): object frame ->
/// world frame. @throws Error(kInternal) for a pose index out of range.
Eigen::Isometry3d resting_pose(const catalog::CatalogObject& object, std::size_t pose, double yaw_rad, const Eigen::Vector2d& centre);

}  // namespace opapack::cell
