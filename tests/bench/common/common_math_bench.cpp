// Speed of min-jerk solves, B-spline fits and B-spline evaluation at planner-sized problems.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "common/math/bspline.h"
#include "common/math/min_jerk.h"

namespace tunnelfly {
namespace {

// A wandering tunnel-like centre line: 0.5 m steps along x with small lateral and vertical drift.
std::vector<Vec3> centre_line(int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> drift(-0.1, 0.1);
  std::vector<Vec3> pts{Vec3(0, 0, 1)};
  while (static_cast<int>(pts.size()) < count) {
    pts.push_back(pts.back() + Vec3(0.5, drift(rng), drift(rng)));
  }
  return pts;
}

void BM_MinJerkSolve(benchmark::State& state) {
  const int segments = static_cast<int>(state.range(0));
  MinJerkProblem pr;
  pr.waypoints = centre_line(segments + 1, 1);
  pr.durations = allocate_durations(pr.waypoints, 1.5, 0.0, 0.0, 2.0);
  pr.start.p = pr.waypoints.front();
  pr.end.p = pr.waypoints.back();
  for (auto _ : state) {
    PiecewiseQuintic traj = solve_min_jerk(pr);
    benchmark::DoNotOptimize(traj);
  }
}
BENCHMARK(BM_MinJerkSolve)->Arg(10)->Arg(40)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_BSplineFit(benchmark::State& state) {
  const auto waypoints = centre_line(static_cast<int>(state.range(0)), 2);
  UniformBSpline::FitBoundary bc;
  bc.use_start = bc.use_end = true;
  for (auto _ : state) {
    UniformBSpline spline = UniformBSpline::fit(3, 0.3, waypoints, bc);
    benchmark::DoNotOptimize(spline);
  }
}
BENCHMARK(BM_BSplineFit)->Arg(40)->Arg(200)->Unit(benchmark::kMicrosecond);

// 1000 full samples (p, v, a, j) spread over the spline per iteration.
void BM_BSplineSample1000(benchmark::State& state) {
  const UniformBSpline spline = UniformBSpline::fit(3, 0.3, centre_line(40, 3));
  const double step = spline.duration() / 1000.0;
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < 1000; ++i) sum += spline.sample(i * step).v;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_BSplineSample1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tunnelfly

BENCHMARK_MAIN();
