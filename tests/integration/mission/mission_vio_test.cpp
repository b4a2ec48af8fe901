// GIVEN the autonomous mission flying on the visual-inertial odometry (the default estimator:
// features tracked on the simulated grey camera at 15 Hz with registered depth, a sliding window on
// Ceres) instead of the truth stand-in WHEN it flies a tunnel, or the camera goes dark THEN it
// flies the tunnel without touching it on an estimate a few centimetres from the truth, rides a
// short blackout out on the IMU (degraded), and stops safely when the blackout makes it lost or a
// textureless wall makes the camera contradict the IMU.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

// The VIO's settings, today the defaults, spelled out so these flights stay on the VIO whatever
// the defaults become.
const std::vector<std::string> kVio = {"estimator.truth_stand_in=0", "run.feature_rate_hz=15",
                                       "camera.grey.width=320", "camera.grey.height=240"};

VehicleConfig vio_config(std::vector<std::string> extra = {}) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  for (const std::string& kv : kVio) params.apply_override(kv);
  for (const std::string& kv : extra) params.apply_override(kv);
  return config;
}

MissionOptions options(uint64_t seed, double speed_mps) {
  MissionOptions o;
  o.flight.speed_mps = speed_mps;
  o.flight.seed = seed;
  o.auto_confirm = true;
  return o;
}

const sim::World& world(const char* name) {
  static const sim::World straight(sim::resolve_world("straight"));
  static const sim::World curved_2(sim::resolve_world("curved_2"));
  // The straight tunnel with uniform grey walls from s = 2 to 4 m (a painted duct section).
  static const sim::World plain_section(sim::resolve_world(TUNNELFLY_PLAIN_SECTION_WORLD));
  const std::string n(name);
  if (n == "straight") return straight;
  if (n == "curved_2") return curved_2;
  if (n == "plain_section") return plain_section;
  throw std::invalid_argument("mission_vio_test: no world '" + n + "'");
}

struct VioFlight {
  MissionResult result;
  double position_rmse_m = 0.0;  // estimate vs truth at the control rate, whole flight
  bool was_degraded = false, was_lost = false;
};

VioFlight fly(const char* world_name, uint64_t seed, std::vector<std::string> extra = {},
              double speed_mps = 1.0) {
  MissionFlight flight(world(world_name), vio_config(std::move(extra)), options(seed, speed_mps));
  EXPECT_NE(flight.vio(), nullptr) << "estimator.truth_stand_in=0 flies the VIO";
  VioFlight out;
  double sum2 = 0.0;
  int n = 0;
  while (flight.step()) {
    if (!flight.stack().controlled_last_tick() || !flight.vio()->initialised()) continue;
    const PoseEstimate& e = flight.estimate();
    sum2 += (e.state.p_world_body - flight.truth().p_world_body).squaredNorm();
    ++n;
    out.was_degraded = out.was_degraded || e.health.rfind("degraded", 0) == 0;
    out.was_lost = out.was_lost || e.health.rfind("lost", 0) == 0;
  }
  out.result = flight.result();
  out.position_rmse_m = n > 0 ? std::sqrt(sum2 / n) : INFINITY;
  return out;
}

// Position RMSE over the whole flight (hover, approach, tunnel, exit), measured at 1 m/s: straight
// seed 3 3.2 cm, curved_2 seed 2 6.3 cm (most of it a tilt the IMU cannot tell from its horizontal
// bias while the vehicle flies level: ~2.5 mrad, 2.5 mm of height per metre flown; see
// docs/estimation.md). 10 cm holds both with room and is far below what a broken estimator gives
// (no depth, a wrong extrinsic, a sign error in a factor): those leave the tunnel's 0.3 m.
constexpr double kMaxPositionRmseM = 0.10;

TEST(VioMission, FliesTheStraightTunnelOnItsOwnEstimate) {
  const VioFlight f = fly("straight", 3);
  EXPECT_EQ(f.result.flight.outcome, "success") << f.result.failure_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0);
  EXPECT_LT(f.position_rmse_m, kMaxPositionRmseM);
  EXPECT_FALSE(f.was_lost);
  EXPECT_GT(f.result.min_tracked_features, 0) << "the front end ran in the tunnel";
}

TEST(VioMission, FliesTheBendOnItsOwnEstimate) {
  const VioFlight f = fly("curved_2", 2);
  EXPECT_EQ(f.result.flight.outcome, "success") << f.result.failure_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0);
  EXPECT_LT(f.position_rmse_m, kMaxPositionRmseM);
}

