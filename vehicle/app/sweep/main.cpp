// tunnelfly-sweep: the speed-selection experiment (paper Sec. III-C.2). For every speed x seed it
// flies the reference line through a tunnel world and, at the same speeds, through the open world
// (the broad-area comparison); writes every flight to CSV and prints per speed the fail rate and
// the median RMSE per axis in the tunnel, in the open and their difference.
// --mode mission flies whole autonomous missions over one world, a folder of worlds or generated
// ones (the robustness sweep of docs/robustness.md) and, with --out, writes robustness.csv /
// robustness.md and keeps each failed flight's artefacts (flight_artefacts.h). Exit status: 0 sweep
// ran (whatever the flights' outcomes), 1 with --require-success when a flight was not a success, 2
// bad input.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/cli/cli_number_option.h"
#include "common/log/log.h"
#include "vehicle/app/mission_flight.h"
#include "vehicle/app/sweep/flight_artefacts.h"
#include "vehicle/app/sweep/robustness_report.h"
#include "vehicle/app/sweep/speed_list.h"
#include "vehicle/app/sweep/sweep_plots.h"
#include "vehicle/app/sweep/sweep_records.h"
#include "vehicle/app/sweep/sweep_report.h"
#include "vehicle/app/sweep/sweep_runner.h"
#include "vehicle/app/sweep/sweep_shards.h"
#include "vehicle/app/sweep/sweep_worlds.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/worldgen/world_generator.h"

namespace {

namespace fs = std::filesystem;
using namespace tunnelfly;

struct CliOptions {
  std::string world = "straight";
  bool world_given = false;
  std::string worlds_dir;
  int generate = 0;
  bool generate_given = false;
  std::uint64_t gen_seed = 1;
  std::string open_world = "open";
  std::string speeds = "0.1:2.5:0.1";
  int seeds = 10;
  int seed_offset = 0;
  int open_seeds = -1;  // -1: same as seeds
  int jobs = 1;
  std::string mode = "reference";
  std::string out_dir;
  std::string params_file;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool require_success = false;
  std::string shard;                    // "k/N"; empty: the whole plan
  std::vector<std::string> merge_dirs;  // --merge: no flights, the shards' rows merged
};

constexpr int kExitFlightFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kMaxSeeds = 1000000, kMaxSeedOffset = 1000000000, kMaxJobs = 256;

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

// "1h02m" / "3m05s" / "42s".
std::string duration_text(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", t);
  }
  return buf;
}

// One line per finished flight, with the time left at the rate so far.
void print_progress(const app::SweepFlight& f, int done, int total, double elapsed_s) {
  const std::string eta = duration_text(elapsed_s / done * (total - done));
  std::fprintf(
      stderr, "[%d/%d, ETA %s] %s %.2f m/s seed %llu: %s lat %.1f cm max lat %.1f cm (%.0fx)%s%s\n",
      done, total, eta.c_str(), f.world.c_str(), f.speed_mps,
      static_cast<unsigned long long>(f.seed), f.result.outcome.c_str(),
      100.0 * f.result.rmse.lateral, 100.0 * f.result.max_lateral_error_m, f.result.realtime_factor,
      f.error.empty() ? "" : ": ", f.error.c_str());
}

std::string command_line(int argc, char** argv) {
  std::string line = "tunnelfly-sweep";
  for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

// The plan's command as a single run would be given: without --shard and --out (and their values),
// so every shard of one sweep names the same command and the merged report names that one.
std::string plan_command_line(int argc, char** argv) {
  std::string line = "tunnelfly-sweep";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--shard" || arg == "--out") {
      ++i;
      continue;
    }
    if (arg.rfind("--shard=", 0) == 0 || arg.rfind("--out=", 0) == 0) continue;
    line += " " + arg;
  }
  return line;
}

