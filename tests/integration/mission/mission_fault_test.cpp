// GIVEN the curved_2 tunnel (45 deg bend between s = 2.0 and 3.96 m) WHEN a simulated hardware
// fault (sim.fault.*, vehicle/sim/faults/fault_schedule.h) strikes while the vehicle flies the bend
// THEN the mission ends in its defined safe behaviour, and the fault demonstrably happened:
//   camera blackout 0.5 s  -> map watchdog warning, the vehicle flies on; success, no contact
//   mapping worker stalled -> map watchdog warning, the governor slows and the vehicle stops on
//                             the known path, flies on when the map updates; success, no contact
//   depth-noise burst x10  -> the mapping filter keeps the walls where they are; success, no
//   contact depth-noise burst x100 -> the depth-quality gate maps none of it (a blackout); no
//   contact IMU spike              -> the VIO absorbs it: success, no contact; on the
//                             TruthPoseEstimator stand-in only the estimated body rate sees it: the
//                             very same flight as without it
//   IMU dropout            -> the estimate is unhealthy: a safe stop in the tunnel (no contact);
//                             before it a hold until the operator resumes, then success
// The fault times are from a normal flight's log (docs/security.md, "Faults injected").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

// Seed 2: seed 1 of curved_2 touches a wall after the bend without any fault on this base (a
// known pre-existing failure of CatalogueMission.curved_2_seed1, reported in docs/security.md).
constexpr uint64_t kSeed = 2;
// curved_2 seed 2 at 1.0 m/s without faults: the reference enters the bend (s = 2.0 m) at this
// simulated time and leaves it (s = 3.96 m) at 9.36 s (flight.csv of --log-dir).
constexpr double kBendStartS = 7.4;

VehicleConfig config_with(const std::vector<std::string>& overrides) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  for (const std::string& kv : overrides) params.apply_override(kv);
  return config;
}

MissionOptions mission_options() {
  MissionOptions options;
  options.flight.speed_mps = 1.0;
  options.flight.seed = kSeed;
  options.auto_confirm = true;
  return options;
}

const sim::World& curved_2() {
  static const sim::World world(sim::resolve_world("curved_2"));
  return world;
}

MissionResult fly(const std::vector<std::string>& overrides) {
  return fly_mission(curved_2(), config_with(overrides), mission_options());
}

std::string at(const char* key, double v) { return std::string(key) + "=" + std::to_string(v); }

void expect_safe_success(const MissionResult& r, const std::string& what) {
  EXPECT_EQ(r.flight.outcome, "success") << what << ": " << r.failure_reason;
  EXPECT_EQ(r.state_reached, "HOVER") << what;
  EXPECT_EQ(r.flight.wall_contacts, 0) << what;
  EXPECT_GT(r.flight.min_clearance_m, 0.0) << what;
}

const MissionResult& baseline() {
  static const MissionResult r = fly({});
  return r;
}

TEST(MissionFaults, WithoutFaultsNothingIsInjectedAndTheMapNeverGoesStale) {
  const MissionResult& r = baseline();
  expect_safe_success(r, "no fault");
  EXPECT_EQ(r.faults.camera_frames_dropped, 0);
  EXPECT_EQ(r.faults.depth_frames_noised, 0);
  EXPECT_EQ(r.faults.imu_samples_spiked, 0);
  EXPECT_EQ(r.faults.mapping_ticks_stalled, 0);
  EXPECT_EQ(r.faults.imu_samples_dropped, 0);
  EXPECT_EQ(r.map_stale_warnings, 0) << "the watchdog must not fire in a normal flight";
  EXPECT_EQ(r.depth_frames_rejected, 0) << "the depth-quality gate must pass a working sensor";
}

TEST(MissionFaults, CameraBlackoutInTheBendIsWarnedAndTheVehicleFliesOn) {
  const MissionResult r = fly({at("sim.fault.camera_blackout_start_s", kBendStartS + 0.5),
                               "sim.fault.camera_blackout_duration_s=0.5"});
  expect_safe_success(r, "camera blackout 0.5 s");
  EXPECT_NEAR(r.faults.camera_frames_dropped, 15, 1) << "0.5 s at 30 Hz";
  EXPECT_GE(r.map_stale_warnings, 1) << "the operator is told the map stopped updating";
}

TEST(MissionFaults, StalledMappingWorkerStopsTheVehicleUntilTheMapUpdates) {
  const MissionResult r = fly({at("sim.fault.mapping_stall_start_s", kBendStartS + 0.5),
                               "sim.fault.mapping_stall_duration_s=3"});
  expect_safe_success(r, "mapping stalled 3 s");
  EXPECT_GE(r.faults.mapping_ticks_stalled, 89) << "3 s of 30 Hz camera ticks";
  EXPECT_GE(r.map_stale_warnings, 1);
  // No new map: the known horizon stops growing; the vehicle flies what the frozen map knows to be
  // free, brakes to RECOVER where that runs out and flies on once the map updates.
  EXPECT_GE(r.recovery_stops, 1) << "min tunnel speed " << r.min_tunnel_speed_mps;
  EXPECT_GE(r.recoveries, 1);
  EXPECT_LT(r.min_tunnel_speed_mps, 0.3);
  EXPECT_GT(r.flight.duration_s, baseline().flight.duration_s + 0.5) << "it waited for the map";
}

