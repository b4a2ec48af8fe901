#include "vehicle/app/sweep/sweep_shards.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/text/number_format.h"

namespace tunnelfly::app {
namespace {

constexpr std::size_t kMaxManifestBytes = 64u << 20;  // indices of 10^6 flights fit easily
constexpr std::size_t kMaxCsvBytes = 1u << 30;
constexpr long long kMaxPlanFlights = 1000000;  // CsvLimits::max_records: a sweep of 10^6 flights

// A whole number of the manifest within [lo, hi] (read as a 64-bit integer: no silent truncation).
long long bounded(const nlohmann::json& j, const char* key, long long lo, long long hi,
                  const std::string& source) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
    throw std::invalid_argument(source + ": " + key + " = " + v.dump() +
                                " is not a whole number in " + std::to_string(lo) + ".." +
                                std::to_string(hi));
  }
  return v.get<long long>();
}

int whole_in(const std::string& text, const std::string& what, int lo, int hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = std::string::npos;
  }
  if (text.empty() || used != text.size() || v < lo || v > hi) {
    throw std::invalid_argument("--shard '" + what + "': " + text + " must be a whole number in " +
                                std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

// FNV-1a: a stable digest of world and parameter texts for the fingerprint (not a security
// measure: the shards are the operator's own files).
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << v;
  return s.str();
}

struct ShardFiles {
  std::string dir;
  ShardManifest manifest;
  std::vector<CsvRecord> flights, robustness;
};

ShardFiles read_shard(const std::string& dir) {
  ShardFiles s;
  s.dir = dir;
  s.manifest = parse_manifest(read_bounded_file(dir + "/shard.json", kMaxManifestBytes),
                              dir + "/shard.json");
  s.flights = read_csv(read_bounded_file(dir + "/flights.csv", kMaxCsvBytes), dir + "/flights.csv");
  if (s.manifest.mission) {
    s.robustness =
        read_csv(read_bounded_file(dir + "/robustness.csv", kMaxCsvBytes), dir + "/robustness.csv");
  }
  const std::size_t rows = s.manifest.indices.size();
  if (s.flights.size() != rows + 1) {
    throw std::invalid_argument(dir + ": shard.json lists " + std::to_string(rows) +
                                " flights, flights.csv holds " +
                                std::to_string(s.flights.size() - 1));
  }
  if (s.manifest.mission && s.robustness.size() != rows + 1) {
    throw std::invalid_argument(dir + ": shard.json lists " + std::to_string(rows) +
                                " flights, robustness.csv holds " +
                                std::to_string(s.robustness.size() - 1));
  }
  return s;
}

void check_same_plan(const ShardFiles& a, const ShardFiles& b) {
  const ShardManifest &x = a.manifest, &y = b.manifest;
  if (x.plan != y.plan || x.shard.count != y.shard.count || x.plan_flights != y.plan_flights ||
      x.mission != y.mission || a.flights.front().text != b.flights.front().text) {
    throw std::invalid_argument(b.dir + " is a shard of another sweep than " + a.dir +
                                " (plan, shard count or file format differ)");
  }
}

std::string join_rows(const std::vector<const CsvRecord*>& rows, const CsvRecord& header) {
  std::string text = header.text + "\n";
  for (const CsvRecord* r : rows) text += r->text + "\n";
  return text;
}

}  // namespace

ShardSpec parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) {
    throw std::invalid_argument("--shard '" + text + "': must be k/N (e.g. 3/8)");
  }
  ShardSpec s;
  s.count = whole_in(text.substr(slash + 1), text, 1, kMaxShards);
  s.index = whole_in(text.substr(0, slash), text, 1, s.count);
  return s;
}

std::string manifest_json(const ShardManifest& m) {
  nlohmann::ordered_json j;
  j["format"] = "tunnelfly-sweep shard 1";
  j["shard"] = m.shard.index;
  j["shards"] = m.shard.count;
  j["plan_flights"] = m.plan_flights;
  j["plan"] = m.plan;
  j["mission"] = m.mission;
  j["tunnel_world"] = m.tunnel_world;
  j["open_world"] = m.open_world;
  j["command"] = m.command;
  j["indices"] = m.indices;
  return j.dump(1) + "\n";
}