void add_options(CLI::App& app, CliOptions& cli) {
  app.add_option("--world", cli.world, "tunnel world (built-in name or YAML path)");
  app.add_option("--worlds", cli.worlds_dir,
                 "mission mode: every *.yaml world in this folder, sorted by file name");
  cli::add_whole_option(
      app, "--generate", cli.generate,
      "mission mode: N worlds from the world generator (also written to OUT/worlds/)", 1,
      sim::kMaxGeneratedWorlds);
  cli::add_whole_option(app, "--gen-seed", cli.gen_seed,
                        "seed of --generate (same seed, same worlds)", 0, UINT64_MAX);
  app.add_option("--open-world", cli.open_world,
                 "broad-area comparison world at the same speeds; 'none' skips it");
  app.add_option("--speeds", cli.speeds, "first:last:step or a comma list [m/s]");
  // Bounded so seed_offset + seeds stays well inside an int (the flights' seeds K+1..K+N).
  cli::add_whole_option(app, "--seeds", cli.seeds, "tunnel flights per speed (seeds K+1..K+N)", 1,
                        kMaxSeeds);
  cli::add_whole_option(app, "--seed-offset", cli.seed_offset,
                        "K of --seeds: fly seeds K+1..K+N (default 0)", 0, kMaxSeedOffset);
  cli::add_whole_option(app, "--open-seeds", cli.open_seeds,
                        "open-air flights per speed (default: --seeds)", 0, kMaxSeeds);
  cli::add_whole_option(app, "--jobs", cli.jobs,
                        "flights run in parallel threads (results do not depend on it)", 1,
                        kMaxJobs);
  app.add_option("--mode", cli.mode,
                 "reference (true state on the true centre line) or mission (the whole "
                 "autonomous mission with --auto-confirm; needs --open-world none)");
  app.add_option("--out", cli.out_dir,
                 "write flights.csv, summary.csv and summary.md here (mission mode: also "
                 "robustness.csv, robustness.md and failures/)");
  app.add_option("--params", cli.params_file, "YAML file of parameter overrides");
  app.add_option("--param", cli.overrides, "override one parameter: key=value (repeatable)");
  app.add_flag("--quiet", cli.quiet, "no per-flight progress on stderr");
  app.add_flag("--require-success", cli.require_success,
               "exit 1 if any flight is not a success (for CI)");
  app.add_option("--shard", cli.shard,
                 "k/N: fly every N-th flight of the plan from the k-th and write its rows and "
                 "shard.json to --out (merge the N shards with --merge)");
  app.add_option("--merge", cli.merge_dirs,
                 "fly nothing: merge the shard folders given (all N of one sweep) into --out, "
                 "with the reports a single run writes")
      ->expected(1, -1);
}

// Mission mode flies exactly one of: --world (default straight), --worlds DIR, --generate N.
std::vector<app::SweepWorld> mission_worlds(const CliOptions& cli) {
  const int sources =
      (cli.world_given ? 1 : 0) + (cli.worlds_dir.empty() ? 0 : 1) + (cli.generate_given ? 1 : 0);
  if (sources > 1) {
    throw std::invalid_argument("give one of --world, --worlds and --generate, not several");
  }
  if (!cli.worlds_dir.empty()) return app::folder_worlds(cli.worlds_dir);
  if (cli.generate_given) return app::generated_worlds(cli.generate, cli.gen_seed);
  return {app::named_world(cli.world)};
}

app::SweepPlan make_plan(const CliOptions& cli) {
  if (cli.mode != "reference" && cli.mode != "mission") {
    throw std::invalid_argument("--mode '" + cli.mode + "': must be reference or mission");
  }
  app::SweepPlan plan;
  plan.tunnel_world = cli.world;
  plan.open_world = cli.open_world == "none" ? "" : cli.open_world;
  plan.speeds_mps = app::parse_speed_list(cli.speeds);
  plan.seeds = cli.seeds;
  plan.seed_offset = cli.seed_offset;
  plan.open_seeds = cli.open_seeds < 0 ? cli.seeds : cli.open_seeds;
  plan.jobs = cli.jobs;
  plan.mission = cli.mode == "mission";
  if (!plan.mission && (!cli.worlds_dir.empty() || cli.generate_given)) {
    throw std::invalid_argument("--worlds and --generate need --mode mission");
  }
  if (plan.mission) plan.mission_worlds = mission_worlds(cli);
  if (plan.mission && !cli.out_dir.empty()) plan.log_root = app::flights_log_root(cli.out_dir);
  return plan;
}

// replay.sh re-flies with the tunnelfly-vehicle built beside this tool (build/vehicle/app/).
app::ReplaySettings replay_settings(const CliOptions& cli) {
  app::ReplaySettings replay;
  std::error_code ec;
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  replay.vehicle_binary = ec ? "build/vehicle/app/tunnelfly-vehicle"
                             : (self.parent_path().parent_path() / "tunnelfly-vehicle").string();
  if (!cli.params_file.empty()) {
    replay.param_args = {"--params", fs::absolute(cli.params_file).string()};
  }
  for (const std::string& kv : cli.overrides) {
    replay.param_args.push_back("--param");
    replay.param_args.push_back(kv);
  }
  return replay;
}