TEST(MissionFaults, DepthNoiseBurstInTheBendCausesNoContact) {
  const MissionResult r =
      fly({at("sim.fault.depth_noise_start_s", kBendStartS), "sim.fault.depth_noise_duration_s=1.5",
           "sim.fault.depth_noise_factor=10"});
  expect_safe_success(r, "depth noise x10 for 1.5 s");
  EXPECT_GT(r.faults.depth_frames_noised, 10);
  EXPECT_EQ(r.depth_frames_rejected, 0) << "10x the L515's noise still describes the walls";
}

// 100x the sensor's noise (25 cm std at 1 m) is no longer a surface: mapped, it put the vehicle
// into the wall (3 contacts, clearance abort). The depth-quality gate (mapping/depth_quality.h)
// keeps such frames out, so the burst becomes a short blackout: warned, slowed, survived.
TEST(MissionFaults, DepthNoiseBurstBeyondTheSensorIsNotMappedAndCausesNoContact) {
  const MissionResult r =
      fly({at("sim.fault.depth_noise_start_s", kBendStartS), "sim.fault.depth_noise_duration_s=1.5",
           "sim.fault.depth_noise_factor=100"});
  expect_safe_success(r, "depth noise x100 for 1.5 s");
  EXPECT_GT(r.depth_frames_rejected, 10);
  EXPECT_GE(r.map_stale_warnings, 1);
}

// The debugging stand-in (TruthPoseEstimator) reads the IMU only for the body rate and its health,
// and nothing downstream flies on the estimated rate, so the spike must change nothing there.
TEST(MissionFaults, ImuSpikeReachesOnlyTheStandInsEstimatedRateSoTheFlightIsUnchanged) {
  const MissionResult base = fly({"estimator.truth_stand_in=1"});
  const MissionResult r =
      fly({"estimator.truth_stand_in=1", at("sim.fault.imu_spike_start_s", kBendStartS + 0.5),
           "sim.fault.imu_spike_duration_s=0.02"});
  expect_safe_success(r, "IMU spike, stand-in");
  EXPECT_EQ(r.faults.imu_samples_spiked, 8) << "0.02 s at 400 Hz";
  EXPECT_EQ(r.flight.duration_s, base.flight.duration_s);
  EXPECT_EQ(r.flight.min_clearance_m, base.flight.min_clearance_m);
  EXPECT_EQ(r.replans, base.replans);
}

// The VIO integrates the spike (8 samples of a saturated accelerometer and gyro): the IMU factor
// over that interval is wrong, the window's visual constraints pull the estimate back, and the
// flight goes on without contact; the estimate error stays within what a normal flight shows.
TEST(MissionFaults, ImuSpikeIsAbsorbedByTheVisualInertialOdometry) {
  const MissionResult r = fly({at("sim.fault.imu_spike_start_s", kBendStartS + 0.5),
                               "sim.fault.imu_spike_duration_s=0.02"});
  expect_safe_success(r, "IMU spike, VIO");
  EXPECT_EQ(r.faults.imu_samples_spiked, 8) << "0.02 s at 400 Hz";
  EXPECT_LT(r.estimate_rmse_m, 0.10) << "the bound of the VIO flights (mission_vio_test)";
}

// The IMU falls silent in the bend: the estimator declares itself unhealthy (no pose can be
// propagated without it) and the mission stops safely inside the tunnel, touching nothing.
TEST(MissionFaults, ImuDropoutInTheTunnelIsASafeStop) {
  const MissionResult r = fly({at("sim.fault.imu_dropout_start_s", kBendStartS + 0.5),
                               "sim.fault.imu_dropout_duration_s=0.5"});
  EXPECT_EQ(r.flight.outcome, "aborted") << r.failure_reason;
  EXPECT_EQ(r.state_reached, "ABORT");
  EXPECT_NE(r.abort_reason.find("IMU silent"), std::string::npos) << r.abort_reason;
  EXPECT_EQ(r.flight.wall_contacts, 0) << r.failure_reason;
  EXPECT_GT(r.flight.min_clearance_m, 0.0);
  EXPECT_NEAR(r.faults.imu_samples_dropped, 200, 1) << "0.5 s at 400 Hz";
}

// Before the tunnel the same dropout holds the vehicle; once the IMU is back the operator resumes
// and the mission flies the tunnel as if nothing had happened. At t = 2 s the vehicle holds to
// settle (the VIO initialised from the still IMU of its first second).
TEST(MissionFaults, ImuDropoutBeforeTheTunnelHoldsUntilTheOperatorResumes) {
  MissionFlight flight(
      curved_2(),
      config_with({"sim.fault.imu_dropout_start_s=2.0", "sim.fault.imu_dropout_duration_s=0.3"}),
      mission_options());
  bool warned = false;
  CommandAck resume;
  while (flight.step()) {
    for (const mission::MissionEvent& e : flight.take_events()) {
      warned = warned || e.text.find("IMU silent") != std::string::npos;
    }
    if (warned && resume.result != CommandResult::kAccepted && flight.estimate().healthy &&
        flight.mission().held()) {
      resume = flight.handle_command({1, CommandKind::kResume, 0.0, "test-operator"});
    }
  }
  const MissionResult r = flight.result();
  EXPECT_TRUE(warned) << "the hold names the IMU";
  EXPECT_EQ(resume.result, CommandResult::kAccepted) << resume.reason;
  expect_safe_success(r, "IMU dropout before the tunnel, then resume");
  EXPECT_NEAR(r.faults.imu_samples_dropped, 120, 1) << "0.3 s at 400 Hz";
}

}  // namespace
}  // namespace tunnelfly::app
