#pragma once
// The tunnels a mission sweep flies, each with the exact YAML text flown (kept with a failed
// flight's artefacts so it can be re-flown): a built-in name or a file (--world), every *.yaml of a
// folder (--worlds) or worlds from the generator in memory (--generate).
#include <cstdint>
#include <string>
#include <vector>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {

struct SweepWorld {
  // The world column of the reports and the start of the artefact folder's name: the name given
  // to --world (a path's file stem), the file stem in a folder, gen_<seed>_<i> when generated.
  std::string label;
  std::string yaml;     // the exact text flown
  sim::WorldSpec spec;  // parsed from yaml by the validator
};

// Throws std::invalid_argument (from the validator or resolution) naming the world.
SweepWorld named_world(const std::string& name_or_path);
// Every *.yaml in dir (not recursive), sorted by file name. Throws std::invalid_argument naming the
// folder when it is not a folder or holds no *.yaml file, or naming the file the validator refuses.
std::vector<SweepWorld> folder_worlds(const std::string& dir);
// count worlds of the generator (sim::generate_worlds) from seed.
std::vector<SweepWorld> generated_worlds(int count, uint64_t seed);

}  // namespace tunnelfly::app
