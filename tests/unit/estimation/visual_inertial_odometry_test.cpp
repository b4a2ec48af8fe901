// GIVEN a synthetic flight through a 0.6 m square tube around the world x axis (still for 1.5 s,
// then along +x up to 1 m/s with gentle lateral, vertical and attitude sines), its IMU at 400 Hz in
// closed form (specific_force_body = R^T (a_world - g_world), w_body the ZYX body rate) and camera
// frames at 15 Hz projecting the tube wall's landmarks exactly (normalised coordinates and z-depth,
// the sim's forward camera) WHEN the VisualInertialOdometry is fed the IMU up to each frame, then
// the frame THEN it initialises while still, tracks the known truth to a few cm over the run, turns
// degraded and then lost without features, lost when the IMU stops, and refuses a sample out of
// order; and its window's keyframe rule drops the new frames while hovering (keeping a keyframe
// every keyframe_max_interval_s, the estimate within a millimetre) and marginalises the oldest
// keyframe when the features move while flying.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/sliding_window.h"
#include "vehicle/estimation/vio_config.h"
#include "vehicle/estimation/visual_inertial_odometry.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kImuRateHz = 400.0, kFrameRateHz = 15.0;
constexpr double kStillS = 1.5;  // holding still before the motion starts

// f(tau) = A (1 - cos w tau)^2 / 4 for tau > 0, else 0: from 0 to A and back, with its first and
// second derivatives continuous at the start (so the IMU readings are too).
struct Bump {
  double A, w;
  double f(double tau) const {
    return tau <= 0.0 ? 0.0 : A * std::pow(1.0 - std::cos(w * tau), 2) / 4;
  }
  double df(double tau) const {
    return tau <= 0.0 ? 0.0 : A * (1.0 - std::cos(w * tau)) * std::sin(w * tau) * w / 2.0;
  }
  double ddf(double tau) const {
    if (tau <= 0.0) return 0.0;
    const double c = std::cos(w * tau), s = std::sin(w * tau);
    return A * w * w / 2.0 * (s * s + (1.0 - c) * c);
  }
};

// The flight: x ramps to kSpeed over kRampS (raised cosine in velocity), y, z, roll, pitch and yaw
// follow bumps; pitch starts at kPitch0 (a tilted vehicle at rest). All of it placed in the world
// at p0 and turned by yaw0 about the vertical (which leaves the IMU's readings as they are).
struct Truth {
  static constexpr double kSpeed = 1.0, kRampS = 1.5, kPitch0 = 0.03;
  Vec3 p0 = Vec3::Zero();
  double yaw0 = 0.0;
  double still_s = kStillS;  // holding still until then (a large value: hovering throughout)
  Quat anchor() const { return Quat(Eigen::AngleAxisd(yaw0, Vec3::UnitZ())); }
  Bump y{0.12, 2.0 * M_PI * 0.35}, z{-0.06, 2.0 * M_PI * 0.5};
  Bump roll{-0.06, 2.0 * M_PI * 0.55}, pitch{0.05, 2.0 * M_PI * 0.45}, yaw{0.15, 2.0 * M_PI * 0.3};

  static void surge(double tau, double& x, double& v, double& a) {
    if (tau <= 0.0) {
      x = v = a = 0.0;
    } else if (tau < kRampS) {
      const double u = M_PI * tau / kRampS;
      x = kSpeed / 2.0 * (tau - kRampS / M_PI * std::sin(u));
      v = kSpeed / 2.0 * (1.0 - std::cos(u));
      a = kSpeed * M_PI / (2.0 * kRampS) * std::sin(u);
    } else {
      x = kSpeed * kRampS / 2.0 + kSpeed * (tau - kRampS);
      v = kSpeed;
      a = 0.0;
    }
  }

  NavState state(double t) const {
    const double tau = t - still_s;
    double x, vx, ax;
    surge(tau, x, vx, ax);
    NavState s;
    s.t_s = t;
    s.p_world_body = Vec3(x, y.f(tau), z.f(tau));
    s.v_world = Vec3(vx, y.df(tau), z.df(tau));
    s.q_world_body = Quat(Eigen::AngleAxisd(yaw.f(tau), Vec3::UnitZ()) *
                          Eigen::AngleAxisd(kPitch0 + pitch.f(tau), Vec3::UnitY()) *
                          Eigen::AngleAxisd(roll.f(tau), Vec3::UnitX()));
    s.p_world_body = p0 + anchor() * s.p_world_body;
    s.v_world = anchor() * s.v_world;
    s.q_world_body = anchor() * s.q_world_body;
    return s;
  }
  Vec3 accel_world(double t) const {
    const double tau = t - still_s;
    double x, vx, ax;
    surge(tau, x, vx, ax);
    return anchor() * Vec3(ax, y.ddf(tau), z.ddf(tau));
  }
  // The ZYX Euler rates in the body frame.
  Vec3 w_body(double t) const {
    const double tau = t - still_s;
    const double phi = roll.f(tau), theta = kPitch0 + pitch.f(tau);
    const double dphi = roll.df(tau), dtheta = pitch.df(tau), dpsi = yaw.df(tau);
    return Vec3(dphi - dpsi * std::sin(theta),
                dtheta * std::cos(phi) + dpsi * std::cos(theta) * std::sin(phi),
                -dtheta * std::sin(phi) + dpsi * std::cos(theta) * std::cos(phi));
  }
  ImuSample imu(double t) const {
    ImuSample s;
    s.t_s = t;
    s.specific_force_body = state(t).q_world_body.conjugate() * (accel_world(t) - gravity_world());
    s.w_body = w_body(t);
    return s;
  }
};

