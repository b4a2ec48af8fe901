// plan() on the straight and the bent analytic tunnels, as the 10 Hz peri-replanning calls it:
// p50 / p99 of each stage over many replans with varied start states. Target: total p99 <= 10 ms.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tests/support/analytic_tube.h"
#include "vehicle/planning/tunnel_planner.h"

namespace {

using tunnelfly::FlatState;
using tunnelfly::Vec3;
using tunnelfly::planning::PlannerConfig;
using tunnelfly::planning::TunnelPlanner;
using tunnelfly::testing::AnalyticTube;

// Counts the planner's queries, so the figures can be rescaled to another field's query cost.
class CountingField : public tunnelfly::mapping::DistanceField {
 public:
  explicit CountingField(const DistanceField& inner) : inner_(inner) {}
  double distance(const Vec3& p) const override {
    ++queries;
    return inner_.distance(p);
  }
  Vec3 gradient(const Vec3& p) const override {
    ++queries;
    return inner_.gradient(p);
  }
  bool is_known(const Vec3& p) const override { return inner_.is_known(p); }
  double max_distance() const override { return inner_.max_distance(); }
  mutable long queries = 0;

 private:
  const DistanceField& inner_;
};

// CPU time of this thread [s]: unlike the wall-clock stage timings it ignores time the scheduler
// gives to other processes on a shared machine.
double thread_cpu_s() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

void run(const std::string& name, const AnalyticTube& tube, int plans, unsigned seed) {
  TunnelPlanner planner(PlannerConfig{});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> lateral(-0.05, 0.05), along(0.0, 0.5);
  std::vector<double> center, optim, jerk, total, cpu, iterations, queries;
  CountingField counting(tube);
  int failures = 0;
  for (int i = 0; i < plans; ++i) {
    // Start somewhere on the first 0.5 m, a few cm off the axis, at ~1 m/s along it.
    FlatState start;
    start.p = Vec3(along(rng), lateral(rng), lateral(rng));
    start.v = Vec3(1.0, 2.0 * lateral(rng), 2.0 * lateral(rng));
    counting.queries = 0;
    const double cpu_start = thread_cpu_s();
    const auto r = planner.plan(start, 1.0, 0.6, counting);
    const double cpu_used = thread_cpu_s() - cpu_start;
    queries.push_back(static_cast<double>(counting.queries));
    if (!r.ok()) {
      ++failures;
      continue;
    }
    center.push_back(1e3 * r.timings.center_line_s);
    optim.push_back(1e3 * r.timings.optimization_s);
    jerk.push_back(1e3 * r.timings.min_jerk_s);
    total.push_back(1e3 * r.timings.total_s);
    cpu.push_back(1e3 * cpu_used);
    iterations.push_back(r.optimizer.iterations);
  }
  std::printf(
      "%-9s plans %d failed %d | wall p50/p99 [ms]: centre line %.3f/%.3f  optimisation "
      "%.3f/%.3f  mini-jerk %.3f/%.3f  total %.3f/%.3f | thread CPU total p50/p99 %.3f/%.3f "
      "ms | LM iterations p50 %.0f | EDF queries p50 %.0f\n",
      name.c_str(), plans, failures, percentile(center, 0.5), percentile(center, 0.99),
      percentile(optim, 0.5), percentile(optim, 0.99), percentile(jerk, 0.5),
      percentile(jerk, 0.99), percentile(total, 0.5), percentile(total, 0.99), percentile(cpu, 0.5),
      percentile(cpu, 0.99), percentile(iterations, 0.5), percentile(queries, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  const int plans = argc > 1 ? std::stoi(argv[1]) : 300;
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) std::printf("load average (1 min) %.2f\n", load[0]);
  run("straight", AnalyticTube::straight_square(-0.5, 6.0, 0.3), plans, 1);
  run("bent",
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.5, 1.5,
                                 std::numbers::pi / 2, 3.0),
      plans, 2);
  run("duct-bend",
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.5, 1.5,
                                 std::numbers::pi / 2, 3.0),
      plans, 3);
  return 0;
}
