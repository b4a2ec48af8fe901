// Per-call cost of section(), clearances(), signed_distance() and surface_normal() for points where
// a vehicle flies: inside the tube, near its walls and in front of the entrance.
#include <benchmark/benchmark.h>

#include <random>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

std::vector<Vec3> flight_points(const World& w, int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> s(-2.5, w.length() + 0.5), off(-0.25, 0.25);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) {
    Vec3 t, l, u;
    const double si = s(rng);
    w.axis_frame(si, &t, &l, &u);
    const double along = si < 0.0 ? si : (si > w.length() ? si - w.length() : 0.0);
    points.push_back(w.axis_point(si) + along * t + off(rng) * l + off(rng) * u);
  }
  return points;
}

template <typename Query>
void run(benchmark::State& state, const char* world_name, Query query) {
  const World w(resolve_world(world_name));
  const std::vector<Vec3> points = flight_points(w, 4096);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(query(w, points[i]));
    i = (i + 1) & 4095;
  }
}

void BM_Section(benchmark::State& state, const char* name) {
  run(state, name, [](const World& w, const Vec3& p) { return w.section(p); });
}
void BM_Clearances(benchmark::State& state, const char* name) {
  run(state, name, [](const World& w, const Vec3& p) { return w.clearances(p); });
}
void BM_SignedDistance(benchmark::State& state, const char* name) {
  run(state, name, [](const World& w, const Vec3& p) { return w.signed_distance(p); });
}
void BM_SurfaceNormal(benchmark::State& state, const char* name) {
  run(state, name, [](const World& w, const Vec3& p) { return w.surface_normal(p); });
}

BENCHMARK_CAPTURE(BM_Section, straight, "straight");
BENCHMARK_CAPTURE(BM_Section, vent_1, "vent_1");
BENCHMARK_CAPTURE(BM_Clearances, straight, "straight");
BENCHMARK_CAPTURE(BM_Clearances, vent_1, "vent_1");
BENCHMARK_CAPTURE(BM_SignedDistance, straight, "straight");
BENCHMARK_CAPTURE(BM_SignedDistance, vent_1, "vent_1");
BENCHMARK_CAPTURE(BM_SurfaceNormal, straight, "straight");
BENCHMARK_CAPTURE(BM_SurfaceNormal, vent_1, "vent_1");

void BM_Mesh(benchmark::State& state, const char* name) {
  const World w(resolve_world(name));
  for (auto _ : state) benchmark::DoNotOptimize(w.mesh());
}
BENCHMARK_CAPTURE(BM_Mesh, vent_1, "vent_1")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tunnelfly::sim

BENCHMARK_MAIN();
