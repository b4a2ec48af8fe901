// Built-in world names and name-or-path resolution.
#include <filesystem>
#include <stdexcept>

#include "common/yaml/yaml_guard.h"
#include "vehicle/sim/world/catalogue_data.h"
#include "vehicle/sim/world/world.h"
#include "vehicle/sim/world/world_text.h"

namespace tunnelfly::sim {

std::vector<std::string> catalogue_names() {
  std::vector<std::string> names;
  for (const auto& world : detail::builtin_worlds()) names.emplace_back(world.name);
  return names;
}

namespace {

const detail::BuiltinWorld* find_builtin(const std::string& name) {
  for (const auto& world : detail::builtin_worlds()) {
    if (world.name == name) return &world;
  }
  return nullptr;
}

[[noreturn]] void fail_unresolved(const std::string& name_or_path) {
  std::string names;
  for (const std::string& n : catalogue_names()) names += (names.empty() ? "" : ", ") + n;
  throw std::invalid_argument("world '" + name_or_path + "': neither a built-in world (" + names +
                              ") nor a readable file");
}

}  // namespace

WorldSpec resolve_world(const std::string& name_or_path) {
  if (const detail::BuiltinWorld* world = find_builtin(name_or_path)) {
    return parse_world_spec(std::string(world->yaml_text),
                            "vehicle/sim/worlds/" + name_or_path + ".yaml (built in)");
  }
  if (std::filesystem::is_regular_file(name_or_path)) return load_world_spec_file(name_or_path);
  fail_unresolved(name_or_path);
}

std::string resolve_world_text(const std::string& name_or_path) {
  if (const detail::BuiltinWorld* world = find_builtin(name_or_path)) {
    return std::string(world->yaml_text);
  }
  if (!std::filesystem::is_regular_file(name_or_path)) fail_unresolved(name_or_path);
  return yaml::read_bounded_file(name_or_path, yaml::kMaxFileBytes, "world file");
}

}  // namespace tunnelfly::sim
