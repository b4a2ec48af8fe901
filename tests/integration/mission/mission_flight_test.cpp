// GIVEN a tunnel world WHEN the vehicle flies the whole mission on its own (entrance from markers,
// auto-confirm, centre line from its own map, 10 Hz replanning) THEN it traverses without touching a
// wall and ends hovering after the exit. The full 5-seed matrix is in docs (tunnelfly-vehicle runs);
// CI flies two seeds per world to stay within its time budget.
#include <gtest/gtest.h>

#include <string>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

MissionResult fly(const std::string& world_name_or_path, double speed, uint64_t seed) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  const sim::World world(sim::resolve_world(world_name_or_path));
  MissionOptions options;
  options.flight.speed_mps = speed;
  options.flight.seed = seed;
  options.auto_confirm = true;
  return fly_mission(world, config, options);
}

void expect_clean_traverse(const MissionResult& r, const std::string& what) {
  EXPECT_EQ(r.flight.outcome, "success") << what << " abort: " << r.abort_reason;
  EXPECT_EQ(r.state_reached, "HOVER") << what;
  EXPECT_EQ(r.flight.wall_contacts, 0) << what;
  EXPECT_GT(r.replans, 10) << what << ": the tunnel must be flown on replanned trajectories";
  EXPECT_GE(r.entrance_error_m, 0.0) << what;
  EXPECT_LE(r.entrance_error_m, 0.02) << what;
  EXPECT_LE(r.entrance_normal_error_deg, 2.0) << what;
  EXPECT_GT(r.tunnel_time_s, 0.0) << what;
}

struct Case {
  const char* world;
  uint64_t seed;
};

class CatalogueMission : public ::testing::TestWithParam<Case> {};

TEST_P(CatalogueMission, TraversesAtOneMetrePerSecond) {
  const MissionResult r = fly(GetParam().world, 1.0, GetParam().seed);
  expect_clean_traverse(r, std::string(GetParam().world) + " seed " +
                               std::to_string(GetParam().seed));
}

INSTANTIATE_TEST_SUITE_P(Tunnels, CatalogueMission,
                         ::testing::Values(Case{"straight", 1}, Case{"straight", 2},
                                           Case{"curved_1", 1}, Case{"curved_1", 2},
                                           Case{"curved_2", 1}, Case{"curved_2", 2},
                                           Case{"curved_3", 1}, Case{"curved_3", 2},
                                           Case{"vent_1", 1}, Case{"vent_1", 2},
                                           Case{"vent_2", 1}, Case{"vent_2", 2}));

TEST(Mission, StraightTunnelAtOtherSpeeds) {
  for (double speed : {0.5, 1.5, 2.0}) {
    expect_clean_traverse(fly("straight", speed, 1), "straight at " + std::to_string(speed));
  }
}

// Any world file that follows the schema flies the same way: shapes the catalogue does not have.
TEST(Mission, UserMadeWorldFiles) {
  const std::string dir = std::string(TUNNELFLY_MISSION_WORLDS);
  for (const char* name : {"s_bend_pipe.yaml", "ramp.yaml", "wide_duct.yaml"}) {
    expect_clean_traverse(fly(dir + "/" + name, 1.0, 1), name);
  }
}

TEST(Mission, SameSeedSameFlight) {
  const MissionResult a = fly("curved_2", 1.0, 3);
  const MissionResult b = fly("curved_2", 1.0, 3);
  EXPECT_EQ(a.flight.duration_s, b.flight.duration_s);
  EXPECT_EQ(a.flight.rmse.lateral, b.flight.rmse.lateral);
  EXPECT_EQ(a.replans, b.replans);
  EXPECT_EQ(a.entrance_error_m, b.entrance_error_m);
}

}  // namespace
}  // namespace tunnelfly::app
