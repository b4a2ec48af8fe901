// GIVEN the `straight` and `vent_1` worlds, the simulated L515 depth camera (Embree, range noise)
// and the onboard Mapper at the vehicle's default parameters WHEN the camera flies the reference
// line (true pose at 30 Hz, level, yaw along the velocity) and every depth frame is inserted at the
// true pose THEN, when the vehicle passes s = 1, 3 and 5 m, the local EDF over observed free space
// in its window (known free voxels with exact distance below the EDF's saturation) agrees with the
// exact distance to the world's solids (World::signed_distance) to an RMS of one voxel (0.05 m),
// over the voxels whose nearest wall point the map has seen inside the window, and over the voxels
// inside the tube. The set of all known free voxels is printed too: it also holds voxels outside
// the tube whose nearest solid (the back of the entrance face, the outside of the tube) was never
// observed or lies outside the local window, which no local map can get right.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/integration/perception/reference_camera_flight.h"
#include "vehicle/sim/sensors/rgbd_camera.h"

namespace tunnelfly::perception_testing {
namespace {

constexpr double kSpeedMps = 1.0;          // the reference flight's default cruise speed
constexpr double kVoxelM = 0.05;           // the perception acceptance bound: one voxel
constexpr std::size_t kMinSamples = 1000;  // a window of tunnel interior holds several thousand
constexpr std::array<double, 3> kCheckpointsS = {1.0, 3.0, 5.0};

void print_set(const char* name, const EdfError& e) {
  std::printf("  %-22s %6zu samples, rms %.4f m, max %.4f m, bias %+.4f m\n", name, e.samples,
              e.rms_m, e.max_abs_m, e.mean_m);
}

class EdfAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(EdfAccuracy, EdfMatchesExactDistanceWithinOneVoxelRms) {
  const sim::World world(sim::resolve_world(GetParam()));
  const app::VehicleConfig config = default_vehicle_config();
  ASSERT_DOUBLE_EQ(config.onboard.mapping.map.resolution_m, kVoxelM);
  const std::vector<RigidBodyState> states =
      reference_body_states(world, kSpeedMps, config.reference, config.camera.rate_hz);
  sim::RgbdCamera camera(world, config.camera, 7);
  mapping::Mapper mapper(config.onboard.mapping);

  std::size_t next_checkpoint = 0;
  for (const RigidBodyState& state : states) {
    if (next_checkpoint == kCheckpointsS.size()) break;
    mapper.insert(camera.render_depth(state, state.t_s), state.p_world_body, state.q_world_body);
    const sim::SectionQuery q = world.section(state.p_world_body);
    if (!q.inside || q.s < kCheckpointsS[next_checkpoint]) continue;
    const EdfComparison c = compare_edf_to_world(mapper, world);
    std::printf("%-8s s=%.2f m t=%.2f s\n", GetParam().c_str(), q.s, state.t_s);
    print_set("all known free", c.all);
    print_set("nearest surface seen", c.seen_surface);
    print_set("inside the tube", c.in_tunnel);
    EXPECT_GE(c.seen_surface.samples, kMinSamples) << "s = " << q.s;
    EXPECT_LE(c.seen_surface.rms_m, kVoxelM) << "s = " << q.s;
    // Voxel-centre distances to a wall anywhere inside its hit voxel: worst case about half a
    // voxel diagonal plus range noise; two voxels flags a missed or misplaced wall.
    EXPECT_LE(c.seen_surface.max_abs_m, 2.0 * kVoxelM) << "s = " << q.s;
    EXPECT_GE(c.in_tunnel.samples, kMinSamples) << "s = " << q.s;
    EXPECT_LE(c.in_tunnel.rms_m, kVoxelM) << "s = " << q.s;
    ++next_checkpoint;
  }
  EXPECT_EQ(next_checkpoint, kCheckpointsS.size()) << "the flight did not pass every checkpoint";
}

INSTANTIATE_TEST_SUITE_P(Worlds, EdfAccuracy, ::testing::Values("straight", "vent_1"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace tunnelfly::perception_testing
