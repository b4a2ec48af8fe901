#include "vehicle/app/sweep/flight_artefacts.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "vehicle/app/summary.h"
#include "vehicle/app/sweep/robustness_report.h"
#include "vehicle/app/sweep/speed_list.h"

namespace tunnelfly::app {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out || !(out << text)) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// Single quotes keep every character but the quote itself, which becomes '\''.
std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string failure_folder(const SweepFlight& f) { return "failures/" + flight_id(f); }

std::string flights_log_root(const std::string& out_dir) { return out_dir + "/flights"; }

std::string replay_script(const SweepFlight& f, const ReplaySettings& replay) {
  std::vector<std::string> words = {shell_quote(replay.vehicle_binary),
                                    "--world",
                                    "world.yaml",
                                    "--speed",
                                    speed_text(f.speed_mps),
                                    "--seed",
                                    std::to_string(f.seed),
                                    "--auto-confirm",
                                    "--no-dds",
                                    "--log-dir",
                                    "."};
  for (const std::string& arg : replay.param_args) words.push_back(shell_quote(arg));
  std::string command;
  for (const std::string& w : words) command += w + " ";
  return "#!/bin/sh\n# Re-flies " + flight_id(f) + " (" + f.result.outcome +
         ") exactly: the flight is a function of world, speed, seed and parameters.\n" +
         "cd \"$(dirname \"$0\")\" && exec " + command + "\"$@\"\n";
}

void keep_or_drop_artefacts(const SweepFlight& f, const SweepWorld& world,
                            const std::string& out_dir, const ReplaySettings& replay) {
  if (f.log_dir.empty()) return;
  if (is_success(f)) {
    fs::remove_all(f.log_dir);
    return;
  }
  const fs::path kept = fs::path(out_dir) / failure_folder(f);
  fs::create_directories(kept.parent_path());
  fs::remove_all(kept);  // a folder of an earlier sweep into the same --out
  fs::rename(f.log_dir, kept);
  write_file(kept / "world.yaml", world.yaml);
  // As tunnelfly-vehicle writes it (the world's own name), so a replay's summary.json compares.
  write_file(kept / "summary.json",
             mission_summary_json(world.spec.name, mission_options(f), f.mission) + "\n");
  write_file(kept / "replay.sh", replay_script(f, replay));
  fs::permissions(kept / "replay.sh",
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

}  // namespace tunnelfly::app
