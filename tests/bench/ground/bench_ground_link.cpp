// Ground-station figures during a REAL vehicle flight (never run by ctest): tunnelfly-vehicle on
// the `straight` world (paced to the wall clock), tunnelfly-ground, and the WebSocket test client
// playing the browser, which confirms the entrance and follows the flight to HOVER. Reports
//   state latency vehicle dds_write -> browser receipt (p50/p99/max; DDS source timestamp, which
//     the ground forwards as "sent_wall_s"; same host, same clock),
//   map bytes/s (compressed DDS payload the ground received, and browser map frames: the TFM3
//     frames received beside what the same frames took in the old TFM2 format, each as a ratio
//     to the DDS bytes),
//   ground CPU (utime+stime from /proc) as % of one core over the flight.
// Usage (from the build tree):
//   CYCLONEDDS_URI=file://$SRC/deploy/cyclonedds/loopback.xml TUNNELFLY_BINARY_DIR=$PWD
//   TUNNELFLY_SOURCE_DIR=$SRC tests/bench/ground/bench_ground_link [speed_mps]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/ground_test_support.h"

namespace {

using namespace tunnelfly::testing;
using nlohmann::json;

double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

int fail(const char* what) {
  std::fprintf(stderr, "bench_ground_link: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const double speed_mps = argc > 1 ? std::stod(argv[1]) : 1.0;
  const Isolation iso;
  auto vehicle = start_real_vehicle(iso, 0.8);
  GroundProcess ground(iso);
  if (!ground.started()) return fail("ground did not start");
  Operator op(ground.port());
  if (!op.connected()) return fail(op.ws().connect_error().c_str());
  if (!op.wait_state("AWAIT_OPERATOR", 180)) return fail("vehicle never awaited the operator");
  op.command("set_speed", speed_mps);
  const std::size_t first = op.ws().messages().size();
  const double cpu0 = cpu_seconds(ground.process().pid());
  const std::size_t frame_bytes0 = op.ws().map_bytes();
  const std::size_t tfm2_bytes0 = op.ws().map_tfm2_bytes();
  json link0 = find_last(op.ws().messages(), "link");
  const double t0 = wall_now();
  if (op.command("confirm_entrance", 0).value("result", "") != "accepted") {
    return fail("confirm not accepted");
  }
  if (!op.wait_state("HOVER", 300)) return fail("flight did not end in HOVER");
  const double wall = wall_now() - t0;
  const double cpu = cpu_seconds(ground.process().pid()) - cpu0;
  const std::size_t frame_bytes = op.ws().map_bytes() - frame_bytes0;
  const std::size_t tfm2_bytes = op.ws().map_tfm2_bytes() - tfm2_bytes0;
  const std::vector<json> ms = op.ws().messages();
  const json link1 = find_last(ms, "link");
  const double dds_map_bytes =
      link1.value("map_rx_bytes", 0.0) - (link0.is_null() ? 0.0 : link0.value("map_rx_bytes", 0.0));

  std::vector<double> latency_ms;
  for (std::size_t i = first; i < ms.size(); ++i) {
    const json& m = ms[i];
    if (!m.is_object() || m.value("type", "") != "state") continue;
    const double sent = m.value("sent_wall_s", 0.0);
    if (sent > 0) latency_ms.push_back(1e3 * (m["_rx_wall_s"].get<double>() - sent));
  }
  const json summary = wait_vehicle_summary(*vehicle, 30);
  std::printf(
      "bench_ground_link: real flight, straight world, %.2f m/s, confirm -> HOVER %.1f s wall\n",
      speed_mps, wall);
  if (summary.is_object()) {
    std::printf("  vehicle: outcome %s, %.1f s simulated, realtime factor %.2f\n",
                summary.value("outcome", "?").c_str(), summary.value("duration_s", 0.0),
                summary.value("realtime_factor", 0.0));
  }
  std::printf(
      "  state vehicle->browser latency: n=%zu (%.1f Hz) p50=%.2f ms p99=%.2f ms max=%.2f ms\n",
      latency_ms.size(), static_cast<double>(latency_ms.size()) / wall, percentile(latency_ms, 0.5),
      percentile(latency_ms, 0.99), percentile(latency_ms, 1.0));
  std::printf("  map: DDS zstd payload %.2f kB/s (%.0f B), %zu voxels at seq %llu\n",
              dds_map_bytes / wall / 1e3, dds_map_bytes, op.ws().map_voxels().size(),
              static_cast<unsigned long long>(op.ws().map_sequence()));
  std::printf(
      "  browser map frames: old TFM2 %zu B (%.2fx DDS) -> TFM3 %zu B (%.2fx DDS, %.2f kB/s), "
      "TFM3/TFM2 = %.3f\n",
      tfm2_bytes, static_cast<double>(tfm2_bytes) / dds_map_bytes, frame_bytes,
      static_cast<double>(frame_bytes) / dds_map_bytes,
      static_cast<double>(frame_bytes) / wall / 1e3,
      static_cast<double>(frame_bytes) / static_cast<double>(tfm2_bytes));
  std::string frame_error;
  if (const std::size_t bad = op.ws().bad_map_frames(&frame_error)) {
    std::printf("  %zu map frames refused by the decoder, last: %s\n", bad, frame_error.c_str());
    return 1;
  }
  std::printf("  ground CPU: %.1f %% of one core (%.2f s over %.1f s)\n", 100 * cpu / wall, cpu,
              wall);
  return 0;
}
