// Trajectory server: sampling against the trajectory's own clock, the yaw policy, hold, finished.
#include "vehicle/control/trajectory_server.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "common/math/min_jerk.h"

namespace tunnelfly::control {
namespace {

// Test edge: a constant-velocity line, exact and simple to reason about.
class Line : public Trajectory {
 public:
  Line(Vec3 p0, Vec3 v, double duration) : p0_(p0), v_(v), duration_(duration) {}
  double duration() const override { return duration_; }
  FlatState sample(double t) const override {
    FlatState s;
    const double tc = std::clamp(t, 0.0, duration_);
    s.p = p0_ + v_ * tc;
    s.v = (t >= 0.0 && t <= duration_) ? v_ : Vec3::Zero();
    return s;
  }

 private:
  Vec3 p0_, v_;
  double duration_;
};

TrajectoryServerConfig default_config() {
  ParamSet params;
  TrajectoryServerConfig config;
  declare_params(params, config);
  return config;
}

// Samples the server at 100 Hz from t0 to t1, returns the last reference.
ReferenceState run(TrajectoryServer& server, double t0, double t1) {
  ReferenceState ref;
  for (double t = t0; t <= t1 + 1e-9; t += 0.01) ref = server.reference(t);
  return ref;
}

TEST(TrajectoryServer, SamplesTrajectoryRelativeToItsStartTime) {
  TrajectoryServer server(default_config());
  MinJerkProblem problem;
  problem.waypoints = {Vec3(0, 0, 1), Vec3(1, 0.5, 1.2), Vec3(2, 0, 1)};
  problem.durations = {1.5, 1.5};
  problem.start.p = problem.waypoints.front();
  problem.end.p = problem.waypoints.back();
  auto trajectory = std::make_shared<PiecewiseQuintic>(solve_min_jerk(problem));
  server.set_trajectory(trajectory, 10.0);

  for (double t : {10.0, 10.7, 11.5, 12.9}) {
    const ReferenceState ref = server.reference(t);
    const FlatState expected = trajectory->sample(t - 10.0);
    EXPECT_NEAR((ref.p_world - expected.p).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR((ref.v_world - expected.v).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR((ref.a_world - expected.a).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR((ref.j_world - expected.j).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR((server.executing_state(t).p - expected.p).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(ref.t_s, t);
  }
}

TEST(TrajectoryServer, FinishedAtTheEndAndWhenHolding) {
  TrajectoryServer server(default_config());
  EXPECT_TRUE(server.finished(0.0));  // holding the origin
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(1, 0, 0), 2.0), 5.0);
  EXPECT_FALSE(server.finished(5.0));
  EXPECT_FALSE(server.finished(6.99));
  EXPECT_TRUE(server.finished(7.0));
  // After the end the reference holds the end point at rest.
  const ReferenceState after = server.reference(8.0);
  EXPECT_NEAR((after.p_world - Vec3(2, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(after.v_world.norm(), 0.0, 1e-12);
}

TEST(TrajectoryServer, HoldGivesHoverReference) {
  TrajectoryServer server(default_config());
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(1, 0, 0), 2.0), 0.0);
  server.hold(Vec3(1, 2, 3), 0.7);
  EXPECT_FALSE(server.has_trajectory());
  EXPECT_TRUE(server.finished(0.5));
  const ReferenceState ref = run(server, 0.0, 1.0);
  EXPECT_NEAR((ref.p_world - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ref.v_world.norm() + ref.a_world.norm() + ref.j_world.norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(ref.yaw_rad, 0.7);
  EXPECT_DOUBLE_EQ(ref.yaw_rate_rad_s, 0.0);
  EXPECT_NEAR((server.executing_state(0.5).p - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
}

TEST(TrajectoryServer, YawTurnsTowardsHorizontalVelocityRateLimited) {
  const TrajectoryServerConfig config = default_config();
  TrajectoryServer server(config);
  server.hold(Vec3::Zero(), 0.0);
  // Fly along +y: target heading pi/2.
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(0, 1, 0), 20.0), 0.0);
  double previous_yaw = 0.0;
  double max_rate = 0.0;
  for (double t = 0.01; t <= 10.0; t += 0.01) {
    const ReferenceState ref = server.reference(t);
    max_rate = std::max(max_rate, std::abs(ref.yaw_rad - previous_yaw) / 0.01);
    EXPECT_NEAR(ref.yaw_rate_rad_s, (ref.yaw_rad - previous_yaw) / 0.01, 1e-6);
    previous_yaw = ref.yaw_rad;
  }
  EXPECT_LE(max_rate, config.yaw_rate_max_rad_s + 1e-9);
  EXPECT_GT(max_rate, 0.5 * config.yaw_rate_max_rad_s);  // the limit was what bounded it
  EXPECT_NEAR(server.yaw_rad(), std::numbers::pi / 2, 1e-3);
}

TEST(TrajectoryServer, YawTakesTheShortWayRoundThroughPi) {
  TrajectoryServer server(default_config());
  server.hold(Vec3::Zero(), 3.0);
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(-1, -0.2, 0), 20.0), 0.0);
  const double target = std::atan2(-0.2, -1.0);  // about -2.94 rad: 0.34 rad away through pi
  const ReferenceState first = run(server, 0.0, 0.05);
  EXPECT_GT(first.yaw_rate_rad_s, 0.0);  // increases through pi, not down through zero
  const ReferenceState last = run(server, 0.06, 5.0);
  EXPECT_NEAR(wrap_angle(last.yaw_rad - target), 0.0, 1e-3);
}

TEST(TrajectoryServer, SlowFlightHoldsTheLastYaw) {
  const TrajectoryServerConfig config = default_config();
  TrajectoryServer server(config);
  server.hold(Vec3::Zero(), -1.2);
  // Climb with a small sideways drift below the threshold: heading undefined, yaw must not move.
  const Vec3 v(0.5 * config.yaw_follow_speed_m_s, 0.0, 1.0);
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), v, 5.0), 0.0);
  const ReferenceState ref = run(server, 0.0, 4.0);
  EXPECT_DOUBLE_EQ(ref.yaw_rad, -1.2);
  EXPECT_DOUBLE_EQ(ref.yaw_rate_rad_s, 0.0);
}

// A slow cruise still turns the camera with the path: at 0.2 m/s the fixed 0.3 m/s threshold
// alone held the yaw through whole bends.
TEST(TrajectoryServer, SlowCruiseStillFollowsTheHeading) {
  const TrajectoryServerConfig config = default_config();
  const Vec3 v(0.0, 0.2, 0.0);  // 0.2 m/s along +y, below yaw_follow_speed
  ASSERT_LT(v.norm(), config.yaw_follow_speed_m_s);
  TrajectoryServer fixed(config);
  fixed.hold(Vec3::Zero(), 0.0);
  fixed.set_trajectory(std::make_shared<Line>(Vec3::Zero(), v, 20.0), 0.0);
  EXPECT_DOUBLE_EQ(run(fixed, 0.0, 5.0).yaw_rad, 0.0);  // no cruise speed given: held
  TrajectoryServer slow(config);
  slow.hold(Vec3::Zero(), 0.0);
  slow.set_cruise_speed(0.2);
  slow.set_trajectory(std::make_shared<Line>(Vec3::Zero(), v, 20.0), 0.0);
  EXPECT_NEAR(run(slow, 0.0, 5.0).yaw_rad, std::numbers::pi / 2, 1e-3);
  // Half the cruise speed is still a drift, not a heading.
  TrajectoryServer drift(config);
  drift.hold(Vec3::Zero(), 0.0);
  drift.set_cruise_speed(0.2);
  drift.set_trajectory(std::make_shared<Line>(Vec3::Zero(), 0.4 * v, 20.0), 0.0);
  EXPECT_DOUBLE_EQ(run(drift, 0.0, 5.0).yaw_rad, 0.0);
}

TEST(TrajectoryServer, YawSmoothAtSmallHeadingChange) {
  // A small heading change is inside the rate limit: the first-order filter shapes it.
  TrajectoryServerConfig config = default_config();
  TrajectoryServer server(config);
  server.hold(Vec3::Zero(), 0.0);
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(1, 0.1, 0), 20.0), 0.0);
  const double target = std::atan2(0.1, 1.0);
  server.reference(0.0);
  const ReferenceState after_tau = run(server, 0.01, config.yaw_time_constant_s);
  EXPECT_NEAR(after_tau.yaw_rad, target * (1.0 - std::exp(-1.0)), 1e-6);
}

// Test edge: a horizontal circle of radius r flown at speed v (counter-clockwise).
class Arc : public Trajectory {
 public:
  Arc(double r, double v, double duration) : r_(r), v_(v), duration_(duration) {}
  double duration() const override { return duration_; }
  FlatState sample(double t) const override {
    const double a = v_ / r_ * std::clamp(t, 0.0, duration_);
    FlatState s;
    s.p = Vec3(r_ * std::sin(a), r_ * (1.0 - std::cos(a)), 1.0);
    s.v = v_ * Vec3(std::cos(a), std::sin(a), 0.0);
    return s;
  }