// The sim's forward camera (vehicle/sim/sensors): 0.1 m ahead of the body centre, optical
// z = body x, x = -body y, y = -body z; a 640x480 image at 380 px focal length.
CameraExtrinsics forward_camera() {
  CameraExtrinsics e;
  e.p_body_cam = Vec3(0.1, 0.0, 0.0);
  e.R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return e;
}
constexpr double kFocalPx = 380.0, kWidthPx = 640.0, kHeightPx = 480.0;
constexpr double kMaxRangeM = 5.0;  // the far tunnel is dark: no features beyond

// Points on the four walls of a 0.6 m square tube around the flight's x axis, every 0.25 m along
// it.
std::vector<Vec3> tube_landmarks(const Truth& truth) {
  std::vector<Vec3> out;
  for (double x = -1.0; x <= 12.0; x += 0.25) {
    for (double s : {-0.225, -0.075, 0.075, 0.225}) {
      for (const Vec3& l : {Vec3(x, 0.3, s), Vec3(x, -0.3, s), Vec3(x, s, 0.3), Vec3(x, s, -0.3)}) {
        out.push_back(truth.p0 + truth.anchor() * l);
      }
    }
  }
  return out;
}

// What a real IMU adds to the truth: constant biases and white noise (densities as ImuNoise).
struct ImuErrors {
  Vec3 accel_bias = Vec3::Zero(), gyro_bias = Vec3::Zero();
  double accel_noise_density = 0.0, gyro_noise_density = 0.0;
  unsigned seed = 1;
};

class Flight {
 public:
  explicit Flight(const ImuErrors& errors = {}, const Truth& truth = {})
      : truth_(truth), landmarks_(tube_landmarks(truth)), errors_(errors), rng_(errors.seed) {}

  const Truth& truth() const { return truth_; }
  double last_imu_t() const { return (next_imu_ - 1) / kImuRateHz; }

  // Every IMU sample up to t_s (inclusive).
  void feed_imu_until(PoseEstimator& vio, double t_s) {
    while (next_imu_ / kImuRateHz <= t_s + 1e-12) {
      ImuSample s = truth_.imu(next_imu_ / kImuRateHz);
      const double sa = errors_.accel_noise_density * std::sqrt(kImuRateHz);
      const double sg = errors_.gyro_noise_density * std::sqrt(kImuRateHz);
      s.specific_force_body += errors_.accel_bias + sa * Vec3(n_(rng_), n_(rng_), n_(rng_));
      s.w_body += errors_.gyro_bias + sg * Vec3(n_(rng_), n_(rng_), n_(rng_));
      vio.add_imu(s);
      ++next_imu_;
    }
  }

  // The landmarks the camera sees at t_s, exactly projected.
  VisualFrame frame(double t_s) {
    const NavState body = truth_.state(t_s);
    const CameraExtrinsics e = forward_camera();
    const Mat3 R_world_cam = body.q_world_body.toRotationMatrix() * e.R_body_cam;
    const Vec3 p_world_cam = body.p_world_body + body.q_world_body * e.p_body_cam;
    VisualFrame f;
    f.t_s = t_s;
    f.extrinsics = e;
    f.focal_px = kFocalPx;
    std::map<int64_t, int> track;
    for (size_t id = 0; id < landmarks_.size(); ++id) {
      const Vec3 c = R_world_cam.transpose() * (landmarks_[id] - p_world_cam);
      if (c.z() < 0.2 || c.z() > kMaxRangeM) continue;
      const double u = kFocalPx * c.x() / c.z() + kWidthPx / 2,
                   v = kFocalPx * c.y() / c.z() + kHeightPx / 2;
      if (u < 0.0 || u >= kWidthPx || v < 0.0 || v >= kHeightPx) continue;
      FeatureObservation o;
      o.id = static_cast<int64_t>(id);
      o.x_norm = c.x() / c.z();
      o.y_norm = c.y() / c.z();
      o.depth_m = c.z();
      const auto it = track_.find(o.id);
      o.track_length = it == track_.end() ? 1 : it->second + 1;
      if (o.track_length > 1) ++f.tracked;
      track[o.id] = o.track_length;
      f.features.push_back(o);
    }
    track_ = std::move(track);
    return f;
  }

