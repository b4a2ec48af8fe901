// A parameter the user sets must reach the module it configures: nothing between parsing and the
// onboard stack may overwrite it. Every key is set to a value other than its default, the app
// builds the onboard configuration as a flight does, and each onboard key is read back from what
// the modules receive.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vehicle/app/mission_flight.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

// In range and different from the default (the middle of the far half of the range).
double other_value(const ParamSpec& s) {
  const double towards =
      s.max_value - s.default_value >= s.default_value - s.min_value ? s.max_value : s.min_value;
  double v = s.default_value + 0.5 * (towards - s.default_value);
  if (s.integer) v = std::round(v) != s.default_value ? std::round(v) : towards;
  return v;
}

TEST(ParameterPlumbing, EveryOnboardValueTheUserSetsReachesTheModulesUnchanged) {
  const sim::World world(sim::resolve_world("straight"));
  VehicleConfig config;
  ParamSet user;
  declare_all_params(user, config);
  for (const ParamSpec& s : user.specs()) {
    if (s.min_value < s.max_value) user.set(s.key, other_value(s));
  }
  // The installed markers are the world's (a contradicting value is refused before a flight).
  const sim::MarkerSpec& m = *world.spec().markers;
  user.set("estimation.entrance.dictionary", estimation::dictionary_from_name(m.dictionary));
  for (int i = 0; i < 4; ++i)
    user.set("estimation.entrance.expected_id_" + std::to_string(i), m.ids[i]);
  ASSERT_NO_THROW(check_marker_overrides(user, world.spec()));

  // What the onboard modules are given, read back under the keys their declarations use.
  onboard::OnboardConfig given = onboard_config(config, world);
  ParamSet seen;
  onboard::declare_params(seen, given);
  int compared = 0;
  for (const ParamSpec& s : seen.specs()) {
    EXPECT_EQ(seen.get(s.key), user.get(s.key)) << s.key << " was overwritten after parsing";
    ++compared;
  }
  EXPECT_GT(compared, 150) << "the onboard modules declare far more keys than that";
  // The one documented relation: the planner's voxel is the map's resolution.
  EXPECT_EQ(onboard::planner_on_map(given.planner, given.mapping).center_line.voxel_size_m,
            user.get("mapping.map.resolution_m"));
}

TEST(ParameterPlumbing, EveryKeyCanBeGivenAValueOtherThanItsDefault) {
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  for (const ParamSpec& s : params.specs()) {
    if (!(s.min_value < s.max_value)) continue;
    const double v = other_value(s);
    EXPECT_NE(v, s.default_value) << s.key;
    EXPECT_NO_THROW(params.set(s.key, v)) << s.key;
  }
}

}  // namespace
}  // namespace tunnelfly::app
