// Closed loop in open air (world = nullptr, no surfaces, no disturbances): trajectory server ->
// SE(3) controller -> simulated flight controller -> QuadrotorSim, with the true state standing in
// for the estimate (the test's edge). Physics 1 kHz, high-level control 200 Hz, inner loops 500 Hz.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "common/math/min_jerk.h"
#include "vehicle/control/se3_controller.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/sim/flight_controller/sim_flight_controller.h"
#include "vehicle/sim/physics/quadrotor_sim.h"

namespace tunnelfly {
namespace {

constexpr double kPhysicsDt = 0.001;
constexpr int kPhysicsStepsPerControl = 5;  // 200 Hz

// A constant-velocity line (test edge: exact and easy to reason about).
class Line : public Trajectory {
 public:
  Line(Vec3 p0, Vec3 v, double duration) : p0_(p0), v_(v), duration_(duration) {}
  double duration() const override { return duration_; }
  FlatState sample(double t) const override {
    FlatState s;
    s.p = p0_ + v_ * std::clamp(t, 0.0, duration_);
    s.v = (t >= 0.0 && t <= duration_) ? v_ : Vec3::Zero();
    return s;
  }

 private:
  Vec3 p0_, v_;
  double duration_;
};

// Every part with its declared defaults: the configuration the app flies.
struct ClosedLoop {
  ParamSet params;
  sim::QuadrotorParams quad;
  sim::AeroParams aero;
  control::Se3ControllerConfig se3_config;
  control::TrajectoryServerConfig server_config;
  sim::SimFlightControllerConfig fc_config;
  std::unique_ptr<sim::QuadrotorSim> sim;
  std::unique_ptr<control::Se3Controller> se3;
  std::unique_ptr<control::TrajectoryServer> server;
  std::unique_ptr<sim::SimFlightController> fc;
  double t_s = 0.0;
  ReferenceState last_ref;

  // true_mass_factor scales the simulated vehicle's mass only (the controller keeps its nominal);
  // use_drag_feed_forward = false zeroes the controller's drag model (the physics keeps its drag).
  explicit ClosedLoop(const RigidBodyState& initial, double true_mass_factor = 1.0,
                      bool use_drag_feed_forward = true) {
    sim::declare_params(params, quad);
    sim::declare_params(params, aero);
    control::declare_params(params, se3_config);
    control::declare_params(params, server_config);
    sim::declare_params(params, fc_config);
    if (!use_drag_feed_forward) se3_config.drag_x = se3_config.drag_y = se3_config.drag_z = 0.0;
    sim::QuadrotorParams true_quad = quad;
    true_quad.mass_kg *= true_mass_factor;
    sim = std::make_unique<sim::QuadrotorSim>(true_quad, aero, nullptr, 42);
    sim->reset(initial);
    se3 = std::make_unique<control::Se3Controller>(se3_config);
    server = std::make_unique<control::TrajectoryServer>(server_config);
    fc = std::make_unique<sim::SimFlightController>(fc_config, quad);
    t_s = initial.t_s;
    const Vec3 x_b = initial.q_world_body * Vec3::UnitX();
    server->hold(initial.p_world_body, std::atan2(x_b.y(), x_b.x()));
  }

