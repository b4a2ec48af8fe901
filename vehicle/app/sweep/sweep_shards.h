#pragma once
// A sweep split over machines: `--shard k/N` flies every N-th flight of the plan (from the k-th)
// and writes its rows with a manifest (shard.json); `--merge DIR...` checks that the N shards are
// the same plan and cover it exactly once, and puts their rows back in plan order. Reports are
// then made from the merged rows as a single run makes them from its own (sweep_records.h), so a
// merged sweep and a single run write the same files.
#include <cstddef>
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_records.h"
#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

constexpr int kMaxShards = 100000;

struct ShardSpec {
  int index = 1;  // k, 1-based
  int count = 1;  // N
};
// "k/N" with 1 <= k <= N <= kMaxShards; std::invalid_argument naming the text and the limit.
ShardSpec parse_shard(const std::string& text);

// What a shard's manifest says.
struct ShardManifest {
  ShardSpec shard;
  std::size_t plan_flights = 0;      // flights of the whole plan
  std::vector<std::size_t> indices;  // plan index of each row, in row order
  std::string plan;                  // fingerprint: shards of one sweep have the same
  bool mission = false;
  std::string tunnel_world, open_world;  // reference mode's report needs them
  std::string command;                   // the shard's command line
};

std::string manifest_json(const ShardManifest& m);
ShardManifest parse_manifest(const std::string& text, const std::string& source);

// A text that differs when anything that decides the flights differs: mode, worlds (by content),
// speeds, seeds, open-air flights and the parameter overrides (file content and --param values).
// Not the build: shards of one plan flown by different binaries merge (give them the same build).
std::string plan_fingerprint(const SweepPlan& plan, const std::string& params_text,
                             const std::vector<std::string>& overrides);

struct MergedSweep {
  SweepCsv csv;            // rows of every shard, in plan order
  ShardManifest manifest;  // shard 1's, with indices 0..plan_flights-1
};
// Reads DIR/shard.json, DIR/flights.csv and (mission) DIR/robustness.csv of every directory.
// Throws std::invalid_argument naming the directory and what is wrong: a missing or malformed
// file, shards of different plans, a shard given twice or missing, rows that do not match the
// manifest.
MergedSweep merge_shards(const std::vector<std::string>& dirs);

// A file of at most max_bytes; std::invalid_argument naming it when it is missing or larger.
std::string read_bounded_file(const std::string& path, std::size_t max_bytes);

}  // namespace tunnelfly::app
