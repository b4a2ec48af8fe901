// Cost of FeatureTracker::track() per grey frame on the simulator's straight tunnel flown at
// 1 m/s, at 640x480 (the camera's native grey size) and 320x240, with the default VINS-Mono-style
// settings (150 features, KLT 21 px x 3 levels, forward-backward check, CLAHE) and with
// downscale 2. Frames are rendered once and played forward and back so features stay tracked.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "vehicle/estimation/feature_tracker.h"
#include "vehicle/sim/sensors/rgbd_camera.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::estimation {
namespace {

constexpr int kFrames = 30;  // 1 s at 30 Hz

std::vector<GreyFrame> render_flight(int width, int height) {
  const sim::World world(sim::resolve_world("straight"));
  sim::RgbdCameraConfig config;
  config.grey.image.width = width;
  config.grey.image.height = height;
  config.threads = 2;
  sim::RgbdCamera camera(world, config, 3);
  std::vector<GreyFrame> frames;
  for (int i = -8; i < kFrames; ++i) {  // the first 8 settle auto exposure
    const double t_s = i / 30.0;
    RigidBodyState state;
    state.t_s = t_s;
    state.p_world_body = world.axis_point(0.8 + std::max(0.0, t_s));
    state.v_world = Vec3(i < 0 ? 0.0 : 1.0, 0.0, 0.0);
    GreyFrame grey = camera.render_grey(std::vector<RigidBodyState>{state}, t_s);
    if (i >= 0) frames.push_back(std::move(grey));
  }
  return frames;
}

const std::vector<GreyFrame>& flight(int width) {
  static const std::vector<GreyFrame> vga = render_flight(640, 480);
  static const std::vector<GreyFrame> qvga = render_flight(320, 240);
  return width == 640 ? vga : qvga;
}

void BM_Track(benchmark::State& state) {
  const std::vector<GreyFrame>& frames = flight(static_cast<int>(state.range(0)));
  FeatureTrackerConfig config;
  config.downscale = static_cast<int>(state.range(1));
  FeatureTracker tracker(config);
  GreyFrame frame;
  long n = 0;
  double tracked_sum = 0.0;
  for (auto _ : state) {
    // Forward and back through the flight: index 0 1 .. 29 28 .. 1 0 1 ...
    const long period = 2 * (kFrames - 1);
    const long k = n % period;
    const GreyFrame& source = frames[static_cast<size_t>(k < kFrames ? k : period - k)];
    frame.intrinsics = source.intrinsics;
    frame.pixels = source.pixels;
    frame.t_s = n / 30.0;
    const FeatureTrackResult r = tracker.track(frame);
    tracked_sum += r.tracked;
    ++n;
    benchmark::DoNotOptimize(r);
  }
  state.counters["tracked"] = tracked_sum / static_cast<double>(n);
}
BENCHMARK(BM_Track)
    ->Args({640, 1})
    ->Args({320, 1})
    ->Args({640, 2})
    ->ArgNames({"width", "downscale"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tunnelfly::estimation

BENCHMARK_MAIN();