 private:
  Truth truth_;
  std::vector<Vec3> landmarks_;
  ImuErrors errors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  int next_imu_ = 0;
  std::map<int64_t, int> track_;  // id -> frames observed so far
};

double frame_time(int k) { return k / kFrameRateHz; }

// Every frame before t_s, each after the IMU up to it; returns the index of the next frame.
int fly_until(Flight& flight, PoseEstimator& vio, double t_s) {
  int k = 1;
  for (; frame_time(k) < t_s; ++k) {
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
  }
  return k;
}

double position_error(const PoseEstimate& e, const Truth& truth, double t) {
  return (e.state.p_world_body - truth.state(t).p_world_body).norm();
}

double attitude_error(const PoseEstimate& e, const Truth& truth, double t) {
  return e.state.q_world_body.angularDistance(truth.state(t).q_world_body);
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// The generator itself: w_body is the body rate of state()'s attitude and the specific force
// integrates (with the preintegration's own predict) to the next state.
TEST(VioSynthetic, TheSyntheticImuIsConsistentWithTheTrajectory) {
  Truth truth;
  truth.p0 = Vec3(3.0, -2.0, 1.5);
  truth.yaw0 = 2.2;
  for (double t : {1.0, 1.8, 2.6, 3.3, 4.9}) {
    const double h = 1e-5;
    const Quat dq = truth.state(t).q_world_body.conjugate() * truth.state(t + h).q_world_body;
    const Eigen::AngleAxisd aa(dq);
    const Vec3 w_fd = aa.angle() * aa.axis() / h;
    EXPECT_LT((w_fd - truth.w_body(t + h / 2)).norm(), 1e-6) << "t = " << t;
  }
  ImuPreintegration pre(truth.imu(2.0), Vec3::Zero(), Vec3::Zero());
  for (int n = 1; n <= 400; ++n) pre.add(truth.imu(2.0 + n / kImuRateHz));
  const NavState end = pre.predict(truth.state(2.0));
  EXPECT_LT((end.p_world_body - truth.state(3.0).p_world_body).norm(), 1e-5);
  EXPECT_LT((end.v_world - truth.state(3.0).v_world).norm(), 1e-5);
  EXPECT_LT(end.q_world_body.angularDistance(truth.state(3.0).q_world_body), 1e-6);
}

TEST(VisualInertialOdometry, InitialisesWhileStillAndTracksASyntheticTubeFlight) {
  Flight flight;
  const Truth& truth = flight.truth();
  VisualInertialOdometry vio(VioConfig{}, truth.state(0.0).p_world_body, 0.0);
  EXPECT_TRUE(vio.uses_frames());

  flight.feed_imu_until(vio, 0.5);
  const PoseEstimate early = vio.estimate(0.5);
  EXPECT_FALSE(vio.initialised());
  EXPECT_FALSE(early.healthy);
  EXPECT_TRUE(starts_with(early.health, "initialising")) << early.health;

  const int frames = static_cast<int>(std::lround((kStillS + 5.0) * kFrameRateHz));
  double max_position_error = 0.0, max_attitude_error = 0.0;
  int unhealthy_after_start = 0, not_ok_after_start = 0;
  std::string first_not_ok;
  PoseEstimate last;
  double t_last = 0.0;
  for (int k = 1; k <= frames; ++k) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    vio.add_frame(flight.frame(t));
    last = vio.estimate(t);
    t_last = t;
    if (t < 0.95) {  // the static initialisation needs 1 s of samples
      EXPECT_FALSE(last.healthy) << "t = " << t;
      EXPECT_TRUE(starts_with(last.health, "initialising")) << last.health;
      continue;
    }
    EXPECT_TRUE(vio.initialised()) << "t = " << t;
    if (t < 1.2) continue;  // the window's first frame has no landmark seen twice yet
    if (!last.healthy) ++unhealthy_after_start;
    if (last.health != "ok") {
      if (not_ok_after_start++ == 0) first_not_ok = last.health + " at t = " + std::to_string(t);
    }
    max_position_error = std::max(max_position_error, position_error(last, truth, t));
    max_attitude_error = std::max(max_attitude_error, attitude_error(last, truth, t));
  }
  EXPECT_EQ(unhealthy_after_start, 0);
  EXPECT_EQ(not_ok_after_start, 0) << "first: " << first_not_ok;
  EXPECT_GT(vio.window_stats().newest_constraints, VioConfig{}.min_features);
  const double final_position_error = position_error(last, truth, t_last);
  const double final_attitude_error = attitude_error(last, truth, t_last);
  const double travelled = truth.state(t_last).p_world_body.x();
  std::printf("VIO synthetic: %.2f m flown; final error %.3g m, %.3g rad; max %.3g m, %.3g rad\n",
              travelled, final_position_error, final_attitude_error, max_position_error,
              max_attitude_error);
  ASSERT_GT(travelled, 4.0);
  // Measured (exact data): final 8e-6 m and 3.4e-6 rad, at most 2.2e-5 m and 3.4e-6 rad over the
  // run. The bounds leave a factor 40; landmarks placed with R_body_cam transposed are off by
  // centimetres. (Exact readings would also let the IMU alone keep up: the next test is the one
  // where the camera must do the work.)
  EXPECT_LT(final_position_error, 1e-3);
  EXPECT_LT(final_attitude_error, 1e-3);
  EXPECT_LT(max_position_error, 1e-3);
  EXPECT_LT(max_attitude_error, 1e-3);
  // Between frames the estimate follows the IMU.
  flight.feed_imu_until(vio, t_last + 0.04);
  const PoseEstimate between = vio.estimate(flight.last_imu_t());
  EXPECT_TRUE(between.healthy) << between.health;
  EXPECT_LT(position_error(between, truth, flight.last_imu_t()), 0.03);
}

