#pragma once
// Internal to sim_world: the world files of vehicle/sim/worlds/, embedded at build time (CMake
// reads them into the generated catalogue_data.cpp) so built-in names never depend on the working
// directory or an install location.
#include <string_view>
#include <vector>

namespace tunnelfly::sim::detail {

struct BuiltinWorld {
  std::string_view name;       // file stem, e.g. "straight"
  std::string_view yaml_text;  // the file's text as it was at build time
};

const std::vector<BuiltinWorld>& builtin_worlds();

}  // namespace tunnelfly::sim::detail
