#include "tests/integration/perception/reference_camera_flight.h"

#include <algorithm>
#include <cmath>

#include "common/params/param_set.h"
#include "vehicle/app/reference_trajectory.h"

namespace tunnelfly::perception_testing {
namespace {

constexpr double kMinHeadingSpeedMps = 0.05;  // below this the velocity gives no usable heading

double wrap_pi(double angle_rad) { return std::remainder(angle_rad, 2.0 * M_PI); }

struct ErrorSums {
  std::size_t n = 0;
  double sum = 0.0, sum_sq = 0.0, max_abs = 0.0;
  void add(double diff_m) {
    ++n;
    sum += diff_m;
    sum_sq += diff_m * diff_m;
    max_abs = std::max(max_abs, std::abs(diff_m));
  }
  EdfError result() const {
    EdfError e;
    e.samples = n;
    e.max_abs_m = max_abs;
    if (n > 0) {
      e.rms_m = std::sqrt(sum_sq / n);
      e.mean_m = sum / n;
    }
    return e;
  }
};

// The nearest surface point of p lies exact_m back along the outward normal. It counts as seen
// when it lies inside the EDF window (a local EDF holds only the obstacles in its window) and the
// map holds an occupied voxel at it or half a voxel to either side (a wall on a voxel boundary puts
// its hits into either neighbour).
bool nearest_surface_seen(const mapping::Mapper& mapper, const sim::World& world,
                          const Vec3& p_world, double exact_m) {
  const mapping::OccupancyMap& map = mapper.occupancy();
  const Vec3 n_world = world.surface_normal(p_world);
  const Vec3 q_world = p_world - exact_m * n_world;
  const mapping::LocalEdf& edf = mapper.local_edf();
  if ((q_world.array() < edf.box_min_world().array()).any() ||
      (q_world.array() > edf.box_max_world().array()).any()) {
    return false;
  }
  const double half = 0.5 * map.resolution();
  for (const double k : {-half, 0.0, half}) {
    if (map.is_occupied(q_world + k * n_world)) return true;
  }
  return false;
}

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

EdfComparison compare_edf_to_world(const mapping::Mapper& mapper, const sim::World& world) {
  const mapping::LocalEdf& edf = mapper.local_edf();
  const mapping::OccupancyMap& map = mapper.occupancy();
  EdfComparison result;
  if (!edf.initialised()) return result;
  const double res = map.resolution();
  const Vec3 box_min = edf.box_min_world();
  const Eigen::Vector3i dims = edf.dims();
  ErrorSums all, seen, tunnel;
  for (int x = 0; x < dims.x(); ++x) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int z = 0; z < dims.z(); ++z) {
        const Vec3 p_world = box_min + res * (Vec3(x, y, z) + Vec3::Constant(0.5));
        if (map.state_at(p_world) != mapping::VoxelState::kFree || !edf.is_known(p_world)) continue;
        const double exact_m = world.signed_distance(p_world);
        if (!(exact_m > 0.0 && exact_m < edf.max_distance())) continue;
        const double diff_m = edf.distance(p_world) - exact_m;
        all.add(diff_m);
        if (nearest_surface_seen(mapper, world, p_world, exact_m)) seen.add(diff_m);
        if (world.section(p_world).inside) tunnel.add(diff_m);
      }
    }
  }
  result.all = all.result();
  result.seen_surface = seen.result();
  result.in_tunnel = tunnel.result();
  return result;
}

}  // namespace tunnelfly::perception_testing
