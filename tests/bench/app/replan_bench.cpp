// Replanning cost on recorded maps: fly the simulated camera along the reference line of a
// tunnel into the real Mapper; at arc lengths s = 1, 2.5 and 4 m freeze that map and time
// TunnelPlanner::plan() from the reference state there, many times. Prints p50/p99 per stage for
// the planner as it is ("now") and for the baseline it replaced in issue 13 ("was": the centre
// line asking distance, gradient and is_known separately, and the Ceres optimiser), with the
// ratio, and how far apart the two plans' optimised splines are.
// Usage: replan_bench [repetitions per place (default 100)] [worlds, e.g. "straight,vent_1"]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "tests/integration/perception/reference_camera_flight.h"
#include "tests/support/ceres_bspline_baseline.h"
#include "vehicle/app/mission_flight.h"
#include "vehicle/planning/tunnel_planner.h"
#include "vehicle/sim/sensors/rgbd_camera.h"

namespace {

using namespace tunnelfly;

struct Samples {
  std::vector<double> center, optimize, minjerk, total, cpu;
};

// The field as the centre line saw it before FieldSample: three separate queries per point.
class ThreeQueryField final : public mapping::DistanceField {
 public:
  explicit ThreeQueryField(const mapping::DistanceField& f) : f_(f) {}
  double distance(const Vec3& p) const override { return f_.distance(p); }
  Vec3 gradient(const Vec3& p) const override { return f_.gradient(p); }
  bool is_known(const Vec3& p) const override { return f_.is_known(p); }
  double max_distance() const override { return f_.max_distance(); }

 private:
  const mapping::DistanceField& f_;
};

// Largest distance between two splines' control points [m] (same count) or -1 if they differ.
double spline_gap(const planning::PlanResult& a, const planning::PlanResult& b) {
  if (!a.optimized || !b.optimized) return -1.0;
  const auto& qa = a.optimized->control_points();
  const auto& qb = b.optimized->control_points();
  if (qa.size() != qb.size()) return -1.0;
  double gap = 0.0;
  for (size_t i = 0; i < qa.size(); ++i) gap = std::max(gap, (qa[i] - qb[i]).norm());
  return gap;
}

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

planning::PlanResult time_plans(planning::TunnelPlanner& planner, const RigidBodyState& at,
                                double D, const mapping::DistanceField& field, int reps,
                                Samples* out, int* failures) {
  FlatState start;
  start.p = at.p_world_body;
  start.v = at.v_world;
  planning::PlanResult last;
  for (int i = 0; i < reps; ++i) {
    const double c0 = thread_cpu_ms();
    last = planner.plan(start, 1.0, D, field);
    out->cpu.push_back(thread_cpu_ms() - c0);
    if (!last.ok()) ++*failures;
    out->center.push_back(last.timings.center_line_s * 1e3);
    out->optimize.push_back(last.timings.optimization_s * 1e3);
    out->minjerk.push_back(last.timings.min_jerk_s * 1e3);
    out->total.push_back(last.timings.total_s * 1e3);
  }
  return last;
}

void print_stages(const char* label, const Samples& s, int plans, int failures) {
  std::printf(
      "  %-4s %4d plans (%d failed)  wall ms p50/p99: centre line %.2f/%.2f  optimise "
      "%.2f/%.2f  mini-jerk %.3f/%.3f  total %.2f/%.2f   thread-CPU total %.2f/%.2f\n",
      label, plans, failures, pct(s.center, 0.5), pct(s.center, 0.99), pct(s.optimize, 0.5),
      pct(s.optimize, 0.99), pct(s.minjerk, 0.5), pct(s.minjerk, 0.99), pct(s.total, 0.5),
      pct(s.total, 0.99), pct(s.cpu, 0.5), pct(s.cpu, 0.99));
}

void bench_world(const std::string& name, int reps) {
  const app::VehicleConfig config = perception_testing::default_vehicle_config();
  const sim::World world(sim::resolve_world(name));
  sim::RgbdCamera camera(world, config.camera, 1);
  mapping::Mapper mapper(config.onboard.mapping);
  const planning::PlannerConfig planner_config =
      app::planner_on_map(config.onboard.planner, config.onboard.mapping);
  planning::TunnelPlanner planner(planner_config);
  planning::TunnelPlanner baseline(
      planner_config, [&](const planning::BSplineProblem& p, const std::vector<Vec3>& q0) {
        return testing::ceres_optimize(planner_config.optimizer, p, q0);
      });
  const auto states = perception_testing::reference_body_states(world, 1.0, config.reference, 30.0);
  std::vector<double> places = {1.0, 2.5, 4.0};
  Samples now, was;
  int now_failed = 0, was_failed = 0, plans = 0;
  double gap = 0.0;
  int not_compared = 0;  // places where either side made no optimised spline
  for (const RigidBodyState& s : states) {
    mapper.insert(camera.render_depth(s, s.t_s), s.p_world_body, s.q_world_body);
    const sim::SectionQuery q = world.section(s.p_world_body);
    if (!places.empty() && q.inside && q.s >= places.front()) {
      places.erase(places.begin());
      const double D = world.spec().size_m;
      const ThreeQueryField three(mapper.distance_field());
      const auto a = time_plans(planner, s, D, mapper.distance_field(), reps, &now, &now_failed);
      const auto b = time_plans(baseline, s, D, three, reps, &was, &was_failed);
      const double g = spline_gap(a, b);
      if (g < 0.0) ++not_compared;
      gap = std::max(gap, g);
      plans += reps;
    }
  }
  std::printf(
      "%s: now / was total p50 %.2f / %.2f ms (x%.1f), p99 %.2f / %.2f ms (x%.1f); "
      "optimised splines differ by <= %.2f mm\n",
      name.c_str(), pct(now.total, 0.5), pct(was.total, 0.5),
      pct(was.total, 0.5) / std::max(1e-9, pct(now.total, 0.5)), pct(now.total, 0.99),
      pct(was.total, 0.99), pct(was.total, 0.99) / std::max(1e-9, pct(now.total, 0.99)), gap * 1e3);
  print_stages("now", now, plans, now_failed);
  print_stages("was", was, plans, was_failed);
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  // Optional comma-separated world names (exact), e.g. "straight,vent_1"; default all six.
  const std::string worlds = argc > 2 ? "," + std::string(argv[2]) + "," : "";
  for (const char* w : {"straight", "curved_1", "curved_2", "curved_3", "vent_1", "vent_2"}) {
    if (worlds.empty() || worlds.find("," + std::string(w) + ",") != std::string::npos) {
      bench_world(w, reps);
    }
  }
  return 0;
}