// The IMU with the simulated IMU's white noise (ImuNoise{}, the BMI088 datasheet; the VIO assumes
// x10) and constant biases: alone (no camera frame) it drifts by about 10 cm in 5 s; with the
// tube's (exact) features the estimate must stay within a few cm.
TEST(VisualInertialOdometry, FeaturesHoldTheEstimateWhereTheNoisyImuAloneDrifts) {
  const VioConfig config;
  ImuErrors errors;
  errors.accel_bias = Vec3(0.01, -0.01, 0.08);  // horizontal part: a 1.4 mrad tilt at the start
  errors.gyro_bias = Vec3(2e-3, -1.5e-3, 1e-3);
  errors.accel_noise_density = ImuNoise{}.accel_noise_density;
  errors.gyro_noise_density = ImuNoise{}.gyro_noise_density;
  errors.seed = 11;
  const int frames = static_cast<int>(std::lround((kStillS + 5.0) * kFrameRateHz));
  const double t_end = frame_time(frames);

  Flight flight(errors);
  const Truth& truth = flight.truth();
  VisualInertialOdometry vio(config, truth.state(0.0).p_world_body, 0.0);
  double max_position_error = 0.0, max_attitude_error = 0.0;
  int not_ok = 0;
  PoseEstimate last;
  for (int k = 1; k <= frames; ++k) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    vio.add_frame(flight.frame(t));
    last = vio.estimate(t);
    if (t < 1.2) continue;
    ASSERT_TRUE(vio.initialised()) << "t = " << t << ": " << last.health;
    if (!last.healthy || last.health != "ok") ++not_ok;
    max_position_error = std::max(max_position_error, position_error(last, truth, t));
    max_attitude_error = std::max(max_attitude_error, attitude_error(last, truth, t));
  }
  const double final_position_error = position_error(last, truth, t_end);
  const double final_attitude_error = attitude_error(last, truth, t_end);

  Flight imu_only_flight(errors);  // the same IMU samples, no camera frame
  VisualInertialOdometry imu_only(config, truth.state(0.0).p_world_body, 0.0);
  imu_only_flight.feed_imu_until(imu_only, t_end);
  const PoseEstimate dead_reckoned = imu_only.estimate(t_end);
  const double imu_only_error = position_error(dead_reckoned, truth, t_end);
  std::printf(
      "VIO noisy IMU: final error %.3g m, %.3g rad; max %.3g m, %.3g rad; IMU alone %.3g m, "
      "%.3g rad\n",
      final_position_error, final_attitude_error, max_position_error, max_attitude_error,
      imu_only_error, attitude_error(dead_reckoned, truth, t_end));
  EXPECT_EQ(not_ok, 0);
  // Measured (seed 11): final 5.2 mm and 1.5 mrad, at most 7.8 mm and 2.0 mrad over the run; the
  // IMU alone 9.6 cm. (Seeds 1-8: at most 4.8-19.5 mm, the IMU alone 5.9-17 cm.)
  EXPECT_LT(final_position_error, 0.03);
  EXPECT_LT(max_position_error, 0.03);
  EXPECT_LT(max_attitude_error, 0.005);
  EXPECT_GT(imu_only_error, 0.06) << "the IMU alone must drift for the test to mean anything";
}

