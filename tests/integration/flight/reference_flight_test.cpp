// The reference flight's acceptance flights: the true-state reference line through the simulated tunnels, with the
// confined-space aerodynamics on. Each test states the physical behaviour it expects.
#include <gtest/gtest.h>

#include <string>

#include "vehicle/app/reference_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

FlightResult fly(const std::string& world_name, double speed, uint64_t seed) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  const sim::World world(sim::resolve_world(world_name));
  FlightOptions options;
  options.speed_mps = speed;
  options.seed = seed;
  return fly_reference(world, config, options);
}

// GIVEN the straight 0.6 m tunnel WHEN flying the centre line at the practical speeds
// THEN every seed traverses without touching a wall.
TEST(ReferenceFlight, StraightTunnelPracticalSpeedsSucceedOverFiveSeeds) {
  for (double speed : {0.5, 1.0, 1.5}) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const FlightResult r = fly("straight", speed, seed);
      EXPECT_EQ(r.outcome, "success") << "speed " << speed << " seed " << seed;
      EXPECT_EQ(r.wall_contacts, 0) << "speed " << speed << " seed " << seed;
      EXPECT_GT(r.min_clearance_m, 0.0);
      EXPECT_GT(r.rmse.samples, 100) << "the tunnel part must be measured";
    }
  }
}

// The tunnel's recirculating downwash is what makes slow flight hard: in open air the same line at
// the same slow speed tracks better.
TEST(ReferenceFlight, OpenAreaTracksBetterThanTunnelAtSlowSpeed) {
  const FlightResult open = fly("open", 0.2, 1);
  const FlightResult tunnel = fly("straight", 0.2, 1);
  ASSERT_GT(open.rmse.samples, 100);
  ASSERT_GT(tunnel.rmse.samples, 100);
  EXPECT_LT(open.rmse.lateral, tunnel.rmse.lateral);
  EXPECT_LT(open.rmse.vertical, tunnel.rmse.vertical);
  EXPECT_LT(open.rmse.longitudinal, tunnel.rmse.longitudinal);
}

// Turbulence is shaken off with speed (CFD in the paper, Sec. III-C): lateral error at 0.2 m/s
// exceeds the one at 1.0 m/s, for each seed.
TEST(ReferenceFlight, LateralErrorShrinksFromSlowToPracticalSpeed) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const FlightResult slow = fly("straight", 0.2, seed);
    const FlightResult practical = fly("straight", 1.0, seed);
    EXPECT_GT(slow.rmse.lateral, practical.rmse.lateral) << "seed " << seed;
  }
}

TEST(ReferenceFlight, SameSeedSameFlightDifferentSeedDifferentFlight) {
  const FlightResult a = fly("straight", 1.0, 7);
  const FlightResult b = fly("straight", 1.0, 7);
  const FlightResult c = fly("straight", 1.0, 8);
  EXPECT_EQ(a.rmse.lateral, b.rmse.lateral);
  EXPECT_EQ(a.rmse.vertical, b.rmse.vertical);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
  EXPECT_NE(a.rmse.lateral, c.rmse.lateral);
}

}  // namespace
}  // namespace tunnelfly::app
