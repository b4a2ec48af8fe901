// tunnelfly-sweep: the speed-selection experiment (paper Sec. III-C.2). For every speed x seed it
// flies the reference line through a tunnel world and, at the same speeds, through the open world
// (the broad-area comparison); writes every flight to CSV and prints per speed the fail rate and
// the median RMSE per axis in the tunnel, in the open and their difference.
// Exit status: 0 sweep ran (whatever the flights' outcomes), 2 bad input.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/log/log.h"
#include "vehicle/app/sweep/speed_list.h"
#include "vehicle/app/sweep/sweep_report.h"
#include "vehicle/app/sweep/sweep_runner.h"
#include "vehicle/app/vehicle_config.h"

namespace {

struct CliOptions {
  std::string world = "straight";
  std::string open_world = "open";
  std::string speeds = "0.1:2.5:0.1";
  int seeds = 10;
  int open_seeds = -1;  // -1: same as seeds
  int jobs = 1;
  std::string mode = "reference";
  std::string out_dir;
  std::string params_file;
  std::vector<std::string> overrides;
  bool quiet = false;
};

constexpr int kExitBadInput = 2;

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << text;
}

template <typename Writer>
std::string to_text(Writer&& write) {
  std::ostringstream s;
  write(s);
  return s.str();
}

void print_progress(const tunnelfly::app::SweepFlight& f, int done, int total) {
  std::fprintf(stderr, "[%d/%d] %s %.2f m/s seed %llu: %s lat %.1f cm max lat %.1f cm (%.0fx)\n",
               done, total, f.world.c_str(), f.speed_mps, static_cast<unsigned long long>(f.seed),
               f.result.outcome.c_str(), 100.0 * f.result.rmse.lateral,
               100.0 * f.result.max_lateral_error_m, f.result.realtime_factor);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tunnelfly;
  CliOptions cli;
  CLI::App app{"tunnelfly-sweep: speed-selection flights (reference line, tunnel vs open air)"};
  app.add_option("--world", cli.world, "tunnel world (built-in name or YAML path)");
  app.add_option("--open-world", cli.open_world,
                 "broad-area comparison world at the same speeds; 'none' skips it");
  app.add_option("--speeds", cli.speeds, "first:last:step or a comma list [m/s]");
  app.add_option("--seeds", cli.seeds, "tunnel flights per speed (seeds 1..N)");
  app.add_option("--open-seeds", cli.open_seeds, "open-air flights per speed (default: --seeds)");
  app.add_option("--jobs", cli.jobs,
                 "flights run in parallel threads (results do not depend on it)");
  app.add_option("--mode", cli.mode,
                 "reference (true state on the true centre line) or mission (the whole "
                 "autonomous mission with --auto-confirm; needs --open-world none)");
  app.add_option("--out", cli.out_dir, "write flights.csv, summary.csv and summary.md here");
  app.add_option("--params", cli.params_file, "YAML file of parameter overrides");
  app.add_option("--param", cli.overrides, "override one parameter: key=value (repeatable)");
  app.add_flag("--quiet", cli.quiet, "no per-flight progress on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (cli.mode != "reference" && cli.mode != "mission") {
      throw std::invalid_argument("--mode '" + cli.mode + "': must be reference or mission");
    }
    app::VehicleConfig config;
    ParamSet params;
    app::declare_all_params(params, config);
    if (!cli.params_file.empty()) params.apply_yaml_file(cli.params_file);
    for (const auto& kv : cli.overrides) params.apply_override(kv);

    app::SweepPlan plan;
    plan.tunnel_world = cli.world;
    plan.open_world = cli.open_world == "none" ? "" : cli.open_world;
    plan.speeds_mps = app::parse_speed_list(cli.speeds);
    plan.seeds = cli.seeds;
    plan.open_seeds = cli.open_seeds < 0 ? cli.seeds : cli.open_seeds;
    plan.jobs = cli.jobs;
    plan.mission = cli.mode == "mission";
    // Dozens of missions' state logs would bury the progress lines; warnings still show.
    log::set_level(log::Level::kWarn);
    if (!cli.out_dir.empty()) std::filesystem::create_directories(cli.out_dir);

    app::SweepProgress progress;
    if (!cli.quiet) progress = print_progress;
    const std::vector<app::SweepFlight> flights = app::run_sweep(plan, config, progress);
    const auto rows = app::summarise(flights, plan.tunnel_world, plan.open_world);
    const std::string table = to_text([&](std::ostream& o) { app::write_summary_table(o, rows); });
    std::cout << table << std::flush;
    if (!cli.out_dir.empty()) {
      write_file(cli.out_dir + "/flights.csv",
                 to_text([&](std::ostream& o) { app::write_flights_csv(o, flights); }));
      write_file(cli.out_dir + "/summary.csv",
                 to_text([&](std::ostream& o) { app::write_summary_csv(o, rows); }));
      write_file(cli.out_dir + "/summary.md", table);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tunnelfly-sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
}
