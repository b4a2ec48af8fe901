#include "vehicle/sim/sensors/pose_sampling.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {

RigidBodyState extrapolate(const RigidBodyState& state, double t_s) {
  const double dt = t_s - state.t_s;
  RigidBodyState out = state;
  out.t_s = t_s;
  out.p_world_body = state.p_world_body + state.v_world * dt;
  const Vec3 rotation_body = state.w_body * dt;
  const double angle = rotation_body.norm();
  if (angle > 0.0) {
    out.q_world_body =
        (state.q_world_body * Quat(Eigen::AngleAxisd(angle, rotation_body / angle))).normalized();
  }
  return out;
}

PoseAtTime interpolate_states(std::vector<RigidBodyState> states) {
  if (states.empty()) {
    throw std::invalid_argument("body_poses_over_exposure: empty (need >= 1 state)");
  }
  for (size_t i = 1; i < states.size(); ++i) {
    if (states[i].t_s <= states[i - 1].t_s) {
      throw std::invalid_argument("body_poses_over_exposure: t_s must increase, got " +
                                  std::to_string(states[i].t_s) + " after " +
                                  std::to_string(states[i - 1].t_s));
    }
  }
  return [states = std::move(states)](double t_s) {
    if (t_s <= states.front().t_s) return extrapolate(states.front(), t_s);
    if (t_s >= states.back().t_s) return extrapolate(states.back(), t_s);
    const auto after =
        std::upper_bound(states.begin(), states.end(), t_s,
                         [](double t, const RigidBodyState& s) { return t < s.t_s; });
    const RigidBodyState& a = *(after - 1);
    const RigidBodyState& b = *after;
    const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
    RigidBodyState out = a;
    out.t_s = t_s;
    out.p_world_body = a.p_world_body + f * (b.p_world_body - a.p_world_body);
    out.v_world = a.v_world + f * (b.v_world - a.v_world);
    out.q_world_body = a.q_world_body.slerp(f, b.q_world_body).normalized();
    out.w_body = a.w_body + f * (b.w_body - a.w_body);
    return out;
  };
}

}  // namespace tunnelfly::sim
