#pragma once
// The YAML text behind sim::resolve_world (a built-in file as embedded at build time, or the file
// read), for tools that keep the exact text they flew (tunnelfly-sweep's failure artefacts). Kept
// out of world.h so the many users of world.h do not depend on it.
#include <string>

namespace tunnelfly::sim {

// Throws std::invalid_argument, as resolve_world does, for neither a built-in name nor a file.
std::string resolve_world_text(const std::string& name_or_path);

}  // namespace tunnelfly::sim