void write_generated(const app::SweepPlan& plan, const std::string& out_dir) {
  fs::create_directories(out_dir + "/worlds");
  for (const app::SweepWorld& w : plan.mission_worlds) {
    write_file(out_dir + "/worlds/" + w.label + ".yaml", w.yaml);
  }
}

// What the reports need besides the flights: the same in a single run and after a merge.
struct ReportSetup {
  bool mission = false;
  std::string tunnel_world, open_world;  // reference mode's tunnel-vs-open split
  std::string command;                   // the command line that flew the flights
};

// A few worlds (the paper's curved-tunnel study: one figure per tunnel) get their own plots in
// plots/worlds/<world>/ beside the page of all flights; a sweep over hundreds does not.
void write_world_plots(const std::string& plots_dir, const std::vector<app::SweepFlight>& flights) {
  constexpr std::size_t kMaxWorldPlots = 12;
  std::map<std::string, std::vector<app::SweepFlight>> by_world;
  for (const app::SweepFlight& f : flights) by_world[f.world].push_back(f);
  if (by_world.size() < 2 || by_world.size() > kMaxWorldPlots) return;
  // A label names a folder here: letters, digits, '_', '-' and '.' only, and never '.' first.
  const auto folder_safe = [](const std::string& label) {
    return !label.empty() && label[0] != '.' && std::all_of(label.begin(), label.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
  };
  for (const auto& [world, own] : by_world) {
    if (folder_safe(world)) {
      app::write_sweep_plots(plots_dir + "/worlds/" + world, own, world, "");
    }
  }
}

// Prints the speed table and, with an out_dir, writes the CSV files (the text as flown), the
// summaries, the robustness report (mission mode) and the plots. The reports read the flights
// back from that CSV text, so a merge of shards writes what a single run writes. Returns them.
std::vector<app::SweepFlight> write_reports(const std::string& out_dir, const app::SweepCsv& csv,
                                            const ReportSetup& setup) {
  if (!out_dir.empty()) {  // the rows first: whatever the reports make of them, they are kept
    write_file(out_dir + "/flights.csv", csv.flights);
    if (setup.mission) write_file(out_dir + "/robustness.csv", csv.robustness);
  }
  const std::vector<app::SweepFlight> flights =
      app::from_csv(csv, out_dir.empty() ? "sweep" : out_dir);
  const auto rows = setup.mission ? app::summarise_all(flights)
                                  : app::summarise(flights, setup.tunnel_world, setup.open_world);
  const std::string table = to_text([&](std::ostream& o) { app::write_summary_table(o, rows); });
  std::cout << table << std::flush;
  if (out_dir.empty()) return flights;
  write_file(out_dir + "/summary.csv",
             to_text([&](std::ostream& o) { app::write_summary_csv(o, rows); }));
  write_file(out_dir + "/summary.md", table);
  app::write_sweep_plots(out_dir + "/plots", flights, setup.tunnel_world, setup.open_world);
  if (setup.mission) write_world_plots(out_dir + "/plots", flights);
  if (!setup.mission) return flights;
  const std::string md =
      to_text([&](std::ostream& o) { app::write_robustness_md(o, flights, setup.command, true); });
  write_file(out_dir + "/robustness.md", md);
  std::cout << "\n" << md << std::flush;
  return flights;
}

// A shard writes its rows as flown and the manifest the merge checks them against.
void write_shard(const std::string& out_dir, const app::SweepCsv& csv,
                 const app::ShardManifest& manifest) {
  write_file(out_dir + "/flights.csv", csv.flights);
  if (manifest.mission) write_file(out_dir + "/robustness.csv", csv.robustness);
  app::from_csv(csv, out_dir);  // rows the merge could not read are refused here, not hours later
  write_file(out_dir + "/shard.json", app::manifest_json(manifest));
  std::cout << "shard " << manifest.shard.index << "/" << manifest.shard.count << ": "
            << manifest.indices.size() << " of " << manifest.plan_flights << " flights written to "
            << out_dir << "; merge the shards with --merge\n";
}

// Failed flights' artefacts and generated worlds of every shard, into the merged folder.
void copy_shard_folders(const std::vector<std::string>& dirs, const std::string& out_dir) {
  for (const std::string& dir : dirs) {
    for (const char* sub : {"failures", "worlds"}) {
      const fs::path from = fs::path(dir) / sub;
      if (!fs::is_directory(from)) continue;
      fs::create_directories(fs::path(out_dir) / sub);
      fs::copy(from, fs::path(out_dir) / sub,
               fs::copy_options::recursive | fs::copy_options::skip_existing |
                   fs::copy_options::skip_symlinks);  // a link could reach anywhere
    }
  }
}

int run_merge(const CliOptions& cli) {
  if (cli.out_dir.empty()) throw std::invalid_argument("--merge needs --out DIR");
  if (!cli.shard.empty()) throw std::invalid_argument("give --shard or --merge, not both");
  const app::MergedSweep merged = app::merge_shards(cli.merge_dirs);
  fs::create_directories(cli.out_dir);
  copy_shard_folders(cli.merge_dirs, cli.out_dir);
  const app::ShardManifest& m = merged.manifest;
  const std::vector<app::SweepFlight> flights =
      write_reports(cli.out_dir, merged.csv, {m.mission, m.tunnel_world, m.open_world, m.command});
  const bool all_success = std::all_of(flights.begin(), flights.end(), app::is_success);
  return cli.require_success && !all_success ? kExitFlightFailed : 0;
}

std::string file_text_or_empty(const std::string& path) {
  return path.empty() ? std::string() : app::read_bounded_file(path, 16u << 20);
}

}  // namespace

