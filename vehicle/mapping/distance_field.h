#pragma once
// What the planner asks of the map: Euclidean distance to the nearest occupied surface and its
// gradient. Implemented by the local EDF over the OctoMap; analytic fields in tests.
#include "common/math/types.h"

namespace tunnelfly::mapping {

class DistanceField {
 public:
  virtual ~DistanceField() = default;
  // Distance [m] from p to the nearest occupied voxel (trilinear interpolated). Inside the field's
  // box only; outside the box or in unknown space see is_known().
  virtual double distance(const Vec3& p_world) const = 0;
  // Gradient of distance() [1], pointing away from the nearest obstacle.
  virtual Vec3 gradient(const Vec3& p_world) const = 0;
  // False where the map has not observed the space (or outside the local box): the centre-line
  // search stops there rather than trusting a distance computed from missing walls.
  virtual bool is_known(const Vec3& p_world) const = 0;
  // Upper bound of distances the field reports [m] (saturation).
  virtual double max_distance() const = 0;
};

}  // namespace tunnelfly::mapping
