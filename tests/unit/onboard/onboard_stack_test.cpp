// The onboard stack driven through its seams by fakes at the test's edge: an airframe that stays
// where it is and counts what it is sent, a camera that looks at a flat wall, an estimator that
// records its IMU samples. Every onboard module behind the seams is the real one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "vehicle/onboard/onboard_stack.h"

namespace tunnelfly::onboard {
namespace {

constexpr double kTickS = 0.001;  // 1 kHz base tick
constexpr int kTicksPerImu = 5;   // a 200 Hz IMU
constexpr double kFramePeriodS = 1.0 / 30.0;

class CountingFlightController : public FlightController {
 public:
  void send(const AttitudeThrustCommand& command) override {
    ++commands;
    all_finite = all_finite && std::isfinite(command.collective_thrust_N);
  }
  int commands = 0;
  bool all_finite = true;
};

class StillAirframe : public Airframe {
 public:
  double now_s() const override { return ticks * kTickS; }
  double tick_s() const override { return kTickS; }
  void advance() override {
    ++ticks;
    if (ticks % kTicksPerImu == 0 && !imu_silent) {
      ImuSample s;
      s.t_s = now_s();
      s.specific_force_body = Vec3(0, 0, 9.81);
      pending.push_back(s);
    }
  }
  std::vector<ImuSample> take_imu() override {
    std::vector<ImuSample> out;
    out.swap(pending);
    return out;
  }
  FlightController& flight_controller() override { return controller; }

  long ticks = 0;
  bool imu_silent = false;
  std::vector<ImuSample> pending;
  CountingFlightController controller;
};

// A 64 x 48 depth camera 1.5 m in front of a flat wall; a uniform grey image.
class WallCamera : public RgbdCameraDriver {
 public:
  explicit WallCamera(const Airframe& airframe) : airframe_(airframe) {
    intrinsics_ = {64, 48, 40.0, 40.0, 32.0, 24.0};
    // Camera z forward along body x, x right (-y), y down (-z).
    extrinsics_.R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  }
  double frame_period_s() const override { return kFramePeriodS; }
  bool frame_arrived() override {
    ++arrivals_asked;
    return !blackout;
  }
  DepthFrame depth() override {
    ++depth_fetched;
    DepthFrame f = stamped<DepthFrame>();
    f.depth_m.assign(size_t(64) * 48, 1.5f);
    return f;
  }
  GreyFrame grey() override {
    ++grey_fetched;
    GreyFrame f = stamped<GreyFrame>();
    f.pixels.assign(size_t(64) * 48, 128);
    f.exposure_s = 0.005;
    return f;
  }

  bool blackout = false;
  int arrivals_asked = 0, depth_fetched = 0, grey_fetched = 0;

 private:
  // A frame of this camera, now (both images share the lens and the mount).
  template <typename Frame>
  Frame stamped() const {
    Frame f;
    f.t_s = airframe_.now_s();
    f.intrinsics = intrinsics_;
    f.extrinsics = extrinsics_;
    return f;
  }

  const Airframe& airframe_;
  CameraIntrinsics intrinsics_;
  CameraExtrinsics extrinsics_;
};

class RecordingEstimator : public PoseEstimator {
 public:
  void add_imu(const ImuSample& sample) override { imu_times.push_back(sample.t_s); }
  PoseEstimate estimate(double t_s) override {
    PoseEstimate e;
    e.state.t_s = t_s;
    e.state.p_world_body = Vec3(-3.0, 0.0, 1.0);
    e.healthy = healthy;
    e.health = healthy ? "ok" : "test: lost";
    return e;
  }
  std::vector<double> imu_times;
  bool healthy = true;
};

struct Rig {
  Rig() : camera(airframe), stack(OnboardConfig{}, setup(), airframe, camera, estimator) {}
  static MissionSetup setup() {
    MissionSetup s;
    s.p_world_start = Vec3(-3.0, 0.0, 1.0);
    return s;
  }
  void run(double seconds) {
    const long n = std::lround(seconds / kTickS);
    for (long i = 0; i < n; ++i) {
      stack.tick();
      airframe.advance();
    }
  }
  StillAirframe airframe;
  WallCamera camera;
  RecordingEstimator estimator;
  OnboardStack stack;
};

TEST(OnboardStack, ImuSamplesReachTheEstimatorInOrderAndControlRunsAtItsRate) {
  Rig rig;
  rig.run(1.0);
  // 200 samples produced in 1 s; the last arrives with the advance after the final tick.
  ASSERT_EQ(rig.estimator.imu_times.size(), 199u);
  for (size_t i = 1; i < rig.estimator.imu_times.size(); ++i) {
    EXPECT_GT(rig.estimator.imu_times[i], rig.estimator.imu_times[i - 1]);
  }
  EXPECT_EQ(rig.airframe.controller.commands, 200);  // 200 Hz control (the default rate)
  EXPECT_TRUE(rig.airframe.controller.all_finite);
}

TEST(OnboardStack, TheCameraIsPolledOncePerFrameAndADroppedFrameIsNeverFetched) {
  Rig rig;
  rig.camera.blackout = true;
  rig.run(1.0);
  EXPECT_EQ(rig.camera.arrivals_asked, 30);
  EXPECT_EQ(rig.camera.depth_fetched, 0);
  EXPECT_EQ(rig.camera.grey_fetched, 0);
  rig.camera.blackout = false;
  rig.run(1.0);
  EXPECT_EQ(rig.camera.arrivals_asked, 60);
  EXPECT_GT(rig.camera.depth_fetched, 0);  // the mapper takes frames at its rate
  EXPECT_LE(rig.camera.depth_fetched, 30);
  // The wall was mapped at the estimated pose (-3, 0, 1): the planner's EDF knows the free space
  // in front of the vehicle, the wall 1.5 m ahead, and not what lies behind it.
  EXPECT_GT(rig.stack.mapping().stats().frames, 0);
  const mapping::DistanceField& field = rig.stack.mapping().distance_field();
  EXPECT_TRUE(field.is_known(Vec3(-2.5, 0.0, 1.0)));
  EXPECT_GT(field.distance(Vec3(-2.5, 0.0, 1.0)), 0.8);
  EXPECT_LT(field.distance(Vec3(-1.6, 0.0, 1.0)), 0.2);
}

TEST(OnboardStack, AnUnhealthyEstimateHoldsTheMissionBeforeTheTunnel) {
  Rig rig;
  rig.run(0.5);
  rig.estimator.healthy = false;
  rig.run(0.5);
  bool held = false;
  for (const mission::MissionEvent& e : rig.stack.take_events()) {
    held = held || (e.kind == mission::MissionEvent::Kind::kWarning &&
                    e.text.find("test: lost") != std::string::npos &&
                    e.text.find("holding") != std::string::npos);
  }
  EXPECT_TRUE(held) << "the mission names the estimator's reason and holds";
  EXPECT_TRUE(rig.stack.mission().held());
}

TEST(OnboardStack, ThePlannersVoxelIsTheMapsResolution) {
  mapping::MapperConfig mapping;
  mapping.map.resolution_m = 0.07;
  EXPECT_DOUBLE_EQ(planner_on_map(planning::PlannerConfig{}, mapping).center_line.voxel_size_m,
                   0.07);
}

}  // namespace
}  // namespace tunnelfly::onboard
