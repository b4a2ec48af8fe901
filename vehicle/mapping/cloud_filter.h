#pragma once
// Point cloud clean-up before ray casting: a VoxelGrid (one point per map voxel, which bounds the
// ray count) followed by an optional outlier filter against isolated flying pixels. PCL stays in
// the .cpp.
#include <vector>

#include "common/math/types.h"
#include "vehicle/mapping/mapping_config.h"

namespace tunnelfly::mapping {

class CloudFilter {
 public:
  explicit CloudFilter(const CloudFilterConfig& config);
  // Returns the filtered points (order is PCL's voxel order, deterministic for the same input).
  std::vector<Vec3> filter(const std::vector<Vec3>& points_world) const;
  // VoxelGrid only (for clearing-ray endpoints, which are sparse by design).
  std::vector<Vec3> voxelise(const std::vector<Vec3>& points_world) const;
  // VoxelGrid only, with its own leaf size [m] (> 0) and the grid's corners at world
  // (k + grid_offset) * leaf_m (grid_offset components in [0, 1)).
  std::vector<Vec3> voxelise(const std::vector<Vec3>& points_world, double leaf_m,
                             const Vec3& grid_offset) const;

 private:
  std::vector<Vec3> run(const std::vector<Vec3>& points_world, const Vec3& origin, double leaf_m,
                        bool remove_outliers_too) const;
  CloudFilterConfig config_;
};

}  // namespace tunnelfly::mapping