ShardManifest parse_manifest(const std::string& text, const std::string& source) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (j.is_discarded() || !j.is_object() || format == j.end() ||
      *format != "tunnelfly-sweep shard 1") {
    throw std::invalid_argument(source + ": not a tunnelfly-sweep shard manifest");
  }
  ShardManifest m;
  try {
    m.shard.count = static_cast<int>(bounded(j, "shards", 1, kMaxShards, source));
    m.shard.index = static_cast<int>(bounded(j, "shard", 1, m.shard.count, source));
    m.plan_flights =
        static_cast<std::size_t>(bounded(j, "plan_flights", 0, kMaxPlanFlights, source));
    m.plan = j.at("plan").get<std::string>();
    m.mission = j.at("mission").get<bool>();
    m.tunnel_world = j.at("tunnel_world").get<std::string>();
    m.open_world = j.at("open_world").get<std::string>();
    m.command = j.at("command").get<std::string>();
    m.indices = j.at("indices").get<std::vector<std::size_t>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (m.indices.size() > m.plan_flights) {
    throw std::invalid_argument(source + ": " + std::to_string(m.indices.size()) +
                                " flights listed, the plan has " + std::to_string(m.plan_flights));
  }
  for (std::size_t i : m.indices) {
    if (i >= m.plan_flights || static_cast<int>(i % m.shard.count) != m.shard.index - 1) {
      throw std::invalid_argument(source + ": plan index " + std::to_string(i) +
                                  " is not one of this shard's");
    }
  }
  return m;
}

std::string plan_fingerprint(const SweepPlan& plan, const std::string& params_text,
                             const std::vector<std::string>& overrides) {
  std::ostringstream s;
  s << (plan.mission ? "mission" : "reference") << " tunnel=" << plan.tunnel_world
    << " open=" << plan.open_world << " seeds=" << plan.seeds << " open_seeds=" << plan.open_seeds
    << " seed_offset=" << plan.seed_offset << " speeds=";
  for (double v : plan.speeds_mps) s << text::format_number("%.6f", v) << ';';
  s << " worlds=";
  for (const SweepWorld& w : plan.mission_worlds) s << w.label << ':' << hex(fnv1a(w.yaml)) << ';';
  for (const std::string& name : {plan.tunnel_world, plan.open_world}) {
    if (!plan.mission && !name.empty())
      s << name << ':' << hex(fnv1a(named_world(name).yaml)) << ';';
  }
  s << " params=" << hex(fnv1a(params_text)) << " overrides=";
  for (const std::string& kv : overrides) s << kv << ';';
  return s.str();
}

MergedSweep merge_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw std::invalid_argument("--merge: no shard directories given");
  std::vector<ShardFiles> shards;
  for (const std::string& d : dirs) shards.push_back(read_shard(d));
  std::map<int, const ShardFiles*> by_index;
  for (const ShardFiles& s : shards) {
    check_same_plan(shards.front(), s);
    if (!by_index.emplace(s.manifest.shard.index, &s).second) {
      throw std::invalid_argument(s.dir + ": shard " + std::to_string(s.manifest.shard.index) +
                                  " is given twice");
    }
  }
  for (int k = 1; k <= shards.front().manifest.shard.count; ++k) {
    if (!by_index.count(k)) {
      throw std::invalid_argument("--merge: shard " + std::to_string(k) + " of " +
                                  std::to_string(shards.front().manifest.shard.count) +
                                  " is missing");
    }
  }
  const ShardManifest& first = by_index.at(1)->manifest;  // its command names the plan
  std::size_t listed = 0;
  for (const ShardFiles& s : shards) listed += s.manifest.indices.size();
  if (listed != first.plan_flights) {
    throw std::invalid_argument("--merge: the shards list " + std::to_string(listed) +
                                " flights, the plan has " + std::to_string(first.plan_flights));
  }
  std::vector<const CsvRecord*> flights(first.plan_flights, nullptr), more(first.plan_flights);
  for (const ShardFiles& s : shards) {
    for (std::size_t r = 0; r < s.manifest.indices.size(); ++r) {
      const std::size_t i = s.manifest.indices[r];
      if (flights[i] != nullptr) {
        throw std::invalid_argument(s.dir + ": plan index " + std::to_string(i) + " twice");
      }
      flights[i] = &s.flights[r + 1];
      if (first.mission) more[i] = &s.robustness[r + 1];
    }
  }
  for (std::size_t i = 0; i < flights.size(); ++i) {
    if (flights[i] == nullptr) {
      throw std::invalid_argument("--merge: plan flight " + std::to_string(i) + " is in no shard");
    }
  }
  MergedSweep merged;
  merged.manifest = first;
  merged.manifest.indices.clear();
  for (std::size_t i = 0; i < first.plan_flights; ++i) merged.manifest.indices.push_back(i);
  merged.csv.flights = join_rows(flights, shards.front().flights.front());
  if (first.mission) merged.csv.robustness = join_rows(more, shards.front().robustness.front());
  return merged;
}

std::string read_bounded_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw std::invalid_argument(path + ": cannot read (" + ec.message() + ")");
  if (size > max_bytes) {
    throw std::invalid_argument(path + ": " + std::to_string(size) + " bytes, over the limit of " +
                                std::to_string(max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size))) {
    throw std::invalid_argument(path + ": cannot read");
  }
  return text;
}

}  // namespace tunnelfly::app
