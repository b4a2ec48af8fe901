// Replanning cost on recorded maps: fly the simulated camera along the reference line of a
// tunnel into the real Mapper; at arc lengths s = 1, 2.5 and 4 m freeze that map and time
// TunnelPlanner::plan() from the reference state there, many times. Prints p50/p99 per stage.
// Usage: replan_bench [repetitions per place]   (default 100)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "tests/integration/perception/reference_camera_flight.h"
#include "vehicle/app/mission_flight.h"
#include "vehicle/planning/tunnel_planner.h"
#include "vehicle/sim/sensors/rgbd_camera.h"

namespace {

using namespace tunnelfly;

struct Samples {
  std::vector<double> center, optimize, minjerk, total, cpu;
};

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void time_plans(planning::TunnelPlanner& planner, const RigidBodyState& at, double D,
                const mapping::DistanceField& field, int reps, Samples* out, int* failures) {
  FlatState start;
  start.p = at.p_world_body;
  start.v = at.v_world;
  for (int i = 0; i < reps; ++i) {
    const double c0 = thread_cpu_ms();
    const planning::PlanResult r = planner.plan(start, 1.0, D, field);
    out->cpu.push_back(thread_cpu_ms() - c0);
    if (!r.ok()) ++*failures;
    out->center.push_back(r.timings.center_line_s * 1e3);
    out->optimize.push_back(r.timings.optimization_s * 1e3);
    out->minjerk.push_back(r.timings.min_jerk_s * 1e3);
    out->total.push_back(r.timings.total_s * 1e3);
  }
}

void bench_world(const std::string& name, int reps) {
  const app::VehicleConfig config = perception_testing::default_vehicle_config();
  const sim::World world(sim::resolve_world(name));
  sim::RgbdCamera camera(world, config.camera, 1);
  mapping::Mapper mapper(config.onboard.mapping);
  planning::TunnelPlanner planner(app::planner_on_map(config.onboard.planner, config.onboard.mapping));
  const auto states = perception_testing::reference_body_states(world, 1.0, config.reference, 30.0);
  std::vector<double> places = {1.0, 2.5, 4.0};
  Samples samples;
  int failures = 0, plans = 0;
  for (const RigidBodyState& s : states) {
    mapper.insert(camera.render_depth(s, s.t_s), s.p_world_body, s.q_world_body);
    const sim::SectionQuery q = world.section(s.p_world_body);
    if (!places.empty() && q.inside && q.s >= places.front()) {
      places.erase(places.begin());
      time_plans(planner, s, world.spec().size_m, mapper.distance_field(), reps, &samples, &failures);
      plans += reps;
    }
  }
  std::printf("%-9s %4d plans (%d failed)  wall ms p50/p99: centre line %.2f/%.2f  optimise "
              "%.2f/%.2f  mini-jerk %.3f/%.3f  total %.2f/%.2f   thread-CPU total %.2f/%.2f\n",
              name.c_str(), plans, failures, pct(samples.center, 0.5), pct(samples.center, 0.99),
              pct(samples.optimize, 0.5), pct(samples.optimize, 0.99), pct(samples.minjerk, 0.5),
              pct(samples.minjerk, 0.99), pct(samples.total, 0.5), pct(samples.total, 0.99),
              pct(samples.cpu, 0.5), pct(samples.cpu, 0.99));
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  for (const char* w : {"straight", "curved_2", "vent_1"}) bench_world(w, reps);
  return 0;
}
