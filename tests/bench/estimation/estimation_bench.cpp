// Entrance localisation costs per 640x480 grey + 320x240 depth frame, on the synthetic entrance of
// the unit tests: detection, depth registration, lifting the four markers, a whole add_frames and
// estimate() over a full 60-frame window.
#include <benchmark/benchmark.h>

#include "tests/unit/estimation/synthetic_entrance.h"
#include "vehicle/estimation/entrance_localizer.h"
#include "vehicle/estimation/marker_lifter.h"

namespace tunnelfly::estimation {
namespace {

struct Frames {
  testing::CameraRig rig = testing::default_rig();
  testing::EntranceFace face;
  testing::BodyPose pose;
  GreyFrame grey;
  DepthFrame depth;
  explicit Frames(double distance_m) {
    pose = testing::pose_facing(face, distance_m, 0.05, 0.0, 0.02, 0.0);
    grey = testing::render_grey(face, rig, pose, 2.0, 1);
    depth = testing::render_depth(face, rig, pose, 0.0025, 2);
  }
};

void BM_DetectMarkers(benchmark::State& state) {
  const Frames f(state.range(0) / 10.0);
  const MarkerDetector detector(EntranceLocalizerConfig{}.detector);
  size_t found = 0;
  for (auto _ : state) {
    const auto detections = detector.detect(f.grey);
    found = detections.size();
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["markers"] = static_cast<double>(found);
}
BENCHMARK(BM_DetectMarkers)->Arg(12)->Arg(25)->Unit(benchmark::kMillisecond);

void BM_RegisterDepth(benchmark::State& state) {
  const Frames f(1.5);
  const MarkerLiftConfig config;
  for (auto _ : state) {
    const RegisteredDepth r = register_depth(f.depth, f.rig.grey_k, f.rig.grey_ext, config);
    benchmark::DoNotOptimize(r.p_grey.data());
  }
}
BENCHMARK(BM_RegisterDepth)->Unit(benchmark::kMillisecond);

// Registration plus the local plane and ray intersections of all four markers: the lift per frame.
void BM_LiftFrame(benchmark::State& state) {
  const Frames f(state.range(0) / 10.0);
  const EntranceLocalizerConfig config;
  const auto detections = MarkerDetector(config.detector).detect(f.grey);
  int lifted = 0;
  for (auto _ : state) {
    const RegisteredDepth r = register_depth(f.depth, f.rig.grey_k, f.rig.grey_ext, config.lift);
    lifted = 0;
    for (const auto& d : detections) {
      lifted += lift_marker(d.corners_px, r, f.rig.grey_k, config.lift).ok ? 1 : 0;
    }
  }
  state.counters["lifted"] = lifted;
}
BENCHMARK(BM_LiftFrame)->Arg(12)->Arg(25)->Unit(benchmark::kMillisecond);

void BM_AddFrames(benchmark::State& state) {
  const Frames f(1.5);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  for (auto _ : state)
    localizer.add_frames(f.grey, f.depth, f.pose.p_world_body, f.pose.q_world_body);
}
BENCHMARK(BM_AddFrames)->Unit(benchmark::kMillisecond);

void BM_EstimateFullWindow(benchmark::State& state) {
  const Frames f(1.5);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  for (int i = 0; i < localizer.config().max_frames; ++i) {
    localizer.add_frames(f.grey, f.depth, f.pose.p_world_body, f.pose.q_world_body);
  }
  for (auto _ : state) benchmark::DoNotOptimize(localizer.estimate().valid);
}
BENCHMARK(BM_EstimateFullWindow)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tunnelfly::estimation

BENCHMARK_MAIN();
