// GIVEN a tunnel world WHEN the vehicle flies the whole mission on its own (entrance from markers,
// auto-confirm, centre line from its own map, 10 Hz replanning) THEN it traverses without touching
// a wall and ends hovering after the exit: every catalogue tunnel with seeds 1-3 at 1.0 m/s, a
// fixed set of 12 generated tunnels nobody tuned on (generator seed kCiGeneratorSeed), straight at
// other speeds, user-made world files. ctest runs it in shards. The full robustness matrices
// (hundreds of generated worlds) are tunnelfly-sweep runs: docs/robustness.md.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"
#include "vehicle/sim/worldgen/world_generator.h"

namespace tunnelfly::app {
namespace {

MissionResult fly(const sim::WorldSpec& spec, double speed, uint64_t seed,
                  const std::vector<std::string>& overrides = {}) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  for (const std::string& kv : overrides) params.apply_override(kv);
  const sim::World world(spec);
  MissionOptions options;
  options.flight.speed_mps = speed;
  options.flight.seed = seed;
  options.auto_confirm = true;
  return fly_mission(world, config, options);
}

MissionResult fly(const std::string& world_name_or_path, double speed, uint64_t seed,
                  const std::vector<std::string>& overrides = {}) {
  return fly(sim::resolve_world(world_name_or_path), speed, seed, overrides);
}

void expect_clean_traverse(const MissionResult& r, const std::string& what) {
  EXPECT_EQ(r.flight.outcome, "success") << what << ": " << r.failure_reason;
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
  expect_clean_traverse(r,
                        std::string(GetParam().world) + " seed " + std::to_string(GetParam().seed));
}

std::vector<Case> catalogue_cases() {
  std::vector<Case> cases;
  for (const char* world : {"straight", "curved_1", "curved_2", "curved_3", "vent_1", "vent_2"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) cases.push_back({world, seed});
  }
  return cases;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.world) + "_seed" + std::to_string(info.param.seed);
}

INSTANTIATE_TEST_SUITE_P(Tunnels, CatalogueMission, ::testing::ValuesIn(catalogue_cases()),
                         case_name);

// Generated tunnels (square and round, 0.6-1.0 m, 1-4 bends, S-bends, climbs): a seed that was
// never used to tune anything, so these are tunnels nobody has seen.
constexpr uint64_t kCiGeneratorSeed = 20261217;
constexpr int kCiGeneratedWorlds = 12;

const std::vector<sim::GeneratedWorld>& ci_worlds() {
  static const std::vector<sim::GeneratedWorld> worlds =
      sim::generate_worlds(kCiGeneratorSeed, kCiGeneratedWorlds).worlds;
  return worlds;
}

class GeneratedMission : public ::testing::TestWithParam<int> {};

TEST_P(GeneratedMission, TraversesAtOneMetrePerSecond) {
  const sim::GeneratedWorld& w = ci_worlds().at(static_cast<size_t>(GetParam()));
  const MissionResult r = fly(w.spec, 1.0, 1);
  expect_clean_traverse(r, w.name + "\n" + w.yaml.substr(0, w.yaml.find("\nname:")));
}

INSTANTIATE_TEST_SUITE_P(Unseen, GeneratedMission, ::testing::Range(0, kCiGeneratedWorlds),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "gen_" + std::to_string(info.param);
                         });

TEST(Mission, StraightTunnelAtOtherSpeeds) {
  for (double speed : {0.5, 1.5}) {
    expect_clean_traverse(fly("straight", speed, 1), "straight at " + std::to_string(speed));
  }
}

// 2 m/s, on the truth stand-in and on the VIO. At 15 Hz the walls 0.3 m away move too far
// between frames for the KLT and the estimate was lost inside the tunnel; above
// run.track_every_frame_above (1.25 m/s) the front end tracks every 30 Hz frame and the VIO keeps
// its estimate (straight at 2 m/s, 10 seeds: 9/10 clean, clearance p50 0.08 m; seed 9 drifts
// 12 cm off the axis and touches, where the stand-in keeps 0.10 m; docs/estimation.md). Seed 2
// is the population's median (seed 1, the stand-in's seed, passes at 0.029 m).
TEST(Mission, StraightTunnelAtTwoMetresPerSecond) {
  expect_clean_traverse(fly("straight", 2.0, 1, {"estimator.truth_stand_in=1"}),
                        "straight at 2 m/s, stand-in");
  expect_clean_traverse(fly("straight", 2.0, 2), "straight at 2 m/s, VIO");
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
  expect_clean_traverse(a, "curved_2 seed 3, first");
  EXPECT_EQ(a.flight.outcome, b.flight.outcome);
  EXPECT_EQ(a.flight.duration_s, b.flight.duration_s);
  EXPECT_EQ(a.flight.rmse.lateral, b.flight.rmse.lateral);
  EXPECT_EQ(a.flight.min_clearance_m, b.flight.min_clearance_m);
  EXPECT_EQ(a.replans, b.replans);
  EXPECT_EQ(a.entrance_error_m, b.entrance_error_m);
}

// The mapping worker thread changes when frames are inserted in wall time, never what planning
// sees at a simulated instant: inline mapping flies the very same flight.
TEST(Mission, MappingThreadOrInlineSameFlight) {
  const MissionResult threaded = fly("curved_3", 1.0, 2);
  const MissionResult inline_mapping = fly("curved_3", 1.0, 2, {"mapping.worker_thread=0"});
  expect_clean_traverse(threaded, "curved_3 seed 2, mapping thread");
  EXPECT_EQ(threaded.flight.outcome, inline_mapping.flight.outcome);
  EXPECT_EQ(threaded.flight.duration_s, inline_mapping.flight.duration_s);
  EXPECT_EQ(threaded.flight.rmse.lateral, inline_mapping.flight.rmse.lateral);
  EXPECT_EQ(threaded.flight.min_clearance_m, inline_mapping.flight.min_clearance_m);
  EXPECT_EQ(threaded.replans, inline_mapping.replans);
}

}  // namespace
}  // namespace tunnelfly::app
