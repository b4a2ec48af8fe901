#include "vehicle/planning/time_allocation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tunnelfly::planning {

double SpeedRamp::speed_at(double t_s) const {
  const double t_ramp = std::abs(v1_mps - v0_mps) / accel_mps2;
  if (t_s >= t_ramp) return v1_mps;
  return v0_mps + std::copysign(accel_mps2, v1_mps - v0_mps) * std::max(t_s, 0.0);
}

double SpeedRamp::distance_at(double t_s) const {
  const double t_ramp = std::abs(v1_mps - v0_mps) / accel_mps2;
  const double t = std::max(t_s, 0.0);
  const double tr = std::min(t, t_ramp);
  const double ramp = v0_mps * tr + 0.5 * std::copysign(accel_mps2, v1_mps - v0_mps) * tr * tr;
  return ramp + v1_mps * (t - tr);
}

std::vector<Vec3> resample_by_time(const std::vector<Vec3>& polyline, const SpeedRamp& ramp,
                                   double dt_s) {
  if (polyline.size() < 2 || !(dt_s > 0.0) || !(ramp.v1_mps > 0.0) || !(ramp.accel_mps2 > 0.0)) {
    throw std::invalid_argument(
        "resample_by_time: needs >= 2 points, dt > 0, v1 > 0 and accel > 0");
  }
  std::vector<double> arc(polyline.size(), 0.0);
  for (size_t i = 1; i < polyline.size(); ++i) {
    arc[i] = arc[i - 1] + (polyline[i] - polyline[i - 1]).norm();
  }
  const double total = arc.back();
  std::vector<Vec3> out = {polyline.front()};
  size_t seg = 1;
  // Steps shorter than a fifth of the cruise spacing at the end are merged into the last point.
  const double merge_m = 0.2 * ramp.v1_mps * dt_s;
  for (int k = 1;; ++k) {
    const double s = ramp.distance_at(k * dt_s);
    if (s >= total - merge_m) break;
    while (arc[seg] < s) ++seg;
    const double len = arc[seg] - arc[seg - 1];
    const double f = len > 0.0 ? (s - arc[seg - 1]) / len : 0.0;
    out.push_back(polyline[seg - 1] + f * (polyline[seg] - polyline[seg - 1]));
  }
  out.push_back(polyline.back());
  return out;
}

}  // namespace tunnelfly::planning
