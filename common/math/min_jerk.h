#pragma once
// Minimum-jerk piecewise quintic polynomials through position waypoints with full start and end
// states (Mellinger & Kumar 2011; closed form of Richter et al. 2013 for the unconstrained QP).
#include <string>
#include <vector>

#include "common/math/trajectory.h"

namespace tunnelfly {

struct KinematicState {
  Vec3 p = Vec3::Zero();  // [m]
  Vec3 v = Vec3::Zero();  // [m/s]
  Vec3 a = Vec3::Zero();  // [m/s^2]
};

// Piecewise quintic, one polynomial per segment and axis: x(t) = sum_k c_k * tau^k, tau local time.
class PiecewiseQuintic : public Trajectory {
 public:
  PiecewiseQuintic(std::vector<double> durations, std::vector<Eigen::Matrix<double, 6, 3>> coeffs);
  double duration() const override { return total_; }
  FlatState sample(double t) const override;
  const std::vector<double>& segment_durations() const { return durations_; }
  // Integral of squared jerk over the whole trajectory [m^2/s^5].
  double jerk_cost() const;

 private:
  std::vector<double> durations_;
  std::vector<Eigen::Matrix<double, 6, 3>> coeffs_;
  double total_ = 0.0;
};

struct MinJerkProblem {
  std::vector<Vec3> waypoints;     // >= 2; first equals start.p, last equals end.p
  std::vector<double> durations;   // waypoints.size() - 1 segment durations [s], each > 0
  KinematicState start;            // start.p must equal waypoints.front()
  KinematicState end;              // end.p must equal waypoints.back()
};

// Throws std::invalid_argument naming the problem for malformed input.
PiecewiseQuintic solve_min_jerk(const MinJerkProblem& problem);

// Segment durations for flying the waypoints at cruise speed v_cruise [m/s], taking extra time where
// the trajectory must accelerate from start_speed or decelerate to end_speed under a_max [m/s^2].
std::vector<double> allocate_durations(const std::vector<Vec3>& waypoints, double v_cruise,
                                       double start_speed, double end_speed, double a_max);

}  // namespace tunnelfly