// 0.4 s without frames: the VIO carries the pose on the IMU (degraded after 0.3 s) and is back on
// its features before it would be lost (0.3 + 0.5 s).
TEST(VioMission, AShortCameraBlackoutInTheTunnelIsRiddenOutOnTheImu) {
  const VioFlight f =
      fly("curved_2", 2,
          {"sim.fault.camera_blackout_start_s=9", "sim.fault.camera_blackout_duration_s=0.4"});
  EXPECT_EQ(f.result.flight.outcome, "success") << f.result.failure_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0);
  EXPECT_TRUE(f.was_degraded) << "0.4 s without frames exceeds estimation.vio.frame_timeout";
  EXPECT_FALSE(f.was_lost);
  EXPECT_GT(f.result.faults.camera_frames_dropped, 0);
}

// 1.5 s without frames in the bend: the VIO declares itself lost and the mission stops safely.
TEST(VioMission, ALongCameraBlackoutInTheTunnelIsASafeStop) {
  const VioFlight f =
      fly("curved_2", 2,
          {"sim.fault.camera_blackout_start_s=9", "sim.fault.camera_blackout_duration_s=1.5"});
  EXPECT_EQ(f.result.flight.outcome, "aborted") << f.result.failure_reason;
  EXPECT_TRUE(f.was_lost);
  EXPECT_NE(f.result.abort_reason.find("lost"), std::string::npos) << f.result.abort_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0) << f.result.failure_reason;
}

// The IMU falls silent for 0.5 s in the bend: the VIO is lost at once (no pose can be propagated)
// and the mission stops; the window keeps placing the vehicle on its features while it brakes
// (the silent interval's IMU factor is widened, not trusted), so the stop touches nothing.
TEST(VioMission, AnImuDropoutInTheTunnelIsASafeStopOnTheFeatures) {
  const VioFlight f = fly(
      "curved_2", 2, {"sim.fault.imu_dropout_start_s=7.9", "sim.fault.imu_dropout_duration_s=0.5"});
  EXPECT_EQ(f.result.flight.outcome, "aborted") << f.result.failure_reason;
  EXPECT_NE(f.result.abort_reason.find("IMU silent"), std::string::npos) << f.result.abort_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0) << f.result.failure_reason;
  EXPECT_LT(f.position_rmse_m, kMaxPositionRmseM) << "the stop is flown on a pose, not a guess";
}

// Uniform grey walls: the front end's "features" there are sensor noise and the LED's falloff,
// which move with the camera and so say the vehicle stands still while the IMU feels it fly on.
// The VIO stops believing the camera at the first solve that contradicts the IMU, dead-reckons
// on the IMU, and is lost; the mission stops on that pose without touching the wall. (Before the
// gate the estimate stalled, the controller pushed on to 2.5 m/s and the flight ended 1.1 m off
// with two contacts.)
TEST(VioMission, ATexturelessWallSectionIsASafeStopOnTheImu) {
  const VioFlight f = fly("plain_section", 1);
  EXPECT_EQ(f.result.flight.outcome, "aborted") << f.result.failure_reason;
  EXPECT_TRUE(f.was_lost);
  EXPECT_NE(f.result.abort_reason.find("contradicts the IMU"), std::string::npos)
      << f.result.abort_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0) << f.result.failure_reason;
  EXPECT_LT(f.position_rmse_m, kMaxPositionRmseM) << "the stop is flown on a pose, not a guess";
}

// The same wall at 2 m/s, seed 4: the 9 px KLT window keeps only a few of the wall's false
// features, too few to lift the window's IMU chi2 over its gate while they drag it 2-11 cm. Their
// reprojection error (5.1 px against at most 1.1 px in normal flight) stops the camera being
// believed 0.5 s before the chi2 gate would. Without that gate this flight struck the wall at
// 1.5 m/s (docs/estimation.md; over 10 seeds at 2 m/s: 2 crashes without it, 10 safe stops with).
TEST(VioMission, AFewFalseFeaturesOnATexturelessWallAreASafeStop) {
  const VioFlight f = fly("plain_section", 4, {}, 2.0);
  EXPECT_EQ(f.result.flight.outcome, "aborted") << f.result.failure_reason;
  EXPECT_NE(f.result.abort_reason.find("reprojection RMS"), std::string::npos)
      << f.result.abort_reason;
  EXPECT_EQ(f.result.flight.wall_contacts, 0) << f.result.failure_reason;
  EXPECT_LT(f.position_rmse_m, kMaxPositionRmseM) << "the stop is flown on a pose, not a guess";
}

}  // namespace
}  // namespace tunnelfly::app
