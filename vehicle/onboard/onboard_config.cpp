#include "vehicle/onboard/onboard_config.h"

namespace tunnelfly::onboard {

planning::PlannerConfig planner_on_map(planning::PlannerConfig c,
                                       const mapping::MapperConfig& mapping) {
  c.center_line.voxel_size_m = mapping.map.resolution_m;
  return c;
}

void declare_params(ParamSet& p, OnboardConfig& c) {
  p.add(&c.control_rate_hz, {"run.control_rate_hz", 100.0, 1000.0, "Hz",
                             "pose estimate, SE(3) controller, trajectory server and mission "
                             "(>= 100 Hz); a whole number of airframe ticks"});
  p.add(&c.feature_rate_hz, {"run.feature_rate_hz", 0.0, 30.0, "Hz",
                             "VIO front-end (KLT) tracking on grey frames, for the paper's "
                             "tracked-features metric; 0 = off: a blurred 640x480 grey frame costs "
                             "~45 ms of CPU, so the speed-selection experiments turn it on (30)"});
  control::declare_params(p, c.se3);
  control::declare_params(p, c.trajectory);
  mapping::declare_params(p, c.mapping);
  mapping::declare_params(p, c.depth_quality);
  estimation::declare_params(p, c.entrance);
  estimation::declare_params(p, c.features);
  planning::declare_params(p, c.planner);
  mission::declare_params(p, c.mission);
}

}  // namespace tunnelfly::onboard
