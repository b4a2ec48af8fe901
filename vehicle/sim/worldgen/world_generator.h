#pragma once
// Random tunnel worlds spanning what users fly (docs/robustness.md): square or round sections of 0.6-1.0 m,
// 1-4 bends (yaw bends, S-bends, climbs and descents), 4-15 m of axis. Each candidate is written as
// world YAML and read back through the real validator (sim::parse_world_spec, sim::World); refused
// candidates are counted by the validator's key and reason, kept ones are returned in memory.
// Deterministic: the same seed gives the same YAML texts on any machine (the engine is
// std::mt19937_64, every draw is made from its raw output, see WorldDraw).
// The distribution is documented in vehicle/sim/worlds/README.md, "Generated worlds".
#include <cstdint>
#include <string>
#include <vector>

#include "vehicle/sim/world/world.h"
#include "vehicle/sim/worldgen/reason_tally.h"

namespace tunnelfly::sim {

enum class BendAxis { kYaw, kPitch };

struct Bend {
  BendAxis axis = BendAxis::kYaw;
  double angle_deg = 0.0;  // signed: yaw > 0 turns left, pitch > 0 turns up
  double radius_m = 1.0;
};

// What one candidate was drawn from; the YAML header comment repeats it.
struct WorldParams {
  CrossSection section = CrossSection::kSquare;
  double size_m = 0.6;
  double wall_thickness_m = 0.05;
  // straights_m[0] is the lead-in after the entrance, straights_m[i] follows bends[i - 1], so
  // straights_m.size() == bends.size() + 1.
  std::vector<Bend> bends;
  std::vector<double> straights_m;
  double z0_m = 0.5;  // axis height at the entrance
  MarkerSpec markers;
  uint32_t texture_seed = 1;
  double length_m() const;   // total axis length [m]
  double climb_deg() const;  // steepest slope [deg], signed (< 0: a descent), 0 if level
  double rise_m() const;     // height change from the entrance to the exit [m]
  bool has_s_bend() const;   // two consecutive yaw bends of opposite sign
};

struct GeneratedWorld {
  std::string name;  // gen_<seed>_<index>
  std::string yaml;  // the exact text, header comment included
  WorldParams params;
  WorldSpec spec;  // yaml parsed back (what flies)
};

struct GenerationResult {
  uint64_t seed = 0;
  int candidates = 0;                  // drawn in all
  std::vector<GeneratedWorld> worlds;  // the valid ones, in the order drawn
  ReasonTally out_of_range;            // refused by the generator's own limits (axis length)
  ReasonTally refused;                 // refused by the validator, "key 'k': reason"
};

constexpr int kMaxGeneratedWorlds = 10000;
constexpr double kGenMinLengthM = 4.0, kGenMaxLengthM = 15.0;

// Throws std::invalid_argument naming the limit for count outside 1..kMaxGeneratedWorlds, and
// std::runtime_error if the validator refuses too many candidates in a row (a generator bug).
GenerationResult generate_worlds(uint64_t seed, int count);

// The candidate's world YAML (header comment + schema keys), named `name`.
std::string world_yaml(const std::string& name, const WorldParams& params, uint64_t seed);
// The dense centre line of the params: points every <= 0.15 m along straights and arcs.
std::vector<Vec3> centerline_points(const WorldParams& params);

// worldgen_report.md: what was asked, kept, and why candidates were refused.
std::string generation_report_md(const GenerationResult& result, const std::string& command);

}  // namespace tunnelfly::sim
