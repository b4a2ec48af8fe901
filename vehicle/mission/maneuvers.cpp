#include "vehicle/mission/maneuvers.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/text/number_format.h"
namespace tunnelfly::mission {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

// Below this speed [m/s] a stop is not worth a trajectory: hold the point.
constexpr double kAtRestSpeed = 0.02;
// Waypoint spacing of the braking mini-jerks [m]: a few per metre keeps them on the path without
// the jerk of many short segments.
constexpr double kStopWaypointSpacing = 0.25;

// Arc-length walker over a polyline from a start point on segment `seg`.
class PolylineWalker {
 public:
  PolylineWalker(const std::vector<Vec3>& path, size_t seg, const Vec3& q, const Vec3& end_dir)
      : path_(path), seg_(seg), q_(q), end_dir_(end_dir) {}

  // The point `arc` metres ahead of the start along the polyline (straight beyond its end).
  Vec3 at(double arc) const {
    Vec3 p = q_;
    for (size_t i = seg_; i + 1 < path_.size(); ++i) {
      const double left = (path_[i + 1] - p).norm();
      if (arc <= left) return p + arc * (path_[i + 1] - p).normalized();
      arc -= left;
      p = path_[i + 1];
    }
    return p + arc * end_dir_;
  }

 private:
  const std::vector<Vec3>& path_;
  size_t seg_;
  Vec3 q_;
  Vec3 end_dir_;
};

// Nearest point of the polyline to p: (segment index, point).
std::pair<size_t, Vec3> nearest_on(const std::vector<Vec3>& path, const Vec3& p) {
  size_t best_seg = 0;
  Vec3 best = path.front();
  double best_d = (p - best).norm();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - path[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Vec3 q = path[i] + s * d;
    if ((p - q).norm() < best_d) {
      best_d = (p - q).norm();
      best_seg = i;
      best = q;
    }
  }
  return {best_seg, best};
}

Vec3 last_direction(const std::vector<Vec3>& path, const Vec3& fallback) {
  for (size_t i = path.size(); i >= 2; --i) {
    const Vec3 d = path[i - 1] - path[i - 2];
    if (d.norm() > 1e-9) return d.normalized();
  }
  return fallback;
}

}  // namespace

// ---- SplicedTrajectory ----

SplicedTrajectory::SplicedTrajectory(std::shared_ptr<const Trajectory> head, double head_offset_s,
                                     double head_duration_s, std::shared_ptr<const Trajectory> tail)
    : head_(std::move(head)),
      head_offset_s_(head_offset_s),
      head_duration_s_(head_duration_s),
      tail_(std::move(tail)) {}

std::shared_ptr<const Trajectory> SplicedTrajectory::make(std::shared_ptr<const Trajectory> head,
                                                          double head_offset_s,
                                                          double head_duration_s,
                                                          std::shared_ptr<const Trajectory> tail) {
  if (!head || !tail) fail("SplicedTrajectory: head and tail must not be null");
  if (!(head_offset_s >= 0.0) || !(head_duration_s >= 0.0)) {
    fail("SplicedTrajectory: head_offset_s = " + text::format_number("%g", head_offset_s) +
         " and head_duration_s = " + text::format_number("%g", head_duration_s) + " must be >= 0");
  }
  // The window [offset, offset + duration] of a splice past its own head lies in its tail.
  while (const auto* inner = dynamic_cast<const SplicedTrajectory*>(head.get())) {
    if (head_offset_s < inner->head_duration_s_) break;
    head_offset_s -= inner->head_duration_s_;
    head = inner->tail_;
  }
  return std::shared_ptr<const Trajectory>(
      new SplicedTrajectory(std::move(head), head_offset_s, head_duration_s, std::move(tail)));
}

FlatState SplicedTrajectory::sample(double t) const {
  if (t < head_duration_s_) return head_->sample(head_offset_s_ + std::max(t, 0.0));
  return tail_->sample(t - head_duration_s_);
}

// ---- RunOnTrajectory ----

RunOnTrajectory::RunOnTrajectory(std::shared_ptr<const Trajectory> inner, double run_on_s)
    : inner_(std::move(inner)), run_on_s_(run_on_s) {
  if (!inner_) fail("RunOnTrajectory: inner trajectory must not be null");
  if (!(run_on_s_ >= 0.0))
    fail("RunOnTrajectory: run_on_s = " + text::format_number("%g", run_on_s_) + " must be >= 0");
  end_ = inner_->sample(inner_->duration());
  end_.a.setZero();
  end_.j.setZero();
}

FlatState RunOnTrajectory::sample(double t) const {
  const double t_end = inner_->duration();
  if (t <= t_end) return inner_->sample(t);
  FlatState s = end_;
  if (t > duration()) {  // Trajectory contract: at rest at the end position after the end.
    s.p = end_.p + run_on_s_ * end_.v;
    s.v.setZero();
    return s;
  }
  s.p = end_.p + (t - t_end) * end_.v;
  return s;
}

