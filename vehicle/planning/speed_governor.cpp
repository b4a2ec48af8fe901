#include "vehicle/planning/speed_governor.h"

#include <algorithm>
#include <cmath>

#include "common/params/param_table.h"

namespace tunnelfly::planning {
namespace {

using C = SpeedGovernorConfig;

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::latency_s, nullptr, "latency", 0.0, 2.0, "s",
       "Time before a stop can begin once the horizon stops growing: one replan period (0.1 s) "
       "+ the commit time (0.1 s) + the map's hand-over delay (up to 0.067 s), rounded up."},
      {&C::braking_mps2, nullptr, "braking", 0.3, 8.0, "m/s^2",
       "Deceleration the horizon stop is planned with: 2.0 m/s^2 is ~12 deg of pitch, which a "
       "0.40 m vehicle can take in a 0.6 m tunnel (its rotor disc rises ~4 cm), and stops 1 m/s "
       "in 0.25 m, 2.5 m/s in 1.56 m."},
      {&C::accel_mps2, nullptr, "accel", 0.1, 8.0, "m/s^2",
       "Rate of speed increases along a plan: flying on from a hover after a recovery stop, or "
       "back to v_des when the horizon grows. 1.0 m/s^2 (~6 deg of tilt), as the approach: the "
       "hover in a tunnel's recirculating downwash leaves the vehicle several cm off its "
       "reference, and a gentle start keeps the tracking error from growing while it speeds up."},
      {&C::stop_margin_m, nullptr, "stop_margin", 0.0, 1.0, "m",
       "The stop ends this far before the end of the known centre line: two map voxels, so the "
       "vehicle never stands at a frontier it cannot see past."},
      {&C::min_speed_mps, nullptr, "min_speed", 0.01, 1.0, "m/s",
       "A plan the governor would fly slower than this is not flown: the horizon is too short to "
       "move on, and the mission stops and recovers instead (0.1 m/s, the slowest speed the "
       "paper tested)."},
  };
  return fields;
}

}  // namespace

void declare_params(ParamSet& params, SpeedGovernorConfig& config, const std::string& prefix) {
  declare_fields(params, config, prefix, table());
}

void validate(const SpeedGovernorConfig& config, const std::string& prefix) {
  validate_fields(config, prefix, table());
}

double stopping_length(double speed_mps, const SpeedGovernorConfig& config) {
  const double v = std::max(0.0, speed_mps);
  return v * config.latency_s + v * v / (2.0 * config.braking_mps2) + config.stop_margin_m;
}

double governed_speed(double known_length_m, double v_des_mps, const SpeedGovernorConfig& config) {
  const double room = known_length_m - config.stop_margin_m;
  if (!(room > 0.0)) return 0.0;
  // Positive root of v^2 / (2a) + v * latency - room = 0.
  const double a = config.braking_mps2, t = config.latency_s;
  const double v = a * (std::sqrt(t * t + 2.0 * room / a) - t);
  return std::clamp(v, 0.0, v_des_mps);
}

}  // namespace tunnelfly::planning
