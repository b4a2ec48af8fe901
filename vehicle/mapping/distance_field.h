#pragma once
// What the planner asks of the map: Euclidean distance to the nearest occupied surface and its
// gradient. Implemented by the local EDF over the OctoMap; analytic fields in tests.
#include "common/math/types.h"

namespace tunnelfly::mapping {

// What the three queries below return at one point.
struct FieldSample {
  bool known = false;            // is_known(p)
  double distance_m = 0.0;       // distance(p) [m]
  Vec3 gradient = Vec3::Zero();  // gradient(p) [1]
};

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
  // All three at once, with the same values as the three calls. The centre-line search reads all
  // three at most points it visits; the voxel EDF answers them from one fetch of 8 cells.
  virtual FieldSample sample(const Vec3& p_world) const {
    return {is_known(p_world), distance(p_world), gradient(p_world)};
  }
  // Upper bound of distances the field reports [m] (saturation).
  virtual double max_distance() const = 0;
};

}  // namespace tunnelfly::mapping
