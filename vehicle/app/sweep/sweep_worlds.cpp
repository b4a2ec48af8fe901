#include "vehicle/app/sweep/sweep_worlds.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "vehicle/sim/world/world_text.h"
#include "vehicle/sim/worldgen/world_generator.h"

namespace tunnelfly::app {
namespace {

namespace fs = std::filesystem;

// A path flies under its file stem (so the label makes a folder name); a built-in under its name.
std::string label_of(const std::string& name_or_path) {
  const fs::path p(name_or_path);
  return p.has_parent_path() || p.has_extension() ? p.stem().string() : name_or_path;
}

}  // namespace

SweepWorld named_world(const std::string& name_or_path) {
  SweepWorld w;
  w.label = label_of(name_or_path);
  w.yaml = sim::resolve_world_text(name_or_path);
  // Parsed from the text kept, not re-read, so what flies is exactly what is written back.
  w.spec = sim::parse_world_spec(w.yaml, name_or_path);
  return w;
}

std::vector<SweepWorld> folder_worlds(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::invalid_argument("--worlds '" + dir + "': not a folder");
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  }
  if (files.empty()) {
    throw std::invalid_argument("--worlds '" + dir + "': the folder holds no *.yaml world file");
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  std::vector<SweepWorld> worlds;
  for (const fs::path& f : files) worlds.push_back(named_world(f.string()));
  return worlds;
}

std::vector<SweepWorld> generated_worlds(int count, uint64_t seed) {
  std::vector<SweepWorld> worlds;
  for (sim::GeneratedWorld& g : sim::generate_worlds(seed, count).worlds) {
    worlds.push_back({g.name, std::move(g.yaml), std::move(g.spec)});
  }
  return worlds;
}

}  // namespace tunnelfly::app
