// GIVEN the straight 0.6 m tunnel and the simulated L515 grey camera (LED lighting, auto exposure,
// noise, motion blur following the motion) WHEN a camera path flies along the axis at 0.5, 1.0 and
// 2.0 m/s (30 Hz states carrying the matching velocity) THEN the minimum number of features the
// VIO front end carries from frame to frame falls as the speed rises (paper Sec. IV-B: blur and
// faster parallax), and a shaking motion at low speed lowers it further (the paper's wide spread
// below 0.5 m/s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "vehicle/estimation/feature_tracker.h"
#include "vehicle/sim/sensors/rgbd_camera.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kFrameRateHz = 30.0;
constexpr double kFlightS = 2.0;          // 60 frames per run
constexpr double kStartS = 0.6;           // arc length where the run starts, inside the tunnel [m]
constexpr int kExposureWarmupFrames = 8;  // hover frames that let auto exposure settle first

// Sinusoidal rocking about one fixed body axis: q = q_axis * R(axis, A sin(2 pi f t)), so the body
// rate A 2 pi f cos(2 pi f t) along that axis is exact and the camera's blur follows it.
struct Shaking {
  double amplitude_rad = 0.0;
  double frequency_hz = 0.0;
  Vec3 axis_body = Vec3(0.3, 1.0, 0.6).normalized();  // mostly pitch, some roll and yaw
};

struct RunFigures {
  int min_tracked = 0;
  double mean_tracked = 0.0;
  double mean_flow_px = 0.0;
  double mean_exposure_ms = 0.0;
};

RigidBodyState state_at(const sim::World& world, double speed_m_s, const Shaking& shake,
                        double t_s) {
  const double s = kStartS + speed_m_s * std::max(0.0, t_s);
  Vec3 tangent, left, up;
  world.axis_frame(s, &tangent, &left, &up);
  Mat3 R_world_axis;
  R_world_axis << tangent, left, up;  // body x forward along the axis, y left, z up
  const double phase = 2.0 * M_PI * shake.frequency_hz * t_s;
  RigidBodyState state;
  state.t_s = t_s;
  state.p_world_body = world.axis_point(s);
  state.v_world = t_s >= 0.0 ? Vec3(speed_m_s * tangent) : Vec3::Zero();
  state.q_world_body =
      Quat(R_world_axis) *
      Quat(Eigen::AngleAxisd(shake.amplitude_rad * std::sin(phase), shake.axis_body));
  state.w_body =
      shake.axis_body * shake.amplitude_rad * 2.0 * M_PI * shake.frequency_hz * std::cos(phase);
  return state;
}

RunFigures fly(const sim::World& world, double speed_m_s, const Shaking& shake, uint64_t seed) {
  sim::RgbdCameraConfig camera_config;
  camera_config.threads = 2;  // same image for any thread count
  sim::RgbdCamera camera(world, camera_config, seed);
  for (int i = -kExposureWarmupFrames; i < 0; ++i) {
    const double t_s = i / kFrameRateHz;
    camera.render_grey(std::vector<RigidBodyState>{state_at(world, speed_m_s, Shaking{}, -1.0)},
                       t_s);
  }
  FeatureTracker tracker(FeatureTrackerConfig{});
  RunFigures figures;
  figures.min_tracked = 1 << 30;
  const int frames = static_cast<int>(kFlightS * kFrameRateHz);
  for (int i = 0; i < frames; ++i) {
    const double t_s = i / kFrameRateHz;
    const GreyFrame grey = camera.render_grey(
        std::vector<RigidBodyState>{state_at(world, speed_m_s, shake, t_s)}, t_s);
    const FeatureTrackResult r = tracker.track(grey);
    figures.mean_exposure_ms += 1e3 * grey.exposure_s / frames;
    if (i == 0) continue;  // the first frame only detects
    figures.min_tracked = std::min(figures.min_tracked, r.tracked);
    figures.mean_tracked += static_cast<double>(r.tracked) / (frames - 1);
    figures.mean_flow_px += r.mean_flow_px / (frames - 1);
  }
  std::printf(
      "%.1f m/s, shaking %.1f deg at %.0f Hz: min tracked %d, mean tracked %.1f, mean flow %.1f "
      "px/frame, mean exposure %.1f ms\n",
      speed_m_s, shake.amplitude_rad * 180.0 / M_PI, shake.frequency_hz, figures.min_tracked,
      figures.mean_tracked, figures.mean_flow_px, figures.mean_exposure_ms);
  return figures;
}

// Each run renders 68 frames at 640x480 with three blur sub-frames; they are flown once and shared.
class FeaturesOnSimulatedTunnelFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const sim::World world(sim::resolve_world("straight"));
    Shaking shake;
    shake.amplitude_rad = 3.0 * M_PI / 180.0;
    shake.frequency_hz = 6.0;
    runs_ = new Runs{fly(world, 0.5, Shaking{}, 5), fly(world, 1.0, Shaking{}, 5),
                     fly(world, 2.0, Shaking{}, 5), fly(world, 0.5, shake, 5)};
  }
  static void TearDownTestSuite() {
    delete runs_;
    runs_ = nullptr;
  }
  struct Runs {
    RunFigures slow, medium, fast, slow_shaken;
  };
  static Runs* runs_;
};
FeaturesOnSimulatedTunnelFlight::Runs* FeaturesOnSimulatedTunnelFlight::runs_ = nullptr;

TEST_F(FeaturesOnSimulatedTunnelFlight, MinimumTrackedFallsAsSpeedRises) {
  const Runs& r = *runs_;
  EXPECT_GT(r.slow.min_tracked, r.medium.min_tracked);
  EXPECT_GT(r.medium.min_tracked, r.fast.min_tracked);
  EXPECT_GT(r.slow.mean_tracked, r.medium.mean_tracked);
  EXPECT_GT(r.medium.mean_tracked, r.fast.mean_tracked);
  // Survivors' image motion grows with speed (less than linearly: the fastest-moving features
  // near the image edge are the ones lost).
  EXPECT_GT(r.medium.mean_flow_px, r.slow.mean_flow_px);
  EXPECT_GT(r.fast.mean_flow_px, r.medium.mean_flow_px);
  // The paper's practical range keeps enough features for the estimator (> 20 at 1.0-1.5 m/s).
  EXPECT_GT(r.medium.min_tracked, 20);
}

TEST_F(FeaturesOnSimulatedTunnelFlight, ShakingAtLowSpeedLowersTheMinimum) {
  const Runs& r = *runs_;
  EXPECT_LT(r.slow_shaken.min_tracked, r.slow.min_tracked);
  EXPECT_GT(r.slow_shaken.mean_flow_px, r.slow.mean_flow_px);
}

}  // namespace
}  // namespace tunnelfly::estimation
