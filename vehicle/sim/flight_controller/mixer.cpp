#include "vehicle/sim/flight_controller/mixer.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

// Range of collective thrust T for which u*T + f_offset stays inside [f_min, f_max] on every rotor.
struct Interval {
  double lo, hi;
  bool empty() const { return lo > hi; }
};

Interval collective_range(const Eigen::Vector4d& u, const Eigen::Vector4d& f_offset, double f_min,
                          double f_max) {
  Interval range{-1e300, 1e300};
  for (int i = 0; i < 4; ++i) {
    range.lo = std::max(range.lo, (f_min - f_offset[i]) / u[i]);
    range.hi = std::min(range.hi, (f_max - f_offset[i]) / u[i]);
  }
  return range;
}

// Largest k in [0, 1] with f_min <= base + k * delta <= f_max on every rotor.
double largest_fitting_scale(const Eigen::Vector4d& base, const Eigen::Vector4d& delta,
                             double f_min, double f_max) {
  double k = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (delta[i] > 1e-15) k = std::min(k, (f_max - base[i]) / delta[i]);
    if (delta[i] < -1e-15) k = std::min(k, (f_min - base[i]) / delta[i]);
  }
  return std::clamp(k, 0.0, 1.0);
}

}  // namespace

Mixer::Mixer(const MixerGeometry& g) : geometry_(g) {
  if (!(g.k_f > 0.0))
    throw std::invalid_argument("MixerGeometry: k_f=" + std::to_string(g.k_f) + " must be > 0");
  if (!(g.k_m > 0.0))
    throw std::invalid_argument("MixerGeometry: k_m=" + std::to_string(g.k_m) + " must be > 0");
  if (!(g.w_min_rad_s >= 0.0 && g.w_min_rad_s < g.w_max_rad_s))
    throw std::invalid_argument("MixerGeometry: w_min_rad_s=" + std::to_string(g.w_min_rad_s) +
                                " must be in [0, w_max_rad_s=" + std::to_string(g.w_max_rad_s) +
                                ")");
  for (int i = 0; i < 4; ++i) {
    const Vec3& r = g.rotor_position_body[i];
    // Thrust f along +z_body at r: torque r x (0, 0, f) = (r_y f, -r_x f, 0).
    wrench_from_thrusts_.col(i) << 1.0, r.y(), -r.x(), g.yaw_torque_sign[i] * g.k_m / g.k_f;
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(wrench_from_thrusts_);
  if (!lu.isInvertible())
    throw std::invalid_argument(
        "MixerGeometry: rotor positions and yaw signs give a singular mixer");
  thrusts_from_wrench_ = lu.inverse();
  if ((thrusts_from_wrench_.col(0).array() <= 0.0).any())
    throw std::invalid_argument(
        "MixerGeometry: collective thrust must map to positive rotor thrusts");
  f_min_ = g.k_f * g.w_min_rad_s * g.w_min_rad_s;
  f_max_ = g.k_f * g.w_max_rad_s * g.w_max_rad_s;
}

Mixer::Vec4 Mixer::thrusts_within_limits(double collective, const Vec3& torque, bool* saturated,
                                         bool* roll_pitch_scaled) const {
  const Vec4 u = thrusts_from_wrench_.col(0);
  const Vec4 f_rp =
      thrusts_from_wrench_.col(1) * torque.x() + thrusts_from_wrench_.col(2) * torque.y();
  const Vec4 f_yaw = thrusts_from_wrench_.col(3) * torque.z();

  // 1. Roll/pitch first: shrink it only if no collective at all can carry it.
  double s = 1.0;
  if (collective_range(u, f_rp, f_min_, f_max_).empty()) {
    double lo = 0.0, hi = 1.0;  // bisection on the scale; 40 halvings reach 1e-12
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (collective_range(u, mid * f_rp, f_min_, f_max_).empty() ? hi : lo) = mid;
    }
    s = lo;
    *roll_pitch_scaled = true;
  }
  // 2. Collective: as requested if it fits beside roll/pitch, else the nearest that does.
  const Interval range = collective_range(u, s * f_rp, f_min_, f_max_);
  const double T =
      range.empty() ? 0.5 * (range.lo + range.hi) : std::clamp(collective, range.lo, range.hi);
  const Vec4 f_base = u * T + s * f_rp;
  // 3. Yaw gets what is left.
  const double k = largest_fitting_scale(f_base, f_yaw, f_min_, f_max_);
  *saturated = s < 1.0 || T != collective || k < 1.0;
  return (f_base + k * f_yaw).cwiseMax(f_min_).cwiseMin(f_max_);
}

MixerResult Mixer::mix(double collective_thrust_N, const Vec3& torque_body_Nm) const {
  MixerResult result;
  const Vec4 f = thrusts_within_limits(collective_thrust_N, torque_body_Nm, &result.saturated,
                                       &result.roll_pitch_scaled);
  for (int i = 0; i < 4; ++i) {
    result.thrust_N[i] = f[i];
    result.w_rad_s[i] = std::sqrt(f[i] / geometry_.k_f);
  }
  const Vec4 wrench = wrench_from_thrusts_ * f;
  result.collective_thrust_N = wrench[0];
  result.torque_body_Nm = wrench.tail<3>();
  return result;
}

void Mixer::wrench_from_speeds(const std::array<double, 4>& w_rad_s, double* collective_thrust_N,
                               Vec3* torque_body_Nm) const {
  Vec4 f;
  for (int i = 0; i < 4; ++i) f[i] = geometry_.k_f * w_rad_s[i] * w_rad_s[i];
  const Vec4 wrench = wrench_from_thrusts_ * f;
  *collective_thrust_N = wrench[0];
  *torque_body_Nm = wrench.tail<3>();
}

}  // namespace tunnelfly::sim
