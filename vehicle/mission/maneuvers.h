#pragma once
// The mission's own trajectories (paper Sec. III-A): the pre-tunnel approach mini-jerk, the
// post-tunnel deceleration mini-jerk and the braking stops, plus the two compositions that keep the
// reference continuous: a plan replacing the executing one at now + commit time (splice), and the
// approach running on at constant velocity past the entrance plane.
#include <memory>
#include <vector>

#include "common/math/min_jerk.h"
#include "common/math/trajectory.h"

namespace tunnelfly::mission {

// Plays `head` from head_offset_s for head_duration_s, then `tail` from its t = 0. Used to hand
// over to a replanned trajectory whose t = 0 is the executing trajectory's now + commit time.
class SplicedTrajectory : public Trajectory {
 public:
  // Unwraps `head` when it is itself a splice whose window lies in its tail, so 10 Hz replanning
  // never builds a chain. Throws std::invalid_argument for null parts or negative times.
  static std::shared_ptr<const Trajectory> make(std::shared_ptr<const Trajectory> head,
                                                double head_offset_s, double head_duration_s,
                                                std::shared_ptr<const Trajectory> tail);
  double duration() const override { return head_duration_s_ + tail_->duration(); }
  FlatState sample(double t) const override;

 private:
  SplicedTrajectory(std::shared_ptr<const Trajectory> head, double head_offset_s,
                    double head_duration_s, std::shared_ptr<const Trajectory> tail);
  std::shared_ptr<const Trajectory> head_;
  double head_offset_s_;
  double head_duration_s_;
  std::shared_ptr<const Trajectory> tail_;
};

// Plays `inner`, then keeps flying at its end velocity (zero acceleration) for run_on_s.
class RunOnTrajectory : public Trajectory {
 public:
  RunOnTrajectory(std::shared_ptr<const Trajectory> inner, double run_on_s);
  double duration() const override { return inner_->duration() + run_on_s_; }
  FlatState sample(double t) const override;
  const Trajectory& inner() const { return *inner_; }

 private:
  std::shared_ptr<const Trajectory> inner_;
  double run_on_s_;
  FlatState end_;
};

struct ApproachRequest {
  KinematicState start;                        // executing state when the approach begins
  Vec3 entrance_center_world = Vec3::Zero();   // [m]
  Vec3 entrance_normal_world = Vec3::UnitX();  // unit, into the tunnel
  double v_des_mps = 1.0;                      // end speed along the normal
  double standoff_m = 1.0;                     // axis point this far out (skipped when passed)
  double max_accel_mps2 = 1.0;
};

// Mini-jerk from start through the standoff point (and an axis point half way in) to the entrance
// centre, ending there with velocity v_des * normal and zero acceleration. Throws
// std::invalid_argument (naming the field) for a non-unit normal or non-positive speeds.
PiecewiseQuintic approach_trajectory(const ApproachRequest& request);

// Points from `path` (a polyline, entered at its point nearest `from`) spaced by `spacing_m`, over
// `length_m` of arc, continued straight along the polyline's last direction (or `fallback_dir` when
// the path has no direction) if it ends earlier. The first point is `from` itself.
std::vector<Vec3> path_ahead(const std::vector<Vec3>& path, const Vec3& from, double length_m,
                             double spacing_m, const Vec3& fallback_dir);

// Braking distance from speed v at deceleration a (constant-deceleration model) [m].
double stopping_distance(double speed_mps, double decel_mps2);

// Mini-jerk from `start` to rest along `path` (see path_ahead; straight along the velocity when
// the path is empty) over straight_m of cruising plus the braking distance at decel_mps2. Returns
// nothing when the start is already (nearly) at rest: hold instead.
std::shared_ptr<const PiecewiseQuintic> stop_along_path(const KinematicState& start,
                                                        const std::vector<Vec3>& path,
                                                        double straight_m, double decel_mps2);

// Rest-to-rest mini-jerk from `from` back along `trail` (positions flown, oldest first) to the
// first trail point at least length_m of arc back, at about v_cruise (peaks below 2 v_cruise).
// Nothing when the trail is shorter.
std::shared_ptr<const PiecewiseQuintic> retreat_along(const std::vector<Vec3>& trail,
                                                      const Vec3& from, double length_m,
                                                      double v_cruise, double accel_mps2);

}  // namespace tunnelfly::mission
