// GIVEN each tunnel world's start pose and the simulated L515 (Embree depth + lit grey image with
// auto exposure, noise and blur) WHEN the localiser sees a short hover with the true pose as the
// estimated pose THEN the entrance centre is within 2 cm and its direction within 2 deg of the
// world's entrance_center() / entrance_normal().
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "vehicle/estimation/entrance_localizer.h"
#include "vehicle/sim/sensors/rgbd_camera.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::estimation {
namespace {

constexpr int kHoverFrames = 10;  // 1/3 s at 30 Hz; the first frames also settle auto exposure
constexpr double kFrameRateHz = 30.0;

EntranceLocalizerConfig config_for(const sim::World& world) {
  EntranceLocalizerConfig config;
  const sim::MarkerSpec& markers = *world.spec().markers;
  config.detector.dictionary = dictionary_from_name(markers.dictionary);
  for (int i = 0; i < 4; ++i) config.expected_ids[i] = markers.ids.at(i);
  return config;
}

RigidBodyState start_state(const sim::World& world) {
  RigidBodyState s;
  s.p_world_body = world.spec().start_position;
  s.q_world_body = Quat(Eigen::AngleAxisd(world.spec().start_yaw_rad, Vec3::UnitZ()));
  return s;
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// The flight camera (camera_config.h default) or the same sensor read out at full resolution.
sim::RgbdCameraConfig grey_at(int width, int height) {
  sim::RgbdCameraConfig c;
  c.grey.image.width = width;
  c.grey.image.height = height;
  return c;
}

// Hover frames from one state; returns the estimate.
EntranceEstimate hover_estimate(const sim::World& world, RigidBodyState state, uint64_t seed,
                                const sim::RgbdCameraConfig& camera_config = {}) {
  sim::RgbdCamera camera(world, camera_config, seed);
  EntranceLocalizer localizer(config_for(world));
  for (int i = 0; i < kHoverFrames; ++i) {
    const double t_s = i / kFrameRateHz;
    state.t_s = t_s;
    const GreyFrame grey = camera.render_grey(std::vector<RigidBodyState>{state}, t_s);
    const DepthFrame depth = camera.render_depth(state, t_s);
    localizer.add_frames(grey, depth, state.p_world_body, state.q_world_body);
  }
  return localizer.estimate();
}

class EntranceOnSimulatedFrames : public ::testing::TestWithParam<std::string> {};

TEST_P(EntranceOnSimulatedFrames, StartPoseGivesTheEntranceWithin2cmAnd2deg) {
  const sim::World world(sim::resolve_world(GetParam()));
  ASSERT_TRUE(world.spec().markers.has_value()) << GetParam() << " has no markers";
  const EntranceEstimate e = hover_estimate(world, start_state(world), 11);
  ASSERT_TRUE(e.valid) << GetParam() << ": " << e.status;
  const double center_error = (e.center_world - world.entrance_center()).norm();
  const double normal_error = angle_deg(e.normal_world, world.entrance_normal());
  std::printf(
      "%-9s centre error %.1f mm, normal error %.2f deg, %d frames, spread %.1f mm, "
      "plane rms %.1f mm, confidence %.2f\n",
      GetParam().c_str(), 1e3 * center_error, normal_error, e.detections, 1e3 * e.spread_m,
      1e3 * e.plane_rms_m, e.confidence);
  EXPECT_LE(center_error, 0.02);
  EXPECT_LE(normal_error, 2.0);
}

// Off-axis hover positions in front of the straight tunnel: offset, higher, turned.
struct OffAxisPose {
  Vec3 offset_m;
  double yaw_rad;
};
constexpr double kNoYaw = 0.0;
const OffAxisPose kOffAxisPoses[] = {
    {Vec3(0.5, 0.3, 0.0), -0.15}, {Vec3(-0.3, -0.25, 0.2), 0.12}, {Vec3(0.8, 0.0, -0.1), kNoYaw}};

EntranceEstimate off_axis_estimate(const sim::World& world, const OffAxisPose& pose, uint64_t seed,
                                   const sim::RgbdCameraConfig& camera_config) {
  RigidBodyState state = start_state(world);
  state.p_world_body += pose.offset_m;
  state.q_world_body = Quat(Eigen::AngleAxisd(pose.yaw_rad, Vec3::UnitZ()));
  return hover_estimate(world, state, seed, camera_config);
}

void expect_accurate(const sim::World& world, const OffAxisPose& pose, const EntranceEstimate& e) {
  ASSERT_TRUE(e.valid) << e.status;
  const double center_error = (e.center_world - world.entrance_center()).norm();
  const double normal_error = angle_deg(e.normal_world, world.entrance_normal());
  std::printf(
      "straight offset (%.1f, %.2f, %.1f) yaw %.2f: centre error %.1f mm, normal error %.2f deg\n",
      pose.offset_m.x(), pose.offset_m.y(), pose.offset_m.z(), pose.yaw_rad, 1e3 * center_error,
      normal_error);
  EXPECT_LE(center_error, 0.02);
  EXPECT_LE(normal_error, 2.0);
}

// The sensor read out at 640x480: every off-axis pose gives the entrance.
TEST(EntranceOnSimulatedFramesOffAxis, StraightWorldFromOffsetPosesAtFullResolution) {
  const sim::World world(sim::resolve_world("straight"));
  uint64_t seed = 21;
  for (const OffAxisPose& pose : kOffAxisPoses) {
    expect_accurate(world, pose, off_axis_estimate(world, pose, seed++, grey_at(640, 480)));
  }
}

// The flight camera (320x240, what the VIO tracks on): from 2.8 m and 0.2 m high a 10 cm marker
// spans ~8 px, 1.4 px per ArUco cell, and one bottom marker is not decoded. The localiser then
// refuses, naming the marker, rather than fit a plane to three: the operator sees why and moves
// the vehicle closer. The nearer poses still give the entrance.
TEST(EntranceOnSimulatedFramesOffAxis, StraightWorldFromOffsetPosesAtTheFlightCamera) {
  const sim::World world(sim::resolve_world("straight"));
  const sim::RgbdCameraConfig flight_camera;
  ASSERT_EQ(flight_camera.grey.image.width, 320);
  expect_accurate(world, kOffAxisPoses[0], off_axis_estimate(world, kOffAxisPoses[0], 21, {}));
  const EntranceEstimate far = off_axis_estimate(world, kOffAxisPoses[1], 22, {});
  EXPECT_FALSE(far.valid);
  EXPECT_NE(far.status.find("missing"), std::string::npos) << far.status;
  expect_accurate(world, kOffAxisPoses[2], off_axis_estimate(world, kOffAxisPoses[2], 23, {}));
}

INSTANTIATE_TEST_SUITE_P(TunnelWorlds, EntranceOnSimulatedFrames,
                         ::testing::Values("straight", "curved_1", "curved_2", "curved_3", "vent_1",
                                           "vent_2"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace tunnelfly::estimation
