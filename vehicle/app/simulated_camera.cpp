#include "vehicle/app/simulated_camera.h"

#include <vector>

namespace tunnelfly::app {

SimulatedCamera::SimulatedCamera(const sim::World& world, const sim::RgbdCameraConfig& config,
                                 uint64_t seed, const RigidBodyState& truth,
                                 sim::FaultInjector& faults)
    : config_(config), camera_(world, config, seed), truth_(truth), faults_(faults) {}

DepthFrame SimulatedCamera::depth() {
  DepthFrame depth = camera_.render_depth(truth_, truth_.t_s);
  faults_.degrade_depth(depth, config_.depth.noise_sigma_1m_m, config_.depth.noise_range_exponent);
  return depth;
}

GreyFrame SimulatedCamera::grey() {
  return camera_.render_grey(std::vector<RigidBodyState>{truth_}, truth_.t_s);
}

}  // namespace tunnelfly::app