  // Runs for duration_s; after every control tick calls on_tick(reference, true state).
  template <typename F>
  void run(double duration_s, F&& on_tick) {
    const int ticks =
        static_cast<int>(std::lround(duration_s / (kPhysicsDt * kPhysicsStepsPerControl)));
    for (int k = 0; k < ticks; ++k) {
      last_ref = server->reference(t_s);
      fc->send(se3->compute(sim->state(), last_ref, kPhysicsDt * kPhysicsStepsPerControl));
      for (int i = 0; i < kPhysicsStepsPerControl; ++i) {
        sim->step(kPhysicsDt, fc->update(sim->state(), kPhysicsDt));
        t_s += kPhysicsDt;
      }
      on_tick(last_ref, sim->state());
    }
  }
  void run(double duration_s) {
    run(duration_s, [](const ReferenceState&, const RigidBodyState&) {});
  }
};

RigidBodyState hover_at(const Vec3& p) {
  RigidBodyState s;
  s.p_world_body = p;
  return s;
}

// Pitch of the body (nose down positive) about its own heading [rad].
double pitch_of(const Quat& q_world_body) {
  const Vec3 x_b = q_world_body * Vec3::UnitX();
  return -std::asin(std::clamp(x_b.z(), -1.0, 1.0));
}

TEST(ClosedLoop, HoverInOpenAirStaysWithinOneCentimetre) {
  // GIVEN hover at 1 m, motors at hover speed; WHEN holding for 5 s; THEN |error| < 1 cm
  // throughout.
  const Vec3 p0(0.0, 0.0, 1.0);
  ClosedLoop loop(hover_at(p0));
  double max_error = 0.0;
  loop.run(5.0, [&](const ReferenceState&, const RigidBodyState& s) {
    max_error = std::max(max_error, (s.p_world_body - p0).norm());
  });
  std::printf("hover: max position error over 5 s = %.5f m\n", max_error);
  EXPECT_LT(max_error, 0.01);
  EXPECT_FALSE(loop.sim->crashed());
}

TEST(ClosedLoop, IntegralRemovesAltitudeOffsetOfAMassError) {
  // GIVEN a vehicle 5% heavier than the controller's nominal mass; THEN the vertical integral
  // brings the altitude back to the reference, which a P-D loop alone would miss by g*dm/(m*kp).
  const Vec3 p0(0.0, 0.0, 1.0);
  ClosedLoop loop(hover_at(p0), /*true_mass_factor=*/1.05);
  double worst_early = 0.0;
  loop.run(2.0, [&](const ReferenceState&, const RigidBodyState& s) {
    worst_early = std::max(worst_early, p0.z() - s.p_world_body.z());
  });
  loop.run(18.0);
  const double pd_offset = 0.05 * kGravity / loop.se3_config.kp_z;
  const double final_error = std::abs(loop.sim->state().p_world_body.z() - p0.z());
  std::printf(
      "mass +5%%: largest sag %.4f m (P-D steady offset would be %.4f m), after 20 s %.5f m\n",
      worst_early, pd_offset, final_error);
  EXPECT_GT(worst_early, 0.5 * pd_offset);  // the mismatch is real and visible
  EXPECT_LT(final_error, 0.1 * pd_offset);
}

// Step response along one axis: overshoot fraction and final error.
void expect_step_converges(const Vec3& step, const char* name) {
  const Vec3 p0(0.0, 0.0, 1.0);
  ClosedLoop loop(hover_at(p0));
  loop.server->hold(p0 + step, 0.0);
  const Vec3 dir = step.normalized();
  double max_progress = 0.0, max_off_axis = 0.0;
  double t_settle = -1.0, t = 0.0;
  loop.run(6.0, [&](const ReferenceState&, const RigidBodyState& s) {
    t += kPhysicsDt * kPhysicsStepsPerControl;
    const Vec3 d = s.p_world_body - p0;
    const double progress = d.dot(dir);
    max_progress = std::max(max_progress, progress);
    max_off_axis = std::max(max_off_axis, (d - progress * dir).norm());
    const bool inside = std::abs(progress - step.norm()) < 0.05 * step.norm();
    if (inside && t_settle < 0.0) t_settle = t;
    if (!inside) t_settle = -1.0;
  });
  const double overshoot = (max_progress - step.norm()) / step.norm();
  const double final_error = (loop.sim->state().p_world_body - (p0 + step)).norm();
  std::printf(
      "step %s: overshoot %.1f%%, 5%% settling %.2f s, final error %.4f m, off-axis %.4f m\n", name,
      100.0 * overshoot, t_settle, final_error, max_off_axis);
  EXPECT_LT(overshoot, 0.20);
  EXPECT_GT(t_settle, 0.0);
  EXPECT_LT(final_error, 0.01);
}

TEST(ClosedLoop, OneMetreStepsConvergeWithoutLargeOvershoot) {
  expect_step_converges(Vec3(1.0, 0.0, 0.0), "x");
  expect_step_converges(Vec3(0.0, 1.0, 0.0), "y");
  expect_step_converges(Vec3(0.0, 0.0, 1.0), "z");
}

TEST(ClosedLoop, TracksOneMetrePerSecondStraightLine) {
  // GIVEN a min-jerk trajectory from hover (yaw 0) to 1 m/s along a diagonal, a 1 m/s cruise and a
  // stop; the yaw turns to the heading on the way. THEN lateral (horizontal, across the path) and
  // vertical RMS errors stay within a few centimetres.
  const Vec3 p0(0.0, 0.0, 1.0);
  const Vec3 dir = Vec3(2.0, 1.0, 0.0).normalized();
  const Vec3 across = Vec3::UnitZ().cross(dir);
  MinJerkProblem problem;
  problem.waypoints = {p0, p0 + 1.0 * dir, p0 + 5.0 * dir, p0 + 6.0 * dir};
  problem.durations = {2.0, 4.0, 2.0};
  problem.start.p = problem.waypoints.front();
  problem.end.p = problem.waypoints.back();
  auto trajectory = std::make_shared<PiecewiseQuintic>(solve_min_jerk(problem));

  ClosedLoop loop(hover_at(p0));
  loop.server->set_trajectory(trajectory, 0.0);
  double sum_lat2 = 0.0, sum_vert2 = 0.0, sum_long2 = 0.0, max_speed = 0.0;
  int n = 0;
  loop.run(trajectory->duration() + 1.0, [&](const ReferenceState& ref, const RigidBodyState& s) {
    const FlatState want = trajectory->sample(s.t_s);  // compare at the state's time
    const Vec3 e = s.p_world_body - want.p;
    sum_long2 += std::pow(e.dot(dir), 2);
    sum_lat2 += std::pow(e.dot(across), 2);
    sum_vert2 += e.z() * e.z();
    max_speed = std::max(max_speed, want.v.norm());
    ++n;
  });
  const double rms_lat = std::sqrt(sum_lat2 / n), rms_vert = std::sqrt(sum_vert2 / n),
               rms_long = std::sqrt(sum_long2 / n);
  const double final_yaw = loop.server->yaw_rad();
  std::printf(
      "line (peak ref speed %.2f m/s): RMS longitudinal %.4f, lateral %.4f, vertical %.4f m; "
      "yaw %.3f rad (heading %.3f)\n",
      max_speed, rms_long, rms_lat, rms_vert, final_yaw, std::atan2(dir.y(), dir.x()));
  EXPECT_GT(max_speed, 0.9);
  EXPECT_LT(rms_lat, 0.03);
  EXPECT_LT(rms_vert, 0.03);
  EXPECT_LT(rms_long, 0.05);
  EXPECT_NEAR(final_yaw, std::atan2(dir.y(), dir.x()), 0.02);
  const Vec3 x_b = loop.sim->state().q_world_body * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), final_yaw, 0.02);  // the vehicle turned too
  EXPECT_LT((loop.sim->state().p_world_body - problem.waypoints.back()).norm(), 0.02);
}

