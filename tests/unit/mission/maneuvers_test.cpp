// The mission's own trajectories and its parameters: the approach mini-jerk's end state, the
// splice and run-on compositions, braking along a path, and the mission.* parameter table.
#include "vehicle/mission/maneuvers.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/params/param_set.h"
#include "vehicle/mission/mission_config.h"

namespace tunnelfly::mission {
namespace {

TEST(Approach, EndsAtTheEntranceMovingAtVdesAlongAnObliqueNormal) {
  ApproachRequest r;
  r.start.p = Vec3(-2.0, 1.5, 0.3);
  r.entrance_center_world = Vec3(1.0, 0.5, 1.2);
  r.entrance_normal_world = Vec3(1.0, -0.3, 0.1).normalized();
  r.v_des_mps = 1.3;
  const PiecewiseQuintic traj = approach_trajectory(r);
  const FlatState start = traj.sample(0.0);
  EXPECT_LT((start.p - r.start.p).norm(), 1e-9);
  EXPECT_LT(start.v.norm(), 1e-9);
  const FlatState end = traj.sample(traj.duration());
  EXPECT_LT((end.p - r.entrance_center_world).norm(), 1e-9);
  EXPECT_LT((end.v - 1.3 * r.entrance_normal_world).norm(), 1e-9);
  EXPECT_LT(end.a.norm(), 1e-9);
  // The last standoff metre is flown on the entrance axis.
  double worst = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.01) {
    const Vec3 rel = traj.sample(t).p - r.entrance_center_world;
    const double along = rel.dot(r.entrance_normal_world);
    if (along > -0.5) worst = std::max(worst, (rel - along * r.entrance_normal_world).norm());
  }
  EXPECT_LT(worst, 0.03);
}

TEST(Approach, BadNormalOrSpeedThrowsNamingTheField) {
  ApproachRequest r;
  r.entrance_normal_world = Vec3(2, 0, 0);
  try {
    approach_trajectory(r);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entrance_normal_world"), std::string::npos);
  }
  r.entrance_normal_world = Vec3::UnitX();
  r.v_des_mps = 0.0;
  EXPECT_THROW(approach_trajectory(r), std::invalid_argument);
}

std::shared_ptr<const Trajectory> line_at(const Vec3& p0, const Vec3& v, double duration) {
  MinJerkProblem pr;
  pr.waypoints = {p0, p0 + v * duration};
  pr.durations = {duration};
  pr.start = {p0, v, Vec3::Zero()};
  pr.end = {p0 + v * duration, v, Vec3::Zero()};
  return std::make_shared<const PiecewiseQuintic>(solve_min_jerk(pr));
}

TEST(Splice, PlaysTheHeadWindowThenTheTailAndNeverChains) {
  auto a = line_at(Vec3::Zero(), Vec3(1, 0, 0), 2.0);
  auto b = line_at(Vec3(0.6, 0, 0), Vec3(1, 0, 0), 2.0);
  auto s1 = SplicedTrajectory::make(a, 0.5, 0.1, b);  // b starts at a's 0.6 s
  EXPECT_NEAR(s1->duration(), 2.1, 1e-12);
  EXPECT_LT((s1->sample(0.05).p - a->sample(0.55).p).norm(), 1e-12);
  EXPECT_LT((s1->sample(0.1).p - b->sample(0.0).p).norm(), 1e-12);
  EXPECT_LT((s1->sample(0.6).p - b->sample(0.5).p).norm(), 1e-12);
  // Splicing at 0.1 s on the splice itself unwraps it: the head is `b` directly.
  auto c = line_at(Vec3(0.8, 0, 0), Vec3(1, 0, 0), 2.0);
  auto s2 = SplicedTrajectory::make(s1, 0.1, 0.1, c);
  EXPECT_LT((s2->sample(0.05).p - b->sample(0.05).p).norm(), 1e-12);
  s1.reset();
  EXPECT_EQ(a.use_count(), 1) << "the first splice still holds the first trajectory";
  EXPECT_THROW(SplicedTrajectory::make(nullptr, 0.0, 0.1, c), std::invalid_argument);
}

TEST(RunOn, ContinuesAtTheEndVelocityThenRests) {
  auto a = line_at(Vec3::Zero(), Vec3(0, 2, 0), 1.0);
  const RunOnTrajectory r(a, 0.5);
  EXPECT_NEAR(r.duration(), 1.5, 1e-12);
  const FlatState mid = r.sample(1.25);
  EXPECT_LT((mid.p - Vec3(0, 2.5, 0)).norm(), 1e-9);
  EXPECT_LT((mid.v - Vec3(0, 2, 0)).norm(), 1e-9);
  const FlatState after = r.sample(2.0);
  EXPECT_LT((after.p - Vec3(0, 3.0, 0)).norm(), 1e-9);
  EXPECT_LT(after.v.norm(), 1e-12);
}

TEST(StopAlongPath, FollowsTheBendingPathToRestAtTheBrakingDistance) {
  // A path that turns left 1 m ahead; the vehicle at 2 m/s brakes at 1.5 m/s^2 (1.33 m).
  const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)};
  const KinematicState start{Vec3(0.2, 0, 0), Vec3(2, 0, 0), Vec3::Zero()};
  const auto stop = stop_along_path(start, path, 0.0, 1.5);
  ASSERT_NE(stop, nullptr);
  const FlatState end = stop->sample(stop->duration());
  EXPECT_LT(end.v.norm(), 1e-9);
  EXPECT_LT(end.a.norm(), 1e-9);
  EXPECT_NEAR(end.p.x(), 1.0, 1e-9);  // 0.8 m to the corner, then 0.533 m along +y
  EXPECT_NEAR(end.p.y(), 4.0 / 3.0 - 0.8, 1e-9);
  EXPECT_LT((stop->sample(0.0).v - start.v).norm(), 1e-9);
  // At rest there is nothing to brake.
  EXPECT_EQ(stop_along_path({Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, path, 0.0, 1.5), nullptr);
}

