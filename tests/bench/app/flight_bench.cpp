// Prints the real-time factor of whole flights. Usage: flight_bench [reference|mission|vio|all]
// [runs] Real-time factor = simulated seconds / wall seconds of the whole flight loop (median of
// runs). "mission" flies it on the truth stand-in (deploy/params/truth_stand_in.yaml: the cost of
// everything but the estimator); "vio" on the visual-inertial odometry (the default estimator),
// and also prints the VIO's cost per tracked frame: front end (KLT) and back end (sliding window).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "common/log/log.h"
#include "vehicle/app/mission_flight.h"
#include "vehicle/app/reference_flight.h"
#include "vehicle/app/vehicle_config.h"

namespace {

using namespace tunnelfly;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void bench_reference(const std::string& world_name, double speed, int runs) {
  app::VehicleConfig config;
  ParamSet params;
  app::declare_all_params(params, config);
  const sim::World world(sim::resolve_world(world_name));
  std::vector<double> rtf, cpu_rtf;
  for (int i = 0; i < runs; ++i) {
    app::FlightOptions o;
    o.speed_mps = speed;
    o.seed = static_cast<uint64_t>(i + 1);
    const double c0 = cpu_seconds();
    const app::FlightResult r = app::fly_reference(world, config, o);
    rtf.push_back(r.realtime_factor);
    cpu_rtf.push_back(r.duration_s / std::max(1e-9, cpu_seconds() - c0));
  }
  std::printf(
      "reference %-9s %.1f m/s: realtime_factor median %.1fx (wall), %.1fx (cpu), %d runs\n",
      world_name.c_str(), speed, median(rtf), median(cpu_rtf), runs);
}

void bench_mission(const std::string& world_name, double speed, int runs,
                   const std::vector<std::string>& overrides = {}) {
  app::VehicleConfig config;
  ParamSet params;
  app::declare_all_params(params, config);
  for (const std::string& kv : overrides) params.apply_override(kv);
  const sim::World world(sim::resolve_world(world_name));
  std::vector<double> rtf, cpu_rtf;
  std::map<std::string, double> modules;
  double sim_total = 0.0;
  std::string outcome;
  for (int i = 0; i < runs; ++i) {
    app::MissionOptions o;
    o.flight.speed_mps = speed;
    o.flight.seed = static_cast<uint64_t>(i + 1);
    o.auto_confirm = true;
    const double c0 = cpu_seconds();
    const app::MissionResult r = app::fly_mission(world, config, o);
    rtf.push_back(r.flight.realtime_factor);
    cpu_rtf.push_back(r.flight.duration_s / std::max(1e-9, cpu_seconds() - c0));
    for (const auto& [k, v] : r.module_wall_s) modules[k] += v;
    sim_total += r.flight.duration_s;
    outcome += r.flight.outcome + " ";
  }
  std::printf(
      "mission   %-9s %.1f m/s: realtime_factor median %.2fx (wall), %.2fx (cpu), outcomes: %s\n",
      world_name.c_str(), speed, median(rtf), median(cpu_rtf), outcome.c_str());
  for (const auto& [k, v] : modules) {
    const char* what = k == "mapping_cpu"           ? "CPU (mapping thread)"
                       : k == "mapping_worker_wall" ? "wall (mapping thread)"
                                                    : "wall (main thread)";
    std::printf("    %-22s %7.3f s %s per simulated s\n", k.c_str(), v / sim_total, what);
  }
  if (config.onboard.feature_rate_hz <= 0.0) return;
  // One tracked frame per feature period over the whole flight.
  const double frames = sim_total * config.onboard.feature_rate_hz;
  const double front = modules["feature_tracking"] / frames * 1e3;
  const double back = modules["estimator_frames"] / frames * 1e3;
  std::printf("    per tracked frame: front end %.2f ms + back end %.2f ms = %.2f ms\n", front,
              back, front + back);
}

const std::vector<std::string> kVioPreset = {"estimator.truth_stand_in=0", "run.feature_rate_hz=15",
                                             "camera.grey.width=320", "camera.grey.height=240"};

}  // namespace

int main(int argc, char** argv) {
  tunnelfly::log::set_level(tunnelfly::log::Level::kWarn);
  const std::string what = argc > 1 ? argv[1] : "all";
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  if (what == "reference" || what == "all") {
    bench_reference("straight", 1.0, runs);
    bench_reference("vent_1", 1.0, runs);
    bench_reference("open", 1.0, runs);
  }
  if (what == "mission" || what == "all") {
    for (const char* world : {"straight", "curved_2", "vent_1"}) {
      bench_mission(world, 1.0, runs, {"estimator.truth_stand_in=1"});
    }
  }
  if (what == "vio" || what == "all") {
    for (const char* world : {"straight", "curved_2", "vent_1"}) {
      bench_mission(world, 1.0, runs, kVioPreset);
    }
  }
  return 0;
}
