#include "vehicle/app/sweep/sweep_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "vehicle/app/sweep/speed_list.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

void validate(const SweepPlan& plan) {
  if (plan.speeds_mps.empty()) throw std::invalid_argument("sweep: no speeds given");
  if (plan.seeds < 1) {
    throw std::invalid_argument("sweep: --seeds = " + std::to_string(plan.seeds) + " must be >= 1");
  }
  if (plan.open_seeds < 0) {
    throw std::invalid_argument("sweep: --open-seeds = " + std::to_string(plan.open_seeds) +
                                " must be >= 0");
  }
  if (plan.seed_offset < 0) {
    throw std::invalid_argument("sweep: --seed-offset = " + std::to_string(plan.seed_offset) +
                                " must be >= 0");
  }
  if (plan.mission && !plan.open_world.empty()) {
    throw std::invalid_argument("sweep: --mode mission flies tunnels only: give --open-world none");
  }
  if (plan.jobs < 1) {
    throw std::invalid_argument("sweep: --jobs = " + std::to_string(plan.jobs) + " must be >= 1");
  }
  if (plan.shards < 1 || plan.shard < 1 || plan.shard > plan.shards) {
    throw std::invalid_argument("sweep: --shard " + std::to_string(plan.shard) + "/" +
                                std::to_string(plan.shards) + ": must be k/N with 1 <= k <= N");
  }
}

const char* section_name(sim::CrossSection s) {
  return s == sim::CrossSection::kSquare   ? "square"
         : s == sim::CrossSection::kCircle ? "circle"
                                           : "none";
}

// Reference mode: tunnel flights first (speed-major), then the open-air ones. Mission mode: per
// world (in the given order), speed-major.
std::vector<SweepFlight> enumerate(const SweepPlan& plan) {
  std::vector<SweepFlight> flights;
  auto add = [&](const std::string& world, int seeds, const sim::WorldSpec* spec) {
    for (double v : plan.speeds_mps) {
      for (int s = 1; s <= seeds; ++s) {
        SweepFlight f;
        f.world = world;
        f.speed_mps = v;
        f.seed = static_cast<uint64_t>(plan.seed_offset + s);
        if (spec) {
          f.section = section_name(spec->cross_section);
          f.size_m = spec->size_m;
        }
        flights.push_back(f);
      }
    }
  };
  if (plan.mission) {
    for (const SweepWorld& w : plan.mission_worlds) add(w.label, plan.seeds, &w.spec);
  } else {
    add(plan.tunnel_world, plan.seeds, nullptr);
    if (!plan.open_world.empty()) add(plan.open_world, plan.open_seeds, nullptr);
  }
  for (std::size_t i = 0; i < flights.size(); ++i) flights[i].plan_index = i;
  return flights;
}

std::vector<SweepFlight> shard_of(std::vector<SweepFlight> all, const SweepPlan& plan) {
  std::vector<SweepFlight> mine;
  for (SweepFlight& f : all) {
    if (static_cast<int>(f.plan_index % plan.shards) == plan.shard - 1)
      mine.push_back(std::move(f));
  }
  return mine;
}

SweepPlan resolved(const SweepPlan& plan_in) {
  SweepPlan plan = plan_in;
  if (plan.mission && plan.mission_worlds.empty()) {
    plan.mission_worlds.push_back(named_world(plan.tunnel_world));
  }
  return plan;
}

// Each worker owns its worlds, so no query state is shared between threads. A mission world is
// built from its kept spec (the text flown), any other name is resolved.
class WorldCache {
 public:
  explicit WorldCache(const std::vector<SweepWorld>& known) : known_(known) {}
  const sim::World& get(const std::string& label) {
    auto it = worlds_.find(label);
    if (it == worlds_.end()) it = worlds_.emplace(label, make(label)).first;
    return *it->second;
  }

 private:
  std::unique_ptr<sim::World> make(const std::string& label) const {
    for (const SweepWorld& w : known_) {
      if (w.label == label) return std::make_unique<sim::World>(w.spec);
    }
    return std::make_unique<sim::World>(sim::resolve_world(label));
  }
  const std::vector<SweepWorld>& known_;
  std::map<std::string, std::unique_ptr<sim::World>> worlds_;
};

void fly(const SweepPlan& plan, const VehicleConfig& config, WorldCache& worlds, SweepFlight& f) {
  if (!plan.mission) {
    FlightOptions options;
    options.speed_mps = f.speed_mps;
    options.seed = f.seed;
    f.result = fly_reference(worlds.get(f.world), config, options);
    return;
  }
  if (!plan.log_root.empty()) {
    f.log_dir = plan.log_root + "/" + flight_id(f);
    std::filesystem::create_directories(f.log_dir);
  }
  f.mission = fly_mission(worlds.get(f.world), config, mission_options(f));
  f.result = f.mission.flight;
}

// A flight that throws is the system failing on that input: its row says so and the sweep goes on.
void fly_or_record_error(const SweepPlan& plan, const VehicleConfig& config, WorldCache& worlds,
                         SweepFlight& f) {
  try {
    fly(plan, config, worlds, f);
  } catch (const std::exception& e) {
    constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
    f.result = FlightResult{};
    f.result.outcome = "error";
    f.result.rmse = {kNone, kNone, kNone, 0};
    f.result.max_lateral_error_m = f.result.min_clearance_m = f.result.duration_s = kNone;
    f.mission = MissionResult{};
    f.mission.flight = f.result;
    f.error = e.what();
  }
}

}  // namespace

std::string flight_id(const SweepFlight& f) {
  return f.world + "_v" + speed_text(f.speed_mps) + "_s" + std::to_string(f.seed);
}

MissionOptions mission_options(const SweepFlight& f) {
  MissionOptions mission;
  mission.flight.speed_mps = f.speed_mps;
  mission.flight.seed = f.seed;
  mission.flight.log_dir = f.log_dir;
  mission.auto_confirm = true;
  return mission;
}

std::vector<SweepFlight> plan_flights(const SweepPlan& plan) { return enumerate(resolved(plan)); }

std::vector<SweepFlight> run_sweep(const SweepPlan& plan_in, const VehicleConfig& config,
                                   const SweepProgress& progress) {
  validate(plan_in);
  const SweepPlan plan = resolved(plan_in);
  // Resolve every world once up front so a bad name fails before any flight runs.
  if (!plan.mission) sim::resolve_world(plan.tunnel_world);
  if (!plan.open_world.empty()) sim::resolve_world(plan.open_world);

  std::vector<SweepFlight> flights = shard_of(enumerate(plan), plan);
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  int done = 0;
  std::exception_ptr first_error;
  auto worker = [&]() {
    WorldCache worlds(plan.mission_worlds);
    for (std::size_t i = next++; i < flights.size(); i = next++) {
      try {
        fly_or_record_error(plan, config, worlds, flights[i]);
        const std::lock_guard<std::mutex> lock(report_mutex);
        ++done;
        if (progress) progress(flights[i], done, static_cast<int>(flights.size()));
      } catch (...) {
        // Stop handing out flights and rethrow on the calling thread after the join.
        const std::lock_guard<std::mutex> lock(report_mutex);
        if (!first_error) first_error = std::current_exception();
        next = flights.size();
        return;
      }
    }
  };
  const int threads = std::min<int>(plan.jobs, static_cast<int>(flights.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return flights;
}

}  // namespace tunnelfly::app