int main(int argc, char** argv) {
  CliOptions cli;
  CLI::App app{"tunnelfly-sweep: speed-selection flights (reference line, tunnel vs open air)"};
  add_options(app, cli);
  try {
    app.parse(argc, argv);
    cli.world_given = app.count("--world") > 0;
    cli.generate_given = app.count("--generate") > 0;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    app::VehicleConfig config;
    ParamSet params;
    app::declare_all_params(params, config);
    if (!cli.params_file.empty()) params.apply_yaml_file(cli.params_file);
    for (const auto& kv : cli.overrides) params.apply_override(kv);

    if (!cli.merge_dirs.empty()) return run_merge(cli);
    const std::string params_text = file_text_or_empty(cli.params_file);  // as flown
    app::SweepPlan plan = make_plan(cli);
    if (!cli.shard.empty()) {
      const app::ShardSpec shard = app::parse_shard(cli.shard);
      plan.shard = shard.index;
      plan.shards = shard.count;
      if (shard.count > 1 && cli.out_dir.empty()) {
        throw std::invalid_argument("--shard " + cli.shard +
                                    " needs --out DIR (the merge reads it)");
      }
    }
    for (const app::SweepWorld& w : plan.mission_worlds)
      app::check_marker_overrides(params, w.spec);
    // Dozens of missions' state logs would bury the progress lines; warnings still show.
    log::set_level(log::Level::kWarn);
    if (!cli.out_dir.empty()) fs::create_directories(cli.out_dir);
    if (!cli.out_dir.empty() && cli.generate_given) write_generated(plan, cli.out_dir);

    std::map<std::string, const app::SweepWorld*> by_label;
    for (const app::SweepWorld& w : plan.mission_worlds) by_label[w.label] = &w;
    const app::ReplaySettings replay = replay_settings(cli);
    const auto start = std::chrono::steady_clock::now();
    const app::SweepProgress progress = [&](const app::SweepFlight& f, int done, int total) {
      const double elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!cli.quiet) print_progress(f, done, total, elapsed_s);
      if (plan.mission) app::keep_or_drop_artefacts(f, *by_label.at(f.world), cli.out_dir, replay);
    };
    const std::vector<app::SweepFlight> flights = app::run_sweep(plan, config, progress);
    if (plan.mission && !cli.out_dir.empty()) {
      fs::remove(
          app::flights_log_root(cli.out_dir));  // empty: each flight's folder moved or deleted
    }
    const app::SweepCsv csv = app::to_csv(flights, plan.mission);
    const std::string command = command_line(argc, argv);
    if (plan.shards > 1) {
      app::ShardManifest m;
      m.shard = {plan.shard, plan.shards};
      m.plan_flights = app::plan_flights(plan).size();
      for (const app::SweepFlight& f : flights) m.indices.push_back(f.plan_index);
      m.plan = app::plan_fingerprint(plan, params_text, cli.overrides);
      m.mission = plan.mission;
      m.tunnel_world = plan.tunnel_world;
      m.open_world = plan.open_world;
      m.command = plan_command_line(argc, argv);
      write_shard(cli.out_dir, csv, m);
    } else {
      write_reports(cli.out_dir, csv, {plan.mission, plan.tunnel_world, plan.open_world, command});
    }
    const bool all_success = std::all_of(flights.begin(), flights.end(), app::is_success);
    return cli.require_success && !all_success ? kExitFlightFailed : 0;
  } catch (const std::exception& e) {
    std::cerr << "tunnelfly-sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
}
