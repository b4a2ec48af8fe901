// The planner on the REAL onboard map of the catalogue worlds, without flying: the simulated depth
// camera moves along the true path (approach line, then the tunnel axis) at v_des, every frame goes
// through the onboard mapping (OctoMap + local EDF), and every 0.1 m the planner runs from the
// point the 10 Hz replanning would start from (0.1 s ahead) and from a few points offset by
// 1.5-3 cm, the vehicle's typical tracking error. Prints per world: plan status counts, centre-line
// stop reasons, the worst centre-line distance to the true axis, and planning time. A diagnostic
// of the centre line on real maps; never run by ctest.
//
// Usage: planning_real_map_bench [--world NAME]... [--param key=value]... [--max-s S] [--verbose]
// (--max-s: stop after this much of the axis [m])
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/mapping/mapper.h"
#include "vehicle/planning/tunnel_planner.h"
#include "vehicle/sim/sensors/rgbd_camera.h"
#include "vehicle/sim/world/world.h"

namespace {

using namespace tunnelfly;

struct Pose {
  Vec3 p = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
  double s = 0.0;  // arc length along the axis; negative on the approach
};

Quat yaw_towards(const Vec3& dir) {
  return Quat(Eigen::AngleAxisd(std::atan2(dir.y(), dir.x()), Vec3::UnitZ()));
}

// Where the path is at signed arc length s: the approach line before the entrance, the axis after.
Pose path_at(const sim::World& world, double s) {
  Pose pose;
  pose.s = s;
  const Vec3 entrance = world.entrance_center();
  const Vec3 normal = world.entrance_normal();
  if (s < 0.0) {
    pose.p = entrance + s * normal;
    pose.tangent = normal;
    return pose;
  }
  Vec3 left, up;
  pose.p = world.axis_point(s);
  world.axis_frame(s, &pose.tangent, &left, &up);
  return pose;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

// Largest distance of the centre line's waypoints to the true axis, inside the tube only.
double axis_error(const sim::World& world, const planning::CenterLine& line) {
  double worst = 0.0;
  for (size_t i = 1; i < line.waypoints_world.size(); ++i) {
    const sim::SectionQuery q = world.section(line.waypoints_world[i]);
    if (q.along != 0.0) continue;
    worst = std::max(worst, std::hypot(q.lateral, q.vertical));
  }
  return worst;
}

// The line's waypoints in the tunnel frame, and the EDF across the tunnel at its first waypoint.
void print_profile(const sim::World& world, const mapping::DistanceField& field,
                   const planning::PlanResult& r) {
  std::printf("    waypoints (s, lateral, vertical, EDF, direction error [deg]):");
  const planning::CenterLine& line = r.center_line;
  for (size_t i = 0; i < line.waypoints_world.size(); i += 2) {
    const sim::SectionQuery q = world.section(line.waypoints_world[i]);
    const double err = std::acos(std::clamp(line.direction_world[i].dot(q.tangent), -1.0, 1.0));
    std::printf(" (%.2f %.3f %.3f %.3f %.1f)", q.s, q.lateral, q.vertical, line.distance_m[i],
                err * 57.2958);
  }
  std::printf("\n");
  if (line.waypoints_world.size() < 2) return;
  const sim::SectionQuery q = world.section(line.waypoints_world[1]);
  for (const Vec3& axis : {q.left, q.up}) {
    std::printf("    EDF along %s:", axis == q.left ? "left" : "up");
    for (double o = -0.1; o <= 0.1001; o += 0.0125) {
      const Vec3 p = q.p_axis + o * axis;
      std::printf(" %.3f%s", field.distance(p), field.is_known(p) ? "" : "?");
    }
    std::printf("\n");
  }
}

struct Tally {
  std::map<std::string, int> status, stop;
  std::vector<double> total_ms, axis_error_m;
  int notes = 0;
  int plans = 0;
};

void run_world(const std::string& name, const std::vector<std::string>& overrides, bool verbose,
               double max_s) {
  const sim::World world(sim::resolve_world(name));
  ParamSet params;
  app::VehicleConfig config;
  app::declare_all_params(params, config);
  for (const std::string& o : overrides) params.apply_override(o);
  sim::RgbdCamera camera(world, config.camera, 2);
  mapping::Mapper mapper(config.onboard.mapping);
  planning::TunnelPlanner planner(app::planner_on_map(config.onboard.planner, config.onboard.mapping));
  const double v_des = 1.0, dimension = world.spec().size_m;
  const double approach_m = (world.spec().start_position - world.entrance_center()).norm();
  const double frame_m = v_des / config.camera.rate_hz;
  const double probe_every_m = 0.1, commit_m = v_des * planner.config().commit_time_s;
  // (left, up) offsets of the start point [m].
  const std::vector<std::pair<double, double>> offsets = {
      {0.0, 0.0}, {0.02, 0.0}, {0.0, -0.02}, {0.015, 0.015}, {-0.03, 0.0}, {0.0, 0.03}};
  Tally tally;
  double next_probe_s = -0.05;
  int frame = 0;
  const double end_s = std::min(world.length(), max_s);
  for (double s = -approach_m; s < end_s; s += frame_m, ++frame) {
    const Pose pose = path_at(world, s);
    RigidBodyState body;
    body.t_s = frame / config.camera.rate_hz;
    body.p_world_body = pose.p;
    body.v_world = v_des * pose.tangent;
    body.q_world_body = yaw_towards(pose.tangent);
    mapper.insert(camera.render_depth(body, body.t_s), body.p_world_body, body.q_world_body);
    if (s < next_probe_s) continue;
    next_probe_s += probe_every_m;
    const Pose start_pose = path_at(world, s + commit_m);
    Vec3 t, left, up;
    world.axis_frame(std::max(0.0, start_pose.s), &t, &left, &up);
    for (const auto& [dl, du] : offsets) {
      FlatState start;
      start.p = start_pose.p + dl * left + du * up;
      start.v = v_des * start_pose.tangent;
      const planning::PlanResult r = planner.plan(start, v_des, dimension, mapper.distance_field());
      ++tally.plans;
      ++tally.status[planning::to_string(r.status)];
      ++tally.stop[planning::to_string(r.center_line.stop)];
      tally.total_ms.push_back(1e3 * r.timings.total_s);
      tally.axis_error_m.push_back(axis_error(world, r.center_line));
      if (!r.center_line.notes.empty()) ++tally.notes;
      const bool odd = !r.ok() || tally.axis_error_m.back() > 0.05;
      if (verbose && dl == 0.0 && du == 0.0) print_profile(world, mapper.distance_field(), r);
      if (verbose || (odd && start_pose.s < world.length() - 1.0)) {
        std::printf("  s=%.2f off=(%.3f,%.3f) %s len=%.2f err=%.3f stop=%s: %s %s\n", start_pose.s,
                    dl, du, planning::to_string(r.status), r.center_line.length_m,
                    tally.axis_error_m.back(), planning::to_string(r.center_line.stop),
                    r.center_line.detail.c_str(), r.center_line.notes.c_str());
      }
    }
  }
  std::printf("%-9s plans %d |", name.c_str(), tally.plans);
  for (const auto& [k, n] : tally.status) std::printf(" %s %d", k.c_str(), n);
  std::printf(" | stops:");
  for (const auto& [k, n] : tally.stop) std::printf(" %s %d", k.c_str(), n);
  std::printf(
      " | with notes %d | axis error p50/p99/max %.3f/%.3f/%.3f m | total p50/p99 %.2f/%.2f ms\n",
      tally.notes, percentile(tally.axis_error_m, 0.5), percentile(tally.axis_error_m, 0.99),
      percentile(tally.axis_error_m, 1.0), percentile(tally.total_ms, 0.5),
      percentile(tally.total_ms, 0.99));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> worlds, overrides;
  bool verbose = false;
  double max_s = 1e9;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--world" && i + 1 < argc) {
      worlds.push_back(argv[++i]);
    } else if (a == "--param" && i + 1 < argc) {
      overrides.push_back(argv[++i]);
    } else if (a == "--max-s" && i + 1 < argc) {
      max_s = std::stod(argv[++i]);
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--world NAME]... [--param key=value]... [--max-s S] [--verbose]\n",
                   argv[0]);
      return 2;
    }
  }
  if (worlds.empty()) worlds = {"straight", "curved_1", "curved_2", "curved_3", "vent_1", "vent_2"};
  for (const std::string& w : worlds) run_world(w, overrides, verbose, max_s);
  return 0;
}