// Steady pitch in level flight at constant speed v along +x, and the tracking error there.
struct Cruise {
  double pitch_rad;
  double mean_along_track_m;  // state minus reference along the flight direction
  double rms_lateral_m;
  double rms_vertical_m;
};

Cruise cruise_at(double v, bool use_drag_feed_forward = true) {
  RigidBodyState s0 = hover_at(Vec3(0.0, 0.0, 1.0));
  s0.v_world = Vec3(v, 0.0, 0.0);
  ClosedLoop loop(s0, 1.0, use_drag_feed_forward);
  loop.server->set_trajectory(std::make_shared<Line>(s0.p_world_body, s0.v_world, 20.0), 0.0);
  loop.run(3.0);  // settle the start transient (the body starts level)
  double pitch_sum = 0.0, along_sum = 0.0, lat2 = 0.0, vert2 = 0.0;
  int n = 0;
  loop.run(4.0, [&](const ReferenceState& ref, const RigidBodyState& s) {
    pitch_sum += pitch_of(s.q_world_body);
    const Vec3 e = s.p_world_body - loop.server->executing_state(s.t_s).p;
    along_sum += e.x();
    lat2 += e.y() * e.y();
    vert2 += e.z() * e.z();
    ++n;
  });
  return {pitch_sum / n, along_sum / n, std::sqrt(lat2 / n), std::sqrt(vert2 / n)};
}

