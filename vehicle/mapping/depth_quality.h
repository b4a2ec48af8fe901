#pragma once
// A depth frame worth mapping: a working range sensor sees surfaces that are smooth at the pixel
// scale, noise is not. The roughness is the median, over horizontal pixel triples with three valid
// returns, of |z[c-1] - 2 z[c] + z[c+1]| / z[c]. The L515's own noise (2.5 mm at 1 m) gives ~0.004
// at any range; bends, corners and grazing walls barely move the median. A frame above the bound
// (sunlight, dust, a failing sensor) is not inserted: the map keeps what it knew, and the map
// watchdog and the planner's horizon treat it like a frame that never came.
#include "common/params/param_set.h"
#include "common/types/sensor.h"

namespace tunnelfly::mapping {

struct DepthQualityConfig {
  double max_roughness = 0.2;  // 0 = every frame is used
};
void declare_params(ParamSet& params, DepthQualityConfig& config);

// NaN when the frame has fewer than 100 valid triples (nothing to judge: the frame is used).
double depth_roughness(const DepthFrame& frame);
bool depth_frame_usable(const DepthFrame& frame, const DepthQualityConfig& config);

}  // namespace tunnelfly::mapping
