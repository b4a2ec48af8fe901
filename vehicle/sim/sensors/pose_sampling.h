#pragma once
// Body poses across a camera exposure, for motion blur: either a function of time or a list of
// time-stamped states interpolated (slerp for attitude) and extrapolated with their velocities.
#include <functional>
#include <vector>

#include "common/types/state.h"

namespace tunnelfly::sim {

using PoseAtTime = std::function<RigidBodyState(double t_s)>;

// Constant linear and angular velocity from one state (first order; exact enough over an exposure).
RigidBodyState extrapolate(const RigidBodyState& state, double t_s);

// Interpolates a list sorted by t_s (throws std::invalid_argument if empty or unsorted); outside
// the list's span it extrapolates from the nearest end state.
PoseAtTime interpolate_states(std::vector<RigidBodyState> states);

}  // namespace tunnelfly::sim
