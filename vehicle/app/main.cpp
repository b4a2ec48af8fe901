// tunnelfly-vehicle: the onboard executable. Until a real airframe is attached it flies the
// simulated quadrotor. Exit status: 0 flight succeeded, 1 flight failed, 2 bad input (command
// line, parameter or world file, certificates: the message names it), 3 internal error (anything
// else that stopped the run: a bug, or the environment such as DDS, memory or the disk).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/cli/cli_number_option.h"
#include "common/log/log.h"
#include "vehicle/app/linked_mission.h"
#include "vehicle/app/mission_flight.h"
#include "vehicle/app/reference_flight.h"
#include "vehicle/app/summary.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace {

struct CliOptions {
  std::string world = "straight";
  bool reference = false;
  bool auto_confirm = false;
  bool no_dds = false;
  std::string vehicle_id = "tf1";
  bool help_params = false;
  std::string params_file;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  tunnelfly::app::FlightOptions flight;
};

constexpr int kExitFlightFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 3;

void write_summary_file(const std::string& dir, const std::string& json) {
  std::ofstream out(dir + "/summary.json");
  if (!out) throw std::runtime_error("cannot write '" + dir + "/summary.json'");
  out << json << "\n";
}

// The command line of the vehicle.
void add_options(CLI::App& app, CliOptions& cli) {
  app.add_option("--world", cli.world, "built-in world name or path to a world YAML file");
  app.add_flag("--reference", cli.reference,
               "fly the true centre line with the true state (physics + control only)");
  app.add_flag("--auto-confirm", cli.auto_confirm,
               "confirm the entrance automatically (stands in for the operator)");
  app.add_flag("--no-dds", cli.no_dds, "standalone: no link to a ground station");
  app.add_option("--vehicle-id", cli.vehicle_id, "DDS key of this vehicle's samples");
  tunnelfly::cli::add_real_option(app, "--speed", cli.flight.speed_mps,
                                  "desired speed in the tunnel", 0.05, 3.0, "m/s");
  tunnelfly::cli::add_whole_option(app, "--seed", cli.flight.seed,
                                   "simulation seed (same seed, same flight)", 0, UINT64_MAX);
  app.add_option("--log-dir", cli.flight.log_dir,
                 "write summary.json and flight.csv here; for a mission also map.bt and "
                 "estimate.tum / truth.tum");
  app.add_flag("--realtime", cli.flight.realtime, "pace simulated time to the wall clock");
  app.add_option("--params", cli.params_file, "YAML file of parameter overrides");
  app.add_option("--param", cli.overrides, "override one parameter: key=value (repeatable)");
  app.add_flag("--help-params", cli.help_params, "print every parameter and exit");
  app.add_option("--log-level", cli.log_level, "debug|info|warn|error");
}

// One flight, reference or mission, with the summary on stdout (and in --log-dir): exit status 0 on
// success, kExitFlightFailed otherwise. Bad input throws std::invalid_argument.
int fly(const CliOptions& cli, const tunnelfly::ParamSet& params,
        const tunnelfly::app::VehicleConfig& config) {
  using namespace tunnelfly;
  const sim::World world(sim::resolve_world(cli.world));
  if (!cli.reference) app::check_marker_overrides(params, world.spec());
  if (!cli.flight.log_dir.empty()) std::filesystem::create_directories(cli.flight.log_dir);
  log::info(std::string(cli.reference ? "reference flight" : "mission") + " in '" +
            world.spec().name + "' at " + std::to_string(cli.flight.speed_mps) + " m/s, seed " +
            std::to_string(cli.flight.seed));
  std::string json, outcome;
  if (cli.reference) {
    const app::FlightResult result = app::fly_reference(world, config, cli.flight);
    json = app::summary_json(world.spec().name, cli.flight, result);
    outcome = result.outcome;
  } else {
    app::MissionOptions options{cli.flight, cli.auto_confirm};
    const app::MissionResult result =
        cli.no_dds ? app::fly_mission(world, config, options)
                   : app::fly_mission_linked(world, config, options, cli.vehicle_id);
    json = app::mission_summary_json(world.spec().name, options, result);
    outcome = result.flight.outcome;
  }
  std::cout << json << std::endl;
  if (!cli.flight.log_dir.empty()) write_summary_file(cli.flight.log_dir, json);
  return outcome == "success" ? 0 : kExitFlightFailed;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tunnelfly;
  CliOptions cli;
  CLI::App app{"tunnelfly vehicle: flies a quadrotor through narrow tunnels (simulated airframe)"};
  add_options(app, cli);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  app::VehicleConfig config;
  ParamSet params;
  try {
    log::set_level(log::parse_level(cli.log_level));
    app::declare_all_params(params, config);
    if (cli.help_params) {
      std::cout << params.help_table();
      return 0;
    }
    if (!cli.params_file.empty()) params.apply_yaml_file(cli.params_file);
    for (const auto& kv : cli.overrides) params.apply_override(kv);
    return fly(cli, params, config);
  } catch (const std::invalid_argument& e) {  // every input check throws this, naming the input
    std::cerr << "tunnelfly-vehicle: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {  // --log-dir cannot be made
    std::cerr << "tunnelfly-vehicle: --log-dir: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tunnelfly-vehicle: internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}