// ---- Manoeuvres ----

PiecewiseQuintic approach_trajectory(const ApproachRequest& r) {
  if (std::abs(r.entrance_normal_world.norm() - 1.0) > 1e-6)
    fail("approach_trajectory: entrance_normal_world norm = " +
         text::format_number("%g", r.entrance_normal_world.norm()) + " must be 1");
  if (!(r.v_des_mps > 0.0))
    fail("approach_trajectory: v_des_mps = " + text::format_number("%g", r.v_des_mps) +
         " must be > 0");
  if (!(r.max_accel_mps2 > 0.0))
    fail("approach_trajectory: max_accel_mps2 = " + text::format_number("%g", r.max_accel_mps2) +
         " must be > 0");
  if (!(r.standoff_m >= 0.0))
    fail("approach_trajectory: standoff_m = " + text::format_number("%g", r.standoff_m) +
         " must be >= 0");
  const Vec3& c = r.entrance_center_world;
  const Vec3& n = r.entrance_normal_world;
  std::vector<Vec3> waypoints = {r.start.p};
  // Axis points still ahead of the vehicle (the standoff and half way in) keep the last stretch
  // straight along the normal.
  for (double out : {r.standoff_m, 0.5 * r.standoff_m}) {
    const Vec3 axis_point = c - out * n;
    if (out > 0.05 && (axis_point - r.start.p).dot(n) > 0.05) waypoints.push_back(axis_point);
  }
  waypoints.push_back(c);
  MinJerkProblem problem;
  problem.waypoints = waypoints;
  problem.durations =
      allocate_durations(waypoints, r.v_des_mps, r.start.v.norm(), r.v_des_mps, r.max_accel_mps2);
  problem.start = r.start;
  problem.end.p = c;
  problem.end.v = r.v_des_mps * n;
  problem.end.a = Vec3::Zero();
  return solve_min_jerk(problem);
}

std::vector<Vec3> path_ahead(const std::vector<Vec3>& path, const Vec3& from, double length_m,
                             double spacing_m, const Vec3& fallback_dir) {
  if (!(spacing_m > 0.0))
    fail("path_ahead: spacing_m = " + text::format_number("%g", spacing_m) + " must be > 0");
  std::vector<Vec3> points = {from};
  if (!(length_m > 0.0)) return points;
  std::vector<Vec3> line = path;
  if (line.size() < 2) line = {from, from + fallback_dir};
  const auto [seg, q] = nearest_on(line, from);
  const PolylineWalker walker(line, seg, q, last_direction(line, fallback_dir));
  const int n = std::max(1, static_cast<int>(std::ceil(length_m / spacing_m - 1e-9)));
  for (int k = 1; k <= n; ++k) points.push_back(walker.at(length_m * k / n));
  return points;
}

double stopping_distance(double speed_mps, double decel_mps2) {
  return speed_mps * speed_mps / (2.0 * decel_mps2);
}

std::shared_ptr<const PiecewiseQuintic> stop_along_path(const KinematicState& start,
                                                        const std::vector<Vec3>& path,
                                                        double straight_m, double decel_mps2) {
  if (!(decel_mps2 > 0.0))
    fail("stop_along_path: decel_mps2 = " + text::format_number("%g", decel_mps2) + " must be > 0");
  const double speed = start.v.norm();
  if (speed < kAtRestSpeed) return nullptr;
  const double length = std::max(straight_m, 0.0) + stopping_distance(speed, decel_mps2);
  const std::vector<Vec3> waypoints =
      path_ahead(path, start.p, length, kStopWaypointSpacing, start.v / speed);
  MinJerkProblem problem;
  problem.waypoints = waypoints;
  problem.durations = allocate_durations(waypoints, speed, speed, 0.0, decel_mps2);
  problem.start = start;
  problem.end.p = waypoints.back();
  return std::make_shared<const PiecewiseQuintic>(solve_min_jerk(problem));
}

std::shared_ptr<const PiecewiseQuintic> retreat_along(const std::vector<Vec3>& trail,
                                                      const Vec3& from, double length_m,
                                                      double v_cruise, double accel_mps2) {
  std::vector<Vec3> waypoints = {from};
  double travelled = 0.0;
  for (auto it = trail.rbegin(); it != trail.rend() && travelled < length_m; ++it) {
    const double step = (*it - waypoints.back()).norm();
    if (step < 1e-3) continue;
    travelled += step;
    waypoints.push_back(*it);
  }
  if (travelled < length_m) return nullptr;
  MinJerkProblem problem;
  problem.waypoints = waypoints;
  problem.durations = allocate_durations(waypoints, v_cruise, 0.0, 0.0, accel_mps2);
  problem.start.p = from;
  problem.end.p = waypoints.back();
  return std::make_shared<const PiecewiseQuintic>(solve_min_jerk(problem));
}

}  // namespace tunnelfly::mission
