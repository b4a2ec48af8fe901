#include "vehicle/app/sweep/sweep_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "vehicle/app/mission_flight.h"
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
  if (plan.mission && !plan.open_world.empty()) {
    throw std::invalid_argument("sweep: --mode mission flies tunnels only: give --open-world none");
  }
  if (plan.jobs < 1) {
    throw std::invalid_argument("sweep: --jobs = " + std::to_string(plan.jobs) + " must be >= 1");
  }
}

// Tunnel flights first (speed-major), then the open-air ones.
std::vector<SweepFlight> enumerate(const SweepPlan& plan) {
  std::vector<SweepFlight> flights;
  auto add = [&](const std::string& world, int seeds) {
    for (double v : plan.speeds_mps) {
      for (int s = 1; s <= seeds; ++s) {
        SweepFlight f;
        f.world = world;
        f.speed_mps = v;
        f.seed = static_cast<uint64_t>(s);
        flights.push_back(f);
      }
    }
  };
  add(plan.tunnel_world, plan.seeds);
  if (!plan.open_world.empty()) add(plan.open_world, plan.open_seeds);
  return flights;
}

// Each worker owns its worlds, so no query state is shared between threads.
class WorldCache {
 public:
  const sim::World& get(const std::string& name) {
    auto it = worlds_.find(name);
    if (it == worlds_.end()) {
      it = worlds_.emplace(name, std::make_unique<sim::World>(sim::resolve_world(name))).first;
    }
    return *it->second;
  }

 private:
  std::map<std::string, std::unique_ptr<sim::World>> worlds_;
};

}  // namespace

std::vector<SweepFlight> run_sweep(const SweepPlan& plan, const VehicleConfig& config,
                                   const SweepProgress& progress) {
  validate(plan);
  // Resolve every world once up front so a bad name fails before any flight runs.
  sim::resolve_world(plan.tunnel_world);
  if (!plan.open_world.empty()) sim::resolve_world(plan.open_world);

  std::vector<SweepFlight> flights = enumerate(plan);
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  int done = 0;
  std::exception_ptr first_error;
  auto worker = [&]() {
    WorldCache worlds;
    for (std::size_t i = next++; i < flights.size(); i = next++) {
      SweepFlight& f = flights[i];
      FlightOptions options;
      options.speed_mps = f.speed_mps;
      options.seed = f.seed;
      try {
        if (plan.mission) {
          MissionOptions mission;
          mission.flight = options;
          mission.auto_confirm = true;
          f.result = fly_mission(worlds.get(f.world), config, mission).flight;
        } else {
          f.result = fly_reference(worlds.get(f.world), config, options);
        }
      } catch (...) {
        // Stop handing out flights and rethrow on the calling thread after the join.
        const std::lock_guard<std::mutex> lock(report_mutex);
        if (!first_error) first_error = std::current_exception();
        next = flights.size();
        return;
      }
      const std::lock_guard<std::mutex> lock(report_mutex);
      ++done;
      if (progress) progress(f, done, static_cast<int>(flights.size()));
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
