#include "vehicle/onboard/onboard_config.h"

#include <cmath>
#include <stdexcept>

#include "common/text/number_format.h"

namespace tunnelfly::onboard {

planning::PlannerConfig planner_on_map(planning::PlannerConfig c,
                                       const mapping::MapperConfig& mapping) {
  c.center_line.voxel_size_m = mapping.map.resolution_m;
  return c;
}

int64_t ticks_per_period(double tick_s, double rate_hz, const std::string& what) {
  const double ratio = 1.0 / (tick_s * rate_hz);
  const double whole = std::round(ratio);
  if (!(whole >= 1.0) || std::abs(ratio - whole) > 1e-6 * whole) {
    throw std::invalid_argument(
        what + " = " + text::format_number("%g", rate_hz) + " Hz is not the airframe's tick rate " +
        text::format_number("%g", 1.0 / tick_s) +
        " Hz divided by a whole number (run.physics_rate_hz in simulation)");
  }
  return static_cast<int64_t>(whole);
}

void declare_params(ParamSet& p, OnboardConfig& c) {
  p.add(&c.control_rate_hz, {"run.control_rate_hz", 100.0, 1000.0, "Hz",
                             "pose estimate, SE(3) controller, trajectory server and mission "
                             "(>= 100 Hz); a whole number of airframe ticks"});
  p.add(&c.feature_rate_hz, {"run.feature_rate_hz", 0.0, 30.0, "Hz",
                             "VIO front-end (KLT) tracking on grey frames: the visual-inertial "
                             "odometry's frame rate and the paper's tracked-features metric; 0 = "
                             "off (only with an estimator that uses no frames)"});
  p.add(&c.track_every_frame_above_mps,
        {"run.track_every_frame_above", 0.0, 10.0, "m/s",
         "While the estimated speed is above this, the front end tracks every camera frame "
         "instead of run.feature_rate_hz (back below 0.8 x this). At 15 Hz and 2 m/s the wall "
         "0.3 m away moves beyond the KLT's reach between frames and the estimate is lost; at "
         "30 Hz it is kept. 10 = never."});
  control::declare_params(p, c.se3);
  control::declare_params(p, c.trajectory);
  mapping::declare_params(p, c.mapping);
  mapping::declare_params(p, c.depth_quality);
  estimation::declare_params(p, c.entrance);
  estimation::declare_params(p, c.features);
  estimation::declare_params(p, c.vio);
  planning::declare_params(p, c.planner);
  mission::declare_params(p, c.mission);
}

}  // namespace tunnelfly::onboard
