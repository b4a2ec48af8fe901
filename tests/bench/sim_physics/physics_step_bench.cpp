// Cost of one 1 ms RK4 physics step with the confined-space aerodynamics on.
#include <benchmark/benchmark.h>

#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

void run_steps(benchmark::State& bench, const World* world, const Vec3& p0, const Vec3& v0) {
  const QuadrotorParams p;
  QuadrotorSim sim(p, AeroParams{}, world, 1);
  RigidBodyState s0;
  s0.p_world_body = p0;
  s0.v_world = v0;
  const double w = hover_rotor_speed(p);
  const MotorCommand cmd{{w, w, w, w}};
  int n = 0;
  for (auto _ : bench) {
    if (n++ % 200 == 0) sim.reset(s0);  // 0.2 s of open-loop flight, then back to the start
    sim.step(0.001, cmd);
    benchmark::DoNotOptimize(sim.state());
  }
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["realtime_x"] =
      benchmark::Counter(bench.iterations() * 0.001, benchmark::Counter::kIsRate);
}

void BM_StepNoWorld(benchmark::State& bench) {
  run_steps(bench, nullptr, Vec3(0, 0, 5), Vec3(1, 0, 0));
}

void BM_StepStraightAxis(benchmark::State& bench) {
  static const World straight(resolve_world("straight"));
  run_steps(bench, &straight, Vec3(2.0, 0.0, 0.5), Vec3(1, 0, 0));
}

// 8 cm off the axis: the contact broad phase no longer rules contacts out, so every RK4 stage
// checks all sample points.
void BM_StepStraightNearWall(benchmark::State& bench) {
  static const World straight(resolve_world("straight"));
  run_steps(bench, &straight, Vec3(2.0, 0.12, 0.5), Vec3(1, 0, 0));
}

void BM_StepVentPipe(benchmark::State& bench) {
  static const World vent(resolve_world("vent_1"));
  run_steps(bench, &vent, vent.axis_point(2.5), Vec3(1, 0, 0));
}

BENCHMARK(BM_StepNoWorld);
BENCHMARK(BM_StepStraightAxis);
BENCHMARK(BM_StepStraightNearWall);
BENCHMARK(BM_StepVentPipe);

}  // namespace
}  // namespace tunnelfly::sim

BENCHMARK_MAIN();
