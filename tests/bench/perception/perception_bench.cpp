// Perception figures (docs/perception.md) on the `straight` world, vehicle defaults, the reference line at
// 1 m/s sampled at 30 Hz (true pose, level, yaw along the velocity):
//   depth render 320x240 and grey render 640x480 (blur_subframes = default and 1) per frame,
//   Mapper::insert (lift, filter, OctoMap, EDF) per frame over the whole flight,
//   marker detection (MarkerDetector::detect, EntranceLocalizer::add_frames) on the approach
//   frames, the compressed full map after the whole flight (zstd bytes, occupied voxels).
// A plain binary (p50/p99 need the distribution). CPU = process CPU time (all threads), the honest
// figure on a shared machine; wall includes other processes' slices.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "tests/integration/perception/reference_camera_flight.h"
#include "vehicle/estimation/entrance_localizer.h"
#include "vehicle/sim/sensors/pose_sampling.h"
#include "vehicle/sim/sensors/rgbd_camera.h"

namespace tunnelfly::perception_testing {
namespace {

using Clock = std::chrono::steady_clock;

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / v.size();
}

struct Samples {
  std::vector<double> cpu_ms, wall_ms;
};

// Times one call: process CPU and wall [ms].
void time_call(Samples* samples, const std::function<void()>& call) {
  const double cpu0 = cpu_ms();
  const Clock::time_point wall0 = Clock::now();
  call();
  samples->wall_ms.push_back(
      std::chrono::duration<double, std::milli>(Clock::now() - wall0).count());
  samples->cpu_ms.push_back(cpu_ms() - cpu0);
}

void print_row(const char* name, const Samples& s) {
  std::printf("%-38s n=%4zu  cpu p50 %7.2f p99 %7.2f mean %7.2f ms | wall p50 %7.2f p99 %7.2f ms\n",
              name, s.cpu_ms.size(), pct(s.cpu_ms, 0.5), pct(s.cpu_ms, 0.99), mean(s.cpu_ms),
              pct(s.wall_ms, 0.5), pct(s.wall_ms, 0.99));
}

estimation::EntranceLocalizerConfig entrance_config(const app::VehicleConfig& config,
                                                    const sim::World& world) {
  estimation::EntranceLocalizerConfig c = config.onboard.entrance;
  const sim::MarkerSpec& markers = *world.spec().markers;
  c.detector.dictionary = estimation::dictionary_from_name(markers.dictionary);
  for (int i = 0; i < 4; ++i) c.expected_ids[i] = markers.ids.at(i);
  return c;
}

// Grey frames every `stride` states, rendered with the given sub-frame count.
void bench_grey(const sim::World& world, app::VehicleConfig config,
                const std::vector<RigidBodyState>& states, int subframes, int stride) {
  config.camera.grey.blur_subframes = subframes;
  sim::RgbdCamera camera(world, config.camera, 3);
  const sim::PoseAtTime pose_at = sim::interpolate_states(states);
  Samples s;
  for (std::size_t i = 0; i < states.size(); i += stride) {
    time_call(&s, [&] { camera.render_grey(pose_at, states[i].t_s); });
  }
  const std::string name = "grey 640x480 blur_subframes=" + std::to_string(subframes);
  print_row(name.c_str(), s);
}

void run() {
  const sim::World world(sim::resolve_world("straight"));
  const app::VehicleConfig config = default_vehicle_config();
  const std::vector<RigidBodyState> states =
      reference_body_states(world, 1.0, config.reference, config.camera.rate_hz);
  std::printf("straight: %zu frames at %.0f Hz over %.1f s, camera.threads=%d, default blur %d\n",
              states.size(), config.camera.rate_hz, states.back().t_s,
              config.camera.threads, config.camera.grey.blur_subframes);

  // Depth render and map insert over the whole flight (the same frames feed the map).
  sim::RgbdCamera camera(world, config.camera, 7);
  mapping::Mapper mapper(config.onboard.mapping);
  Samples depth, insert;
  std::vector<double> lift, filter, octo, edf;
  for (const RigidBodyState& state : states) {
    DepthFrame frame;
    time_call(&depth, [&] { frame = camera.render_depth(state, state.t_s); });
    mapping::MapperTimings t;
    time_call(&insert, [&] { t = mapper.insert(frame, state.p_world_body, state.q_world_body); });
    lift.push_back(t.lift_ms);
    filter.push_back(t.filter_ms);
    octo.push_back(t.octomap_ms);
    edf.push_back(t.edf_ms);
  }
  print_row("depth 320x240", depth);
  print_row("map insert + EDF update", insert);
  std::printf(
      "  stages (wall, p50/p99 ms): lift %.2f/%.2f filter %.2f/%.2f octomap %.2f/%.2f "
      "edf %.2f/%.2f\n",
      pct(lift, 0.5), pct(lift, 0.99), pct(filter, 0.5), pct(filter, 0.99), pct(octo, 0.5),
      pct(octo, 0.99), pct(edf, 0.5), pct(edf, 0.99));

  // Compressed full map of the whole tunnel; encoded three times (the first call may pay one-off
  // costs such as OctoMap's bounding-box recomputation).
  Samples encode;
  map_codec::MapUpdate full;
  for (int i = 0; i < 3; ++i) time_call(&encode, [&] { full = mapper.next_map_update(true); });
  std::printf("full map: %zu zstd bytes, %zu occupied voxels, %zu leaves\n", full.zstd_bytes.size(),
              mapper.occupied_centers().size(), mapper.occupancy().num_leaves());
  std::printf("  next_map_update(true) cpu %.2f / %.2f / %.2f ms, wall %.2f / %.2f / %.2f ms\n",
              encode.cpu_ms[0], encode.cpu_ms[1], encode.cpu_ms[2], encode.wall_ms[0],
              encode.wall_ms[1], encode.wall_ms[2]);

  bench_grey(world, config, states, config.camera.grey.blur_subframes, 4);
  bench_grey(world, config, states, 1, 4);

  // Marker detection on the approach (vehicle before the entrance face: markers in view).
  sim::RgbdCamera marker_camera(world, config.camera, 5);
  const sim::PoseAtTime pose_at = sim::interpolate_states(states);
  const estimation::EntranceLocalizerConfig entrance = entrance_config(config, world);
  estimation::MarkerDetector detector(entrance.detector);
  estimation::EntranceLocalizer localizer(entrance);
  Samples detect, add;
  std::size_t detections = 0;
  for (const RigidBodyState& state : states) {
    if (state.p_world_body.x() > world.entrance_center().x() - 0.3) break;
    const GreyFrame grey = marker_camera.render_grey(pose_at, state.t_s);
    const DepthFrame d = marker_camera.render_depth(state, state.t_s);
    time_call(&detect, [&] { detections += detector.detect(grey).size(); });
    time_call(&add, [&] { localizer.add_frames(grey, d, state.p_world_body, state.q_world_body); });
  }
  print_row("MarkerDetector::detect 640x480", detect);
  print_row("EntranceLocalizer::add_frames", add);
  const EntranceEstimate e = localizer.estimate();
  std::printf("  %zu markers detected over %zu frames; estimate valid=%d, centre error %.2f mm\n",
              detections, detect.cpu_ms.size(), e.valid ? 1 : 0,
              1e3 * (e.center_world - world.entrance_center()).norm());
}

}  // namespace
}  // namespace tunnelfly::perception_testing

int main() {
  tunnelfly::perception_testing::run();
  return 0;
}