// "The world frame is the start": the position and yaw given at construction, roll and pitch from
// gravity. The same flight placed elsewhere and turned (the IMU reads the same) is estimated
// there.
TEST(VisualInertialOdometry, TheWorldFrameIsTheGivenStartPositionAndYaw) {
  Truth placed;
  placed.p0 = Vec3(3.0, -2.0, 1.5);
  placed.yaw0 = 2.2;
  Flight flight({}, placed);
  const Truth& truth = flight.truth();
  VisualInertialOdometry vio(VioConfig{}, placed.p0, placed.yaw0);
  flight.feed_imu_until(vio, 0.5);
  const PoseEstimate early = vio.estimate(0.5);
  EXPECT_LT((early.state.p_world_body - placed.p0).norm(), 1e-12);
  EXPECT_LT(attitude_error(early, truth, 0.5), 1e-6) << "roll and pitch from gravity, yaw given";
  const int frames = static_cast<int>(std::lround((kStillS + 2.0) * kFrameRateHz));
  PoseEstimate last;
  for (int k = 1; k <= frames; ++k) {
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
    last = vio.estimate(frame_time(k));
  }
  const double t = frame_time(frames);
  EXPECT_EQ(last.health, "ok");
  EXPECT_GT((truth.state(t).p_world_body - placed.p0).norm(), 1.0) << "it must have flown";
  // Measured: 1.2e-5 m and 3.2e-6 rad, as at the origin.
  EXPECT_LT(position_error(last, truth, t), 1e-3);
  EXPECT_LT(attitude_error(last, truth, t), 1e-3);
}

// A flight fed to the odometry frame by frame up to t_end, with what the keyframe rule did.
struct KeyframeRun {
  int window_frames = 0;     // frames that reached the window (from its first, after initialising)
  double t_window_s = -1.0;  // the window's first frame
  int not_ok = 0;            // frames after the first 0.2 s of the window not "ok"
  double max_position_error = 0.0, final_position_error = 0.0;
  WindowStats stats;
  WindowStats stats_at_mark;  // after the last frame at or before t_mark
};

// `edit` changes each frame before the odometry sees it (with the frame's number).
KeyframeRun fly(const VioConfig& config, Flight& flight, double t_end, double t_mark = 0.0,
                const std::function<void(VisualFrame&, int)>& edit = {}) {
  VisualInertialOdometry vio(config, flight.truth().state(0.0).p_world_body, 0.0);
  KeyframeRun run;
  for (int k = 1; frame_time(k) <= t_end + 1e-9; ++k) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    VisualFrame frame = flight.frame(t);
    if (edit) edit(frame, k);
    vio.add_frame(frame);
    if (vio.window_stats().frames == 0) continue;
    if (run.window_frames++ == 0) run.t_window_s = t;
    if (t <= t_mark + 1e-9) run.stats_at_mark = vio.window_stats();
    const PoseEstimate e = vio.estimate(t);
    run.final_position_error = position_error(e, flight.truth(), t);
    if (t < run.t_window_s + 0.2) continue;
    if (!e.healthy || e.health != "ok") ++run.not_ok;
    run.max_position_error = std::max(run.max_position_error, run.final_position_error);
  }
  run.stats = vio.window_stats();
  return run;
}

// The simulated IMU's noise and biases (as FeaturesHoldTheEstimateWhereTheNoisyImuAloneDrifts).
ImuErrors noisy_imu() {
  ImuErrors errors;
  errors.accel_bias = Vec3(0.01, -0.01, 0.08);
  errors.gyro_bias = Vec3(2e-3, -1.5e-3, 1e-3);
  errors.accel_noise_density = ImuNoise{}.accel_noise_density;
  errors.gyro_noise_density = ImuNoise{}.gyro_noise_density;
  errors.seed = 11;
  return errors;
}

Truth hovering() {
  Truth truth;
  truth.still_s = 1e9;
  return truth;
}

// Hovering (exact features: no parallax at all) with the simulated IMU's noise and biases: once
// the window is full, the second-newest frame is dropped each time, except that a keyframe is
// kept every keyframe_max_interval_s; so the window holds on to its old keyframes (and the
// landmarks they placed) and the estimate stays put.
TEST(SlidingWindowKeyframes, HoveringDropsTheNewFramesAndKeepsTheOldKeyframes) {
  const VioConfig config;
  Flight flight(noisy_imu(), hovering());
  const double t_end = 3.8;
  const KeyframeRun run = fly(config, flight, t_end);
  const WindowStats& w = run.stats;
  std::printf(
      "VIO hovering: %d frames; %lld keyframes marginalised, %lld frames dropped; max %.3g m\n",
      run.window_frames, static_cast<long long>(w.keyframes_marginalized),
      static_cast<long long>(w.frames_dropped), run.max_position_error);
  ASSERT_GT(run.window_frames, 40);
  EXPECT_EQ(w.keyframes_marginalized + w.frames_dropped, run.window_frames - config.window_size)
      << "each frame past a full window takes one out";
  // Measured: 29 dropped, 4 marginalised (one keyframe every 8 frames, 8/15 s, once the window is
  // full at 1.6 s).
  EXPECT_GT(w.frames_dropped, 3 * w.keyframes_marginalized);
  EXPECT_LE(static_cast<double>(w.keyframes_marginalized),
            (t_end - run.t_window_s) / config.keyframe_max_interval_s);
  EXPECT_GE(w.keyframes_marginalized, 3) << "a keyframe at least every keyframe_max_interval_s";
  EXPECT_EQ(run.not_ok, 0);
  // Measured (seed 11): at most 0.42 mm over the 2.8 s; marginalising every frame instead, 4.1 mm
  // (the next test). Seeds 1-4 over 3 s: 0.11-0.48 mm, and 4.9-7.6 mm every frame.
  EXPECT_LT(run.max_position_error, 1.5e-3);
}

