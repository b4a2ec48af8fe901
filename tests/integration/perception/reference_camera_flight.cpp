#include "tests/integration/perception/reference_camera_flight.h"

#include <algorithm>
#include <cmath>

#include "common/params/param_set.h"
#include "vehicle/app/reference_trajectory.h"

namespace tunnelfly::perception_testing {
namespace {

constexpr double kMinHeadingSpeedMps = 0.05;  // below this the velocity gives no usable heading

double wrap_pi(double angle_rad) { return std::remainder(angle_rad, 2.0 * M_PI); }

}  // namespace

app::VehicleConfig default_vehicle_config() {
  ParamSet params;
  app::VehicleConfig config;
  app::declare_all_params(params, config);
  return config;
}

std::vector<RigidBodyState> reference_body_states(const sim::World& world, double speed_mps,
                                                  const app::ReferencePlanConfig& plan_config,
                                                  double rate_hz) {
  const app::ReferencePlan plan = app::build_reference_plan(world, speed_mps, plan_config);
  const int frames = static_cast<int>(std::floor(plan.trajectory->duration() * rate_hz)) + 1;
  std::vector<RigidBodyState> states;
  states.reserve(static_cast<std::size_t>(frames));
  double yaw_rad = world.spec().start_yaw_rad;
  for (int i = 0; i < frames; ++i) {
    const double t_s = i / rate_hz;
    const FlatState flat = plan.trajectory->sample(t_s);
    const double previous_yaw_rad = yaw_rad;
    if (flat.v.head<2>().norm() > kMinHeadingSpeedMps) yaw_rad = std::atan2(flat.v.y(), flat.v.x());
    RigidBodyState s;
    s.t_s = t_s;
    s.p_world_body = flat.p;
    s.v_world = flat.v;
    s.q_world_body = Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
    s.w_body = Vec3(0.0, 0.0, i == 0 ? 0.0 : wrap_pi(yaw_rad - previous_yaw_rad) * rate_hz);
    states.push_back(s);
  }
  return states;
}

EdfError compare_edf_to_world(const mapping::Mapper& mapper, const sim::World& world) {
  const mapping::LocalEdf& edf = mapper.local_edf();
  const mapping::OccupancyMap& map = mapper.occupancy();
  EdfError error;
  if (!edf.initialised()) return error;
  const double res = map.resolution();
  const Vec3 box_min = edf.box_min_world();
  const Eigen::Vector3i dims = edf.dims();
  double sum_sq = 0.0, sum = 0.0;
  for (int x = 0; x < dims.x(); ++x) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int z = 0; z < dims.z(); ++z) {
        const Vec3 p_world = box_min + res * (Vec3(x, y, z) + Vec3::Constant(0.5));
        if (map.state_at(p_world) != mapping::VoxelState::kFree || !edf.is_known(p_world)) continue;
        const double exact_m = world.signed_distance(p_world);
        if (!(exact_m > 0.0 && exact_m < edf.max_distance())) continue;
        const double diff_m = edf.distance(p_world) - exact_m;
        sum_sq += diff_m * diff_m;
        sum += diff_m;
        error.max_abs_m = std::max(error.max_abs_m, std::abs(diff_m));
        ++error.samples;
      }
    }
  }
  if (error.samples > 0) {
    error.rms_m = std::sqrt(sum_sq / error.samples);
    error.mean_m = sum / error.samples;
  }
  return error;
}

}  // namespace tunnelfly::perception_testing
