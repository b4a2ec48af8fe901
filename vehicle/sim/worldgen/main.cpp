// tunnelfly-worldgen: writes N random, validated tunnel worlds (vehicle/sim/worlds/README.md,
// "Generated worlds") as DIR/gen_<seed>_<i>.yaml and DIR/worldgen_report.md, and prints how many
// candidates the validator refused and why. Exit status: 0 written, 2 bad input.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "common/cli/cli_number_option.h"
#include "vehicle/sim/worldgen/world_generator.h"

namespace {

constexpr int kExitBadInput = 2;

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out || !(out << text)) throw std::runtime_error("cannot write '" + path.string() + "'");
}

std::string command_line(int argc, char** argv) {
  std::string line = "tunnelfly-worldgen";
  for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tunnelfly;
  std::uint64_t seed = 1;
  std::string out_dir;
  int count = 10;
  CLI::App app{"tunnelfly-worldgen: random tunnel worlds, validated, as world YAML files"};
  cli::add_whole_option(app, "--seed", seed, "generator seed (same seed, same files)", 0,
                        UINT64_MAX);
  cli::add_whole_option(app, "--count", count, "worlds to write", 1, sim::kMaxGeneratedWorlds);
  app.add_option("--out", out_dir, "folder for the world files and worldgen_report.md")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    const sim::GenerationResult result = sim::generate_worlds(seed, count);
    std::filesystem::create_directories(out_dir);
    for (const sim::GeneratedWorld& w : result.worlds) {
      write_file(std::filesystem::path(out_dir) / (w.name + ".yaml"), w.yaml);
    }
    const std::string report = sim::generation_report_md(result, command_line(argc, argv));
    write_file(std::filesystem::path(out_dir) / "worldgen_report.md", report);
    std::cout << report << std::flush;
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "tunnelfly-worldgen: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tunnelfly-worldgen: " << e.what() << "\n";
    return 1;
  }
}