TEST(PathAhead, ExtendsStraightPastTheEndOfThePath) {
  const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const auto pts = path_ahead(path, Vec3(0.5, 0.1, 0), 2.0, 0.5, Vec3::UnitY());
  ASSERT_EQ(pts.size(), 5u);
  EXPECT_LT((pts[0] - Vec3(0.5, 0.1, 0)).norm(), 1e-12);
  EXPECT_LT((pts[1] - Vec3(1.0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((pts[4] - Vec3(2.5, 0, 0)).norm(), 1e-12);
}

TEST(MissionParams, DeclaredOnceWithDefaultsUnitsAndReasons) {
  ParamSet params;
  MissionConfig config;  // its member initialisers are the defaults
  declare_params(params, config);
  EXPECT_DOUBLE_EQ(params.get("mission.replan_period"), 0.1);
  EXPECT_THROW(params.get("mission.speed.default"), std::invalid_argument);  // that is --speed
  EXPECT_DOUBLE_EQ(params.get("mission.speed.min"), 0.1);
  EXPECT_DOUBLE_EQ(params.get("mission.speed.max"), 2.5);
  EXPECT_DOUBLE_EQ(params.get("mission.recovery.timeout"), 20.0);
  for (const ParamSpec& spec : params.specs()) {
    EXPECT_EQ(spec.key.rfind("mission.", 0), 0u) << spec.key;
    EXPECT_FALSE(spec.unit.empty()) << spec.key;
    EXPECT_GT(spec.description.size(), 30u) << spec.key;
  }
  params.set("mission.recovery.timeout", 3.0);
  EXPECT_DOUBLE_EQ(config.recovery_timeout_s, 3.0);
  EXPECT_THROW(params.set("mission.speed.max", 4.0), std::invalid_argument);
  validate(config);
}

TEST(MissionParams, ValidateNamesTheBadFieldAndTheLimit) {
  MissionConfig config;
  config.speed_default_mps = 2.4;
  config.speed_max_mps = 2.0;
  try {
    validate(config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("initial speed (the vehicle's --speed) 2.4 m/s"), std::string::npos)
        << what;
    EXPECT_NE(what.find("2"), std::string::npos) << what;
  }
  config = MissionConfig{};
  config.deceleration_mps2 = 0.0;
  try {
    validate(config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.deceleration = 0 outside [0.2, 8]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tunnelfly::mission
