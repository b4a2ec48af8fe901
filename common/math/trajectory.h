#pragma once
// A time-parameterised 3-D trajectory: what the trajectory server samples and the planner produces.
#include "common/math/types.h"

namespace tunnelfly {

// Position and its first three time derivatives, all in the world frame [m, m/s, m/s^2, m/s^3].
struct FlatState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
  Vec3 j = Vec3::Zero();
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  // Total duration [s]; sample() accepts t in [0, duration()] and clamps outside (holding the end
  // position with zero derivatives after the end, the start state before the start).
  virtual double duration() const = 0;
  virtual FlatState sample(double t) const = 0;
};

}  // namespace tunnelfly
