// Ground-station figures with real processes over loopback DDS (never run by ctest):
//   state latency vehicle -> browser (p50/p99), map bytes/s (DDS payload and browser frames),
//   ground CPU while a 40 m tunnel map streams in.
// Usage (from the build tree, one line):
//   CYCLONEDDS_URI=file://$SRC/deploy/cyclonedds/loopback.xml TUNNELFLY_BINARY_DIR=$PWD
//   tests/bench/ground/bench_ground_link [seconds] [state_rate_hz]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/integration/process_harness.h"
#include "tests/integration/ws_test_client.h"

namespace {

using namespace tunnelfly::testing;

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
  return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::stod(argv[1]) : 10.0;
  const std::string rate = argc > 2 ? argv[2] : "20";
  const std::string token = "0123456789abcdef0123456789abcdef";
  const std::string domain = std::to_string(1 + getpid() % 200);
  const std::string token_file = "/tmp/bench_ground_token_" + std::to_string(getpid());
  std::ofstream(token_file) << token << "\n";
  const int port = free_local_port();

  ChildProcess vehicle({built_program("tests/integration/fake_vehicle_fixture"), "--vehicle-id",
                        "bench", "--domain", domain, "--state-rate", rate, "--tunnel-length", "40",
                        "--map-period", "0.1", "--full-every", "10"},
                       {});
  ChildProcess ground(
      {built_program("ground/tunnelfly-ground"), "--http", "127.0.0.1:" + std::to_string(port),
       "--vehicle-id", "bench", "--domain", domain, "--token-file", token_file},
      {});
  if (!vehicle.wait_for_line("ready", 10) || !ground.wait_for_line("dashboard", 10)) {
    std::fprintf(stderr, "bench: processes did not start\n");
    return 1;
  }
  WsTestClient client(port, token, "http://127.0.0.1:" + std::to_string(port));
  if (!client.connected()) {
    std::fprintf(stderr, "bench: %s\n", client.connect_error().c_str());
    return 1;
  }
  const double cpu0 = cpu_seconds(ground.pid());
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds(ground.pid()) - cpu0;
  const std::size_t browser_map_bytes = client.map_bytes();

  std::vector<double> latency_ms;
  for (const auto& m : client.messages()) {
    if (m.is_object() && m.value("type", "") == "state") {
      latency_ms.push_back(1e3 * (m["_rx_wall_s"].get<double>() - m["t_s"].get<double>()));
    }
  }
  vehicle.terminate();
  const auto summary = vehicle.wait_for_line("summary", 5);
  std::size_t dds_map_bytes = 0;
  if (summary)
    std::sscanf(summary->c_str() + summary->find("map_bytes=") + 10, "%zu", &dds_map_bytes);
  std::printf("bench_ground_link: %.1f s, vehicle state %s Hz, 40 m tunnel map in 80 updates\n",
              wall, rate.c_str());
  std::printf("  state vehicle->browser latency: n=%zu p50=%.2f ms p99=%.2f ms max=%.2f ms\n",
              latency_ms.size(), percentile(latency_ms, 0.5), percentile(latency_ms, 0.99),
              percentile(latency_ms, 1.0));
  std::printf(
      "  map: DDS zstd payload %.1f kB/s, browser frames %.1f kB/s, %zu voxels at seq %llu\n",
      dds_map_bytes / wall / 1e3, browser_map_bytes / wall / 1e3, client.map_voxels().size(),
      static_cast<unsigned long long>(client.map_sequence()));
  std::printf("  ground CPU: %.1f %% of one core (%.2f s over %.1f s)\n", 100 * cpu / wall, cpu,
              wall);
  unlink(token_file.c_str());
  return 0;
}