TEST(ClosedLoop, SteadyPitchIsLinearInSpeedWithTheDragSlope) {
  // The acceptance test: linear rotor drag calibrated so that level flight at constant
  // speed in open air pitches at 0.041 rad per m/s (paper, Fig. pitch).
  const std::vector<double> speeds = {0.5, 1.0, 1.5, 2.0};
  std::vector<double> pitches;
  for (double v : speeds) {
    const Cruise c = cruise_at(v);
    std::printf(
        "cruise %.1f m/s: pitch %.5f rad (%.5f rad per m/s), RMS lateral %.5f, vertical %.5f m\n",
        v, c.pitch_rad, c.pitch_rad / v, c.rms_lateral_m, c.rms_vertical_m);
    pitches.push_back(c.pitch_rad);
    EXPECT_LT(c.rms_lateral_m, 0.03);
    EXPECT_LT(c.rms_vertical_m, 0.03);
  }
  // Least-squares line pitch = slope * v + intercept.
  double sv = 0, sp = 0, svv = 0, svp = 0;
  const double n = static_cast<double>(speeds.size());
  for (size_t i = 0; i < speeds.size(); ++i) {
    sv += speeds[i];
    sp += pitches[i];
    svv += speeds[i] * speeds[i];
    svp += speeds[i] * pitches[i];
  }
  const double slope = (n * svp - sv * sp) / (n * svv - sv * sv);
  const double intercept = (sp - slope * sv) / n;
  std::printf("fitted pitch slope %.5f rad per m/s (target 0.041), intercept %.5f rad\n", slope,
              intercept);
  EXPECT_NEAR(slope, 0.041, 0.1 * 0.041);
  EXPECT_NEAR(intercept, 0.0, 0.005);
}

TEST(ClosedLoop, DragFeedForwardRemovesTheAlongTrackLag) {
  // Without the drag model the pitch that balances drag has to come from a position error of
  // about d*v/kp behind the reference; with it the vehicle flies on the reference.
  const double v = 1.5;
  const Cruise with_ff = cruise_at(v, true);
  const Cruise without_ff = cruise_at(v, false);
  ParamSet params;
  control::Se3ControllerConfig nominal;
  control::declare_params(params, nominal);
  const double predicted_lag = nominal.drag_x * v / nominal.kp_xy;
  std::printf(
      "cruise %.1f m/s along-track error: with drag ff %.5f m, without %.5f m (d*v/kp = %.4f)\n", v,
      with_ff.mean_along_track_m, without_ff.mean_along_track_m, predicted_lag);
  EXPECT_LT(std::abs(with_ff.mean_along_track_m), 0.005);
  EXPECT_NEAR(without_ff.mean_along_track_m, -predicted_lag, 0.2 * predicted_lag);
  // Same physics, same steady pitch: the drag decides the pitch, the controller only where it comes
  // from.
  EXPECT_NEAR(with_ff.pitch_rad, without_ff.pitch_rad, 0.002);
}

TEST(ClosedLoop, LargeStepWithYawTurnRespectsTiltLimitAndConverges) {
  // A 4 m sideways step with a 90 degree yaw change saturates the tilt limit: the vehicle must stay
  // within it (plus the inner loop's transient), keep its altitude and arrive.
  const Vec3 p0(0.0, 0.0, 1.5);
  ClosedLoop loop(hover_at(p0));
  const Vec3 goal = p0 + Vec3(0.0, 4.0, 0.0);
  loop.server->hold(goal, 1.5707963);
  double max_tilt = 0.0, max_alt_error = 0.0;
  bool limited = false;
  loop.run(10.0, [&](const ReferenceState&, const RigidBodyState& s) {
    const Vec3 z_b = s.q_world_body * Vec3::UnitZ();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(z_b.z(), -1.0, 1.0)));
    max_alt_error = std::max(max_alt_error, std::abs(s.p_world_body.z() - p0.z()));
    limited = limited || loop.se3->diagnostics().tilt_limited;
  });
  const Vec3 x_b = loop.sim->state().q_world_body * Vec3::UnitX();
  std::printf(
      "4 m step + 90 deg yaw: max tilt %.3f rad (limit %.3f), max altitude error %.4f m, "
      "final error %.4f m\n",
      max_tilt, loop.se3_config.max_tilt_rad, max_alt_error,
      (loop.sim->state().p_world_body - goal).norm());
  EXPECT_TRUE(limited);
  EXPECT_LT(max_tilt, loop.se3_config.max_tilt_rad + 0.02);
  EXPECT_LT(max_alt_error, 0.05);
  EXPECT_LT((loop.sim->state().p_world_body - goal).norm(), 0.01);
  EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), 1.5707963, 0.01);
  EXPECT_FALSE(loop.sim->crashed());
}

}  // namespace
}  // namespace tunnelfly