// The same hover with a keyframe at least every 0.05 s (less than a frame interval): every frame
// is a keyframe, none is dropped, the oldest is marginalised each time (the window before the
// keyframe rule) and the estimate drifts past the bound the keyframe rule keeps.
TEST(SlidingWindowKeyframes, HoveringWithAShortMaxIntervalMarginalisesEveryFrame) {
  VioConfig config;
  config.keyframe_max_interval_s = 0.05;
  Flight flight(noisy_imu(), hovering());
  const KeyframeRun run = fly(config, flight, 3.8);
  const WindowStats& w = run.stats;
  std::printf("VIO hovering, every frame a keyframe: %lld marginalised, %lld dropped; max %.3g m\n",
              static_cast<long long>(w.keyframes_marginalized),
              static_cast<long long>(w.frames_dropped), run.max_position_error);
  ASSERT_GT(run.window_frames, 40);
  EXPECT_EQ(w.frames_dropped, 0);
  EXPECT_EQ(w.keyframes_marginalized, run.window_frames - config.window_size);
  EXPECT_EQ(run.not_ok, 0);
  EXPECT_GT(run.max_position_error, 1.5e-3) << "the hover test's bound must mean something";
}

// Hovering again, but the tracker loses 70% of its tracks every frame and finds the same points
// again under new ids: the parallax is still zero, yet most of each frame's features are not
// shared with the keyframe before it (the view changed, as far as the window can tell), so every
// frame is a keyframe and the oldest is marginalised.
TEST(SlidingWindowKeyframes, HoveringWithMostTracksReplacedEachFrameKeepsEveryFrame) {
  const VioConfig config;
  Flight flight(noisy_imu(), hovering());
  const auto retrack = [](VisualFrame& f, int k) {
    for (FeatureObservation& o : f.features) {
      if (o.id % 10 < 7) o.id += 1'000'000 * static_cast<int64_t>(k);
    }
  };
  const KeyframeRun run = fly(config, flight, 2.6, 0.0, retrack);
  const WindowStats& w = run.stats;
  ASSERT_GT(run.window_frames, config.window_size + 10);
  EXPECT_EQ(w.frames_dropped, 0);
  EXPECT_EQ(w.keyframes_marginalized, run.window_frames - config.window_size);
  EXPECT_EQ(run.not_ok, 0);
}

// Flying along the tube (the features move by several pixels a frame once the vehicle is under
// way): frames are keyframes by their parallax, far more often than keyframe_max_interval_s alone
// would make them, and the oldest is marginalised.
TEST(SlidingWindowKeyframes, FlyingWithParallaxMarginalisesTheOldestKeyframes) {
  const VioConfig config;
  Flight flight(noisy_imu());
  const double t_mark = kStillS + 0.5, t_end = kStillS + 2.3;  // under way from t_mark
  const KeyframeRun run = fly(config, flight, t_end, t_mark);
  const WindowStats& w = run.stats;
  const int64_t marginalized = w.keyframes_marginalized - run.stats_at_mark.keyframes_marginalized;
  const int64_t dropped = w.frames_dropped - run.stats_at_mark.frames_dropped;
  std::printf(
      "VIO flying: after t = %.2f s, %lld keyframes marginalised, %lld frames dropped; max "
      "%.3g m\n",
      t_mark, static_cast<long long>(marginalized), static_cast<long long>(dropped),
      run.max_position_error);
  ASSERT_GT(run.window_frames, 40);
  EXPECT_EQ(w.keyframes_marginalized + w.frames_dropped, run.window_frames - config.window_size);
  EXPECT_GT(static_cast<double>(marginalized),
            (t_end - t_mark) / config.keyframe_max_interval_s + 1.0)
      << "keyframes by parallax, not by the time rule alone";
  EXPECT_GE(marginalized, 3 * dropped);
  EXPECT_EQ(run.not_ok, 0);
  EXPECT_LT(run.max_position_error, 0.03);
}