 private:
  double r_, v_, duration_;
};

// Heading of the arc's velocity at t minus the reference yaw, after the filter has settled.
double yaw_lag_in_a_bend(double preview_s) {
  TrajectoryServerConfig config = default_config();
  config.yaw_preview_s = preview_s;
  TrajectoryServer server(config);
  const Arc arc(1.6, 1.0, 20.0);  // a bend of the generated worlds at 1 m/s: 0.625 rad/s
  server.set_trajectory(std::make_shared<Arc>(arc), 0.0);
  const ReferenceState ref = run(server, 0.0, 4.0);
  const Vec3 v = arc.sample(4.0).v;
  return wrap_angle(std::atan2(v.y(), v.x()) - ref.yaw_rad);
}

TEST(TrajectoryServer, PreviewKeepsTheCameraOnTheWayAheadInABend) {
  // The first-order filter alone trails a turning heading by omega * tau (0.25 rad here): the
  // camera watches the outer wall. Reading the heading tau ahead cancels that lag.
  const double tau = default_config().yaw_time_constant_s;
  EXPECT_NEAR(yaw_lag_in_a_bend(0.0), 0.625 * tau, 0.02);
  EXPECT_NEAR(yaw_lag_in_a_bend(tau), 0.0, 0.02);
  EXPECT_LT(yaw_lag_in_a_bend(2.0 * tau), -0.2);  // a longer preview looks into the bend
}

TEST(TrajectoryServer, PreviewPastTheEndOfAStopFollowsTheVelocityNow) {
  // The last 0.2 s of a line that ends (its velocity 0 past the end): no heading there to read.
  TrajectoryServer server(default_config());
  server.hold(Vec3::Zero(), 0.0);
  server.set_trajectory(std::make_shared<Line>(Vec3::Zero(), Vec3(0, 1, 0), 3.0), 0.0);
  const ReferenceState ref = run(server, 0.0, 2.9);
  EXPECT_NEAR(ref.yaw_rad, std::numbers::pi / 2, 0.05);
}

TEST(TrajectoryServer, BadInputThrows) {
  TrajectoryServerConfig config = default_config();
  TrajectoryServer server(config);
  EXPECT_THROW(server.set_trajectory(nullptr, 0.0), std::invalid_argument);
  config.yaw_time_constant_s = 0.0;
  EXPECT_THROW(TrajectoryServer bad(config), std::invalid_argument);
  config = default_config();
  config.yaw_preview_s = -0.1;
  EXPECT_THROW(TrajectoryServer bad(config), std::invalid_argument);
}

TEST(WrapAngle, MapsIntoMinusPiPi) {
  EXPECT_NEAR(wrap_angle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5 - 2.0 * std::numbers::pi), -0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace tunnelfly::control
