// Render cost of the simulated RGB-D camera in the `straight` world: depth and grey frames at the
// default 320x240 outside (start pose, facing the entrance) and 1.5 m inside the tunnel, grey with
// and without motion blur, on one row thread and on two (camera.threads, 2 by default: the
// threads:1 rows are the single-thread baseline). "Time" is the wall time per frame, "CPU" the
// calling thread's; run with --benchmark_min_time=... as needed.
#include <benchmark/benchmark.h>

#include "vehicle/sim/sensors/rgbd_camera.h"

namespace tunnelfly::sim {
namespace {

const World& straight_world() {
  static const World world(resolve_world("straight"));
  return world;
}

RigidBodyState pose(bool inside) {
  const World& world = straight_world();
  RigidBodyState s;
  s.p_world_body = inside ? world.axis_point(1.5) : world.spec().start_position;
  s.v_world = Vec3(1.5, 0, 0);  // 1.5 m/s forward (moves the blur sub-frames)
  s.w_body = Vec3(0, 0, 0.5);
  return s;
}

RgbdCameraConfig config(int subframes, int threads) {
  RgbdCameraConfig c;
  c.grey.blur_subframes = subframes;
  c.grey.auto_exposure = 0;
  c.grey.exposure_initial_s = 0.01;
  c.threads = threads;
  return c;
}

void BM_Depth(benchmark::State& state) {
  RgbdCamera camera(straight_world(), config(1, int(state.range(1))), 1);
  const RigidBodyState s = pose(state.range(0) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(camera.render_depth(s, 0.0));
}

void BM_Grey(benchmark::State& state) {
  RgbdCamera camera(straight_world(), config(int(state.range(1)), int(state.range(2))), 1);
  const RigidBodyState s = pose(state.range(0) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(camera.render_grey({s}, 0.0));
}

// A tracked frame: depth and blurred grey of the same instant, as the onboard stack fetches them.
// shared = 0 is the baseline without the grey frame reusing the depth pass's rays: the grey camera
// mounted 1 um off the depth camera, so their rays differ and nothing is shared.
void BM_TrackedFrame(benchmark::State& state) {
  RgbdCameraConfig c = config(3, int(state.range(2)));
  if (state.range(1) == 0) c.grey.mount.x_m += 1e-6;
  RgbdCamera camera(straight_world(), c, 1);
  const RigidBodyState s = pose(state.range(0) != 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(camera.render_depth(s, 0.0));
    benchmark::DoNotOptimize(camera.render_grey({s}, 0.0));
  }
}

void BM_Construct(benchmark::State& state) {
  for (auto _ : state) {
    RgbdCamera camera(straight_world(), config(1, 1), 1);
    benchmark::DoNotOptimize(&camera);
  }
}

// Args: {inside, threads}
BENCHMARK(BM_Depth)
    ->ArgNames({"inside", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond);
// Args: {inside, blur_subframes, threads}
BENCHMARK(BM_Grey)
    ->ArgNames({"inside", "subframes", "threads"})
    ->Args({0, 1, 1})
    ->Args({0, 3, 1})
    ->Args({1, 1, 1})
    ->Args({1, 3, 1})
    ->Args({1, 3, 2})
    ->Unit(benchmark::kMillisecond);
// Args: {inside, shared, threads}
BENCHMARK(BM_TrackedFrame)
    ->ArgNames({"inside", "shared", "threads"})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Args({1, 0, 2})
    ->Args({1, 1, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Construct)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tunnelfly::sim

BENCHMARK_MAIN();