TEST(VisualInertialOdometry, WithoutFeaturesItIsDegradedThenLost) {
  Flight flight;
  const Truth& truth = flight.truth();
  const VioConfig config;
  VisualInertialOdometry vio(config, truth.state(0.0).p_world_body, 0.0);
  const double t_blind = 3.0;  // flying at ~1 m/s by then
  int k = fly_until(flight, vio, t_blind);
  const PoseEstimate seeing = vio.estimate(frame_time(k - 1));
  ASSERT_TRUE(seeing.healthy) << seeing.health;
  ASSERT_EQ(seeing.health, "ok");

  const double t0 = frame_time(k);  // the first frame without features
  int degraded = 0, lost = 0;
  for (; frame_time(k) < t0 + 1.0; ++k) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    VisualFrame blind = flight.frame(t);
    blind.features.clear();
    blind.tracked = 0;
    vio.add_frame(blind);
    const PoseEstimate e = vio.estimate(t);
    if (t - t0 < config.lost_after_s - 0.01) {
      EXPECT_TRUE(e.healthy) << "t - t0 = " << t - t0 << ": " << e.health;
      EXPECT_TRUE(starts_with(e.health, "degraded")) << e.health;
      ++degraded;
    } else if (t - t0 > config.lost_after_s + 0.01) {
      EXPECT_FALSE(e.healthy) << "t - t0 = " << t - t0 << ": " << e.health;
      EXPECT_TRUE(starts_with(e.health, "lost")) << e.health;
      ++lost;
    }
  }
  EXPECT_GE(degraded, 5);
  EXPECT_GE(lost, 5);
}

// Too few observations, now and then one frame with enough (2.5 m/s blur, or a textureless wall
// whose few false tracks the window still follows): the window is not believed once the starved
// frames' time, less the good frames' time, exceeds lost_after. Each good frame used to restart
// the count, so the estimate was never lost and followed the window into the wall.
TEST(VisualInertialOdometry, MostlyStarvedFramesStopTheCameraBeingBelieved) {
  Flight flight;
  const VioConfig config;
  VisualInertialOdometry vio(config, flight.truth().state(0.0).p_world_body, 0.0);
  int k = fly_until(flight, vio, 3.0);
  ASSERT_EQ(vio.estimate(frame_time(k - 1)).health, "ok");

  // Three starved frames in four from here, for 5 s: lost after about 1 s, then 4 s on
  // probation, which must not count against the window believed afterwards.
  const double t0 = frame_time(k);
  double first_lost_t = -1.0;
  std::string lost_health;
  for (int i = 0; frame_time(k) < t0 + 5.0; ++k, ++i) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    VisualFrame frame = flight.frame(t);
    if (i % 4 != 3) {
      frame.features.clear();
      frame.tracked = 0;
    }
    vio.add_frame(frame);
    const PoseEstimate e = vio.estimate(t);
    if (first_lost_t < 0.0 && !e.healthy) {
      first_lost_t = t;
      lost_health = e.health;
    }
  }
  ASSERT_GT(first_lost_t, 0.0) << "never lost";
  // The count grows by 3 - 1 frame intervals every 4: lost_after is reached after 2 lost_after.
  EXPECT_NEAR(first_lost_t - t0, 2.0 * config.lost_after_s, 2.5 / kFrameRateHz) << lost_health;
  EXPECT_TRUE(starts_with(lost_health, "lost: fewer than 12 landmark observations per frame"))
      << lost_health;

  // Seeing again: believed once a fresh window has been consistent for rejoin_after.
  const double t_seeing = frame_time(k);
  double first_ok_t = -1.0;
  for (; frame_time(k) < t_seeing + 3.0 && first_ok_t < 0.0; ++k) {
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
    if (vio.estimate(frame_time(k)).health == "ok") first_ok_t = frame_time(k);
  }
  ASSERT_GT(first_ok_t, 0.0) << "never believed again";
  EXPECT_GE(first_ok_t - t_seeing, config.rejoin_after_s - 1e-9);
  EXPECT_LT(position_error(vio.estimate(first_ok_t), flight.truth(), first_ok_t), 0.05);
  for (; frame_time(k) < first_ok_t + 1.0; ++k) {  // and stays believed while it sees
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
    EXPECT_EQ(vio.estimate(frame_time(k)).health, "ok") << "at t = " << frame_time(k);
  }
}

// Frames whose features stand still in the image (a textureless wall's noise and lighting, new
// tracks each time it starts) from frame k on for duration_s, each after the IMU up to it.
struct FrozenRun {
  double first_lost_t = -1.0;  // < 0: never lost
  std::string first_lost_health;
  double max_error_m = 0.0;
};
FrozenRun fly_frozen(Flight& flight, VisualInertialOdometry& vio, int& k, double duration_s) {
  FrozenRun run;
  VisualFrame stuck = flight.frame(frame_time(k));
  for (FeatureObservation& o : stuck.features) o.id += 1000000;  // not the wall's landmarks
  for (const double t0 = frame_time(k); frame_time(k) < t0 + duration_s; ++k) {
    const double t = frame_time(k);
    flight.feed_imu_until(vio, t);
    stuck.t_s = t;
    stuck.tracked = static_cast<int>(stuck.features.size());
    vio.add_frame(stuck);
    for (FeatureObservation& o : stuck.features) ++o.track_length;
    flight.frame(t);  // keeps the real tracks' ages for when they come back
    const PoseEstimate e = vio.estimate(t);
    run.max_error_m = std::max(run.max_error_m, position_error(e, flight.truth(), t));
    if (run.first_lost_t < 0.0 && !e.healthy) {
      run.first_lost_t = t;
      run.first_lost_health = e.health;
    }
  }
  return run;
}

