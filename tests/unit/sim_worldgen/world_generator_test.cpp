// The generator's contract: deterministic per seed, every kept world passes the real validator,
// the drawn worlds span the documented distribution, refusals are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "vehicle/sim/worldgen/world_generator.h"

namespace tunnelfly::sim {
namespace {

const GenerationResult& fifty() {
  static const GenerationResult r = generate_worlds(42, 50);
  return r;
}

TEST(WorldGenerator, SameSeedGivesIdenticalYaml) {
  const GenerationResult a = generate_worlds(7, 10);
  const GenerationResult b = generate_worlds(7, 10);
  ASSERT_EQ(a.worlds.size(), 10u);
  ASSERT_EQ(b.worlds.size(), 10u);
  for (size_t i = 0; i < a.worlds.size(); ++i) EXPECT_EQ(a.worlds[i].yaml, b.worlds[i].yaml);
  EXPECT_EQ(a.candidates, b.candidates);
  const GenerationResult other = generate_worlds(8, 1);
  EXPECT_NE(other.worlds[0].yaml, a.worlds[0].yaml);
}

TEST(WorldGenerator, EveryWorldParsesAndValidates) {
  std::set<std::string> names;
  for (const GeneratedWorld& w : fifty().worlds) {
    EXPECT_NO_THROW(World(parse_world_spec(w.yaml, w.name))) << w.name;
    EXPECT_TRUE(names.insert(w.spec.name).second) << "duplicate name " << w.spec.name;
    EXPECT_EQ(w.spec.name, w.name);
  }
  EXPECT_EQ(names.size(), 50u);
}

TEST(WorldGenerator, WorldsMatchTheirParameters) {
  for (const GeneratedWorld& w : fifty().worlds) {
    const WorldParams& p = w.params;
    EXPECT_GE(p.size_m, 0.60 - 1e-9);
    EXPECT_LE(p.size_m, 1.00 + 1e-9);
    EXPECT_DOUBLE_EQ(w.spec.size_m, std::round(p.size_m * 100.0) / 100.0);
    EXPECT_GE(p.bends.size(), 1u);
    EXPECT_LE(p.bends.size(), 4u);
    EXPECT_GE(p.straights_m.front(), 1.0);
    const World world(w.spec);
    EXPECT_GE(world.length(), kGenMinLengthM - 0.05) << w.name;
    EXPECT_LE(world.length(), kGenMaxLengthM + 0.05) << w.name;
    EXPECT_NEAR(world.length(), p.length_m(), 0.05) << w.name;
    EXPECT_LE(std::abs(p.climb_deg()), 20.0);
    for (const Bend& b : p.bends) {
      EXPECT_GE(b.radius_m, p.size_m);
      EXPECT_LE(std::abs(b.angle_deg), 90.0);
    }
    // Start 2.5 m before the entrance on the axis line, facing it.
    EXPECT_NEAR((w.spec.start_position - Vec3(-2.5, 0.0, p.z0_m)).norm(), 0.0, 1e-9);
    EXPECT_EQ(w.spec.start_yaw_rad, 0.0);
  }
}

TEST(WorldGenerator, DistributionCoversWhatUsersFly) {
  std::set<CrossSection> sections;
  std::set<size_t> bend_counts;
  int s_bends = 0, climbs = 0, descents = 0, big = 0, small = 0;
  for (const GeneratedWorld& w : fifty().worlds) {
    sections.insert(w.params.section);
    bend_counts.insert(w.params.bends.size());
    s_bends += w.params.has_s_bend() ? 1 : 0;
    climbs += w.params.climb_deg() > 0.0 ? 1 : 0;
    descents += w.params.climb_deg() < 0.0 ? 1 : 0;
    big += w.params.size_m >= 0.9 ? 1 : 0;
    small += w.params.size_m <= 0.7 ? 1 : 0;
  }
  EXPECT_EQ(sections.size(), 2u);
  EXPECT_EQ(bend_counts, (std::set<size_t>{1, 2, 3, 4}));
  EXPECT_GE(s_bends, 1);
  EXPECT_GE(climbs, 1);
  EXPECT_GE(descents, 1);
  EXPECT_GE(big, 1);
  EXPECT_GE(small, 1);
}

TEST(WorldGenerator, RefusalsAreCountedByReason) {
  const GenerationResult& r = fifty();
  EXPECT_EQ(r.candidates, 50 + r.refused.total() + r.out_of_range.total());
  for (const auto& g : r.refused.groups()) {
    EXPECT_EQ(g.pattern.rfind("key '", 0), 0u) << g.pattern;  // the validator's key leads
    EXPECT_EQ(g.pattern.find("gen_"), std::string::npos) << "the source name is not a reason";
  }
  const std::string md = generation_report_md(r, "tunnelfly-worldgen --seed 42 --count 50");
  EXPECT_NE(md.find("50 kept"), std::string::npos) << md;
  EXPECT_NE(md.find(std::to_string(r.refused.total()) + " refused"), std::string::npos) << md;
}

TEST(WorldGenerator, RefusesBadCounts) {
  EXPECT_THROW(generate_worlds(1, 0), std::invalid_argument);
  EXPECT_THROW(generate_worlds(1, kMaxGeneratedWorlds + 1), std::invalid_argument);
  // Seeds from the command line: common/cli/strict_number.h (StrictNumber tests).
}

TEST(WorldGenerator, CentrelineIsDense) {
  for (const GeneratedWorld& w : fifty().worlds) {
    const auto& c = w.spec.centerline;
    for (size_t i = 1; i < c.size(); ++i) EXPECT_LE((c[i] - c[i - 1]).norm(), 0.2) << w.name;
  }
}

}  // namespace
}  // namespace tunnelfly::sim
