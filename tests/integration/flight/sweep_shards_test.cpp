// tunnelfly-sweep split into shards and merged gives the files of a single run, byte for byte
// (reference and whole-mission flights, real processes); a flight that throws is a row of the
// results with its error, not a lost sweep.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vehicle/app/sweep/csv_rows.h"
#include "vehicle/app/sweep/sweep_runner.h"
#include "vehicle/app/vehicle_config.h"

namespace {

namespace fs = std::filesystem;

int run_sweep_tool(const std::string& args, std::string* out = nullptr) {
  const char* bin = std::getenv("TUNNELFLY_SWEEP_BIN");
  EXPECT_NE(bin, nullptr) << "TUNNELFLY_SWEEP_BIN is set by ctest";
  FILE* pipe = popen((std::string(bin) + " " + args + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  std::string text;
  while (fgets(buf.data(), buf.size(), pipe)) text += buf.data();
  const int raw = pclose(pipe);
  if (out) *out = text;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tunnelfly_shards_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What differs between any two runs of the same flights, so no merge can match it: the command
// line a report names, and the wall-clock columns of robustness.csv (replan cost, real-time
// factor). Everything the flights decided is compared.
std::string without_run_specifics(const fs::path& rel, const std::string& text) {
  if (rel == "robustness.md") {
    const std::size_t at = text.find("Command: `");
    return at == std::string::npos ? text : text.substr(0, at) + text.substr(text.find('\n', at));
  }
  if (rel != "robustness.csv") return text;
  const auto records = tunnelfly::app::read_csv(text, rel.string());
  std::string kept;
  for (const auto& r : records) {
    for (std::size_t i = 0; i < r.fields.size(); ++i) {
      const std::string& column = records.front().fields[i];
      if (column == "replan_ms_p50" || column == "replan_ms_p99" || column == "realtime_factor") {
        continue;
      }
      kept.append(r.fields[i]).push_back('|');
    }
    kept += "\n";
  }
  return kept;
}

// Every file under `single` exists under `merged` with the same content, and no other file.
void expect_same_tree(const fs::path& single, const fs::path& merged) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(single)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), single);
    ASSERT_TRUE(fs::exists(merged / rel)) << rel << " missing after the merge";
    EXPECT_EQ(without_run_specifics(rel, read(e.path())),
              without_run_specifics(rel, read(merged / rel)))
        << rel << " differs";
  }
  int merged_files = 0;
  for (const auto& e : fs::recursive_directory_iterator(merged))
    merged_files += e.is_regular_file();
  EXPECT_EQ(files, merged_files);
  EXPECT_GE(files, 5);  // flights.csv, summary.csv, summary.md and the plots at least
}

// Flies `plan_args` once whole, once as `shards` shards, merges them and compares the trees.
void expect_merge_is_single_run(const std::string& name, const std::string& plan_args, int shards) {
  const fs::path root = scratch(name);
  std::string out;
  ASSERT_EQ(run_sweep_tool(plan_args + " --quiet --out " + (root / "single").string(), &out), 0)
      << out;
  std::string dirs;
  for (int k = 1; k <= shards; ++k) {
    const fs::path dir = root / ("shard-" + std::to_string(k));
    ASSERT_EQ(run_sweep_tool(plan_args + " --quiet --shard " + std::to_string(k) + "/" +
                                 std::to_string(shards) + " --out " + dir.string(),
                             &out),
              0)
        << out;
    EXPECT_TRUE(fs::exists(dir / "shard.json"));
    dirs.append(" ").append(dir.string());
  }
  ASSERT_EQ(run_sweep_tool("--merge" + dirs + " --out " + (root / "merged").string(), &out), 0)
      << out;
  expect_same_tree(root / "single", root / "merged");
  // The merge refuses an incomplete set, naming what is missing.
  EXPECT_EQ(
      run_sweep_tool(
          "--merge " + (root / "shard-1").string() + " --out " + (root / "partial").string(), &out),
      2);
  EXPECT_NE(out.find("is missing"), std::string::npos) << out;
}

TEST(SweepShards, ReferenceSweepMergedFromThreeShardsIsTheSingleRun) {
  // 8 flights: 3 shards of 3, 3 and 2, each with tunnel and open-air flights.
  expect_merge_is_single_run("reference", "--speeds 0.5,1.5 --seeds 3 --open-seeds 1", 3);
}

TEST(SweepShards, MissionSweepMergedFromTwoShardsIsTheSingleRun) {
  expect_merge_is_single_run("mission", "--mode mission --open-world none --speeds 1.0 --seeds 2",
                             2);
}

TEST(SweepShards, AFlightThatThrowsIsARowWithItsError) {
  tunnelfly::app::VehicleConfig config;
  config.onboard.mapping.rate_hz = -1.0;  // refused when the onboard stack is built
  tunnelfly::app::SweepPlan plan;
  plan.mission = true;
  plan.open_world.clear();
  plan.speeds_mps = {1.0};
  plan.seeds = 2;
  const auto flights = tunnelfly::app::run_sweep(plan, config);
  ASSERT_EQ(flights.size(), 2u);
  for (const auto& f : flights) {
    EXPECT_EQ(f.result.outcome, "error");
    EXPECT_NE(f.error.find("mapping.rate_hz"), std::string::npos) << f.error;
  }
}

}  // namespace