// Features that stand still in the image say the vehicle stopped while the IMU feels it fly on at
// 1 m/s: the VIO stops believing the camera, is lost naming why, and dead-reckons on the IMU from
// its last believed state instead of following the features; once the real features come back, a
// fresh window believed for rejoin_after makes it ok again; and a second such section soon after
// is a second trip from the new believed state, not a rewind to the one before the first.
TEST(VisualInertialOdometry, FeaturesThatMoveWithTheCameraAreNotBelieved) {
  Flight flight;
  const Truth& truth = flight.truth();
  const VioConfig config;
  VisualInertialOdometry vio(config, truth.state(0.0).p_world_body, 0.0);
  const double t_plain = 3.0;  // flying at ~1 m/s by then
  int k = fly_until(flight, vio, t_plain);
  ASSERT_EQ(vio.estimate(frame_time(k - 1)).health, "ok");

  const FrozenRun first = fly_frozen(flight, vio, k, 1.0);
  ASSERT_GT(first.first_lost_t, 0.0) << "the frozen features were believed for 1 s";
  EXPECT_NE(first.first_lost_health.find("contradicts the IMU"), std::string::npos)
      << first.first_lost_health;
  EXPECT_LT(first.first_lost_t - t_plain, 0.35) << "lost within a few frames";
  // Following the frozen features for a second would leave the estimate ~1 m behind; the IMU
  // alone (exact here) keeps it where the last believed solve left it.
  EXPECT_LT(first.max_error_m, 0.05);

  double t_ok = -1.0, error_when_ok_m = 1e9;
  for (const double t1 = frame_time(k); frame_time(k) < t1 + config.rejoin_after_s + 0.5;) {
    const double t = frame_time(k++);
    flight.feed_imu_until(vio, t);
    vio.add_frame(flight.frame(t));
    const PoseEstimate e = vio.estimate(t);
    error_when_ok_m = position_error(e, truth, t);
    if (t - t1 < config.rejoin_after_s - 0.01) {
      EXPECT_FALSE(e.healthy) << "on probation";
    }
    if (t_ok < 0.0 && e.health == "ok") t_ok = t;
    if (t_ok > 0.0 && t - t_ok > 0.1) break;  // the next section comes soon after
  }
  ASSERT_GT(t_ok, 0.0) << "the real features are believed again";
  EXPECT_LT(error_when_ok_m, 0.05);

  const double t_second = frame_time(k);
  const FrozenRun second = fly_frozen(flight, vio, k, 0.5);
  ASSERT_GT(second.first_lost_t, 0.0) << "the second section was believed";
  EXPECT_LT(second.first_lost_t - t_second, 0.35);
  EXPECT_LT(second.max_error_m, 0.05) << "rewound to a state from before the first trip";
}

TEST(VisualInertialOdometry, AnImuThatStopsIsNotHealthy) {
  Flight flight;
  const Truth& truth = flight.truth();
  VisualInertialOdometry vio(VioConfig{}, truth.state(0.0).p_world_body, 0.0);
  for (int k = 1; frame_time(k) <= 2.5; ++k) {
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
  }
  const double t_imu = flight.last_imu_t();
  const PoseEstimate fresh = vio.estimate(t_imu + 0.01);
  EXPECT_TRUE(fresh.healthy) << fresh.health;
  const PoseEstimate stale = vio.estimate(t_imu + 0.2);
  EXPECT_FALSE(stale.healthy);
  EXPECT_TRUE(starts_with(stale.health, "lost")) << stale.health;
}

TEST(VisualInertialOdometry, AnImuSampleOutOfOrderIsRefused) {
  Flight flight;
  const Truth& truth = flight.truth();
  VisualInertialOdometry vio(VioConfig{}, truth.state(0.0).p_world_body, 0.0);
  flight.feed_imu_until(vio, 0.3);  // initialising
  EXPECT_THROW(vio.add_imu(truth.imu(0.2)), std::invalid_argument);
  EXPECT_THROW(vio.add_imu(truth.imu(flight.last_imu_t())), std::invalid_argument) << "a repeat";
  for (int k = 1; frame_time(k) <= 1.6; ++k) {
    flight.feed_imu_until(vio, frame_time(k));
    vio.add_frame(flight.frame(frame_time(k)));
  }
  ASSERT_TRUE(vio.initialised());
  EXPECT_THROW(vio.add_imu(truth.imu(flight.last_imu_t() - 0.01)), std::invalid_argument);
  const PoseEstimate e = vio.estimate(flight.last_imu_t());
  EXPECT_TRUE(e.healthy) << "a refused sample changes nothing: " << e.health;
  EXPECT_LT(position_error(e, truth, flight.last_imu_t()), 0.03);
}

}  // namespace
}  // namespace tunnelfly::estimation
