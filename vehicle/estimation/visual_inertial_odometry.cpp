#include "vehicle/estimation/visual_inertial_odometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/log/log.h"
#include "common/text/number_format.h"
#include "vehicle/estimation/sliding_window.h"

namespace tunnelfly::estimation {
namespace {

ImuSample lerp(const ImuSample& a, const ImuSample& b, double t_s) {
  const double u = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
  ImuSample s;
  s.t_s = t_s;
  s.specific_force_body = (1.0 - u) * a.specific_force_body + u * b.specific_force_body;
  s.w_body = (1.0 - u) * a.w_body + u * b.w_body;
  return s;
}

// How much less an IMU factor over a silent IMU is trusted (its deltas' covariance x this).
constexpr double kSilentImuWidening = 1e6;

// One midpoint step of the navigation equations (as the preintegration integrates).
void step(NavState& x, const ImuSample& a, const ImuSample& b, const Vec3& ba, const Vec3& bg) {
  const double dt = b.t_s - a.t_s;
  if (!(dt > 0.0)) return;
  const Quat q_next =
      (x.q_world_body * exp_quat((0.5 * (a.w_body + b.w_body) - bg) * dt)).normalized();
  const Vec3 acc = 0.5 * (x.q_world_body * (a.specific_force_body - ba) +
                          q_next * (b.specific_force_body - ba)) +
                   gravity_world();
  x.p_world_body += x.v_world * dt + 0.5 * acc * dt * dt;
  x.v_world += acc * dt;
  x.q_world_body = q_next;
  x.t_s = b.t_s;
}

// Roll and pitch from one specific-force sample, with the given yaw (before initialisation).
Quat level_from(const Vec3& f_body, double yaw_rad) {
  const Quat tilt = Quat::FromTwoVectors(f_body.normalized(), Vec3::UnitZ());
  const Mat3 R = tilt.toRotationMatrix();
  const double yaw_now = std::atan2(R(1, 0), R(0, 0));
  return (Eigen::AngleAxisd(yaw_rad - yaw_now, Vec3::UnitZ()) * tilt).normalized();
}

// The window's first frame: anchored in the world (position, yaw: the gauge), roll and pitch from
// the static initialisation (~2 mrad), at rest, biases as initialised.
Vec15 start_sigmas() {
  Vec15 s;
  s << Vec3::Constant(1e-3), Vec3::Constant(1e-3), Vec3::Constant(0.05), Vec3::Constant(0.05),
      Vec3::Constant(2e-3);
  return s;
}

// A window restarted after a blackout or after the camera was not believed: anchored at the IMU's
// prediction (position and yaw stay the gauge), tilt as the IMU kept it, velocity and biases as
// they were, less certain.
Vec15 restart_sigmas() {
  Vec15 s;
  s << Vec3::Constant(1e-3), Vec3::Constant(2e-3), Vec3::Constant(0.1), Vec3::Constant(0.05),
      Vec3::Constant(2e-3);
  return s;
}

}  // namespace

VisualInertialOdometry::VisualInertialOdometry(const VioConfig& config, const Vec3& p_world_start,
                                               double yaw_start_rad)
    : config_(config),
      p_world_start_(p_world_start),
      yaw_start_rad_(yaw_start_rad),
      init_(config.init),
      window_(std::make_unique<SlidingWindow>(config)) {}

VisualInertialOdometry::~VisualInertialOdometry() = default;

const WindowStats& VisualInertialOdometry::window_stats() const { return window_->stats(); }

void VisualInertialOdometry::add_imu(const ImuSample& s) {
  if (!imu_.empty() && !(s.t_s > imu_.back().t_s)) {
    throw std::invalid_argument(
        "VisualInertialOdometry: IMU sample at t = " + text::format_number("%.6f", s.t_s) +
        " s is not after the last (" + text::format_number("%.6f", imu_.back().t_s) + " s)");
  }
  if (!initialised_) {
    try_initialise(s);
    return;
  }
  imu_.push_back(s);
  const ImuSample& prev = imu_[imu_.size() - 2];
  if (s.t_s - prev.t_s > config_.imu_timeout_s) {
    propagated_.t_s = s.t_s;  // nothing to integrate across a silence: coast on the last state
    return;
  }
  step(propagated_, prev, s, accel_bias_, gyro_bias_);
}

// Whether the samples around [t_from, t_to] leave a gap longer than the IMU timeout (including a
// silence that lasts beyond t_to).
bool VisualInertialOdometry::imu_silent_within(double t_from, double t_to) const {
  if (t_to - imu_.back().t_s > config_.imu_timeout_s) return true;
  for (size_t k = 1; k < imu_.size(); ++k) {
    if (imu_[k].t_s < t_from || imu_[k - 1].t_s > t_to) continue;
    if (imu_[k].t_s - imu_[k - 1].t_s > config_.imu_timeout_s) return true;
  }
  return false;
}

void VisualInertialOdometry::try_initialise(const ImuSample& s) {
  init_.add(s);  // refuses a non-finite sample before it is kept
  imu_.push_back(s);
  prune_imu(s.t_s - config_.init.window_s - 0.1);
  if (s.t_s - imu_.front().t_s < config_.init.window_s) {
    init_why_not_ = "averaging the IMU while holding still";
    return;
  }
  const StaticInitResult r = init_.result(yaw_start_rad_);
  if (!r.ready) {
    init_why_not_ = r.why_not;
    return;
  }
  propagated_ = NavState{s.t_s, p_world_start_, Vec3::Zero(), r.q_world_body};
  accel_bias_ = r.accel_bias;
  gyro_bias_ = r.gyro_bias;
  initialised_ = true;
  prune_imu(s.t_s - 0.1);
}

void VisualInertialOdometry::add_frame(const VisualFrame& frame) {
  if (!initialised_ || imu_.empty()) return;
  if (last_frame_t_s_ >= 0.0 && !(frame.t_s > last_frame_t_s_)) return;  // a repeated frame
  last_frame_t_s_ = frame.t_s;
  if (window_->empty()) {
    if (frame.t_s < propagated_.t_s - 0.1) return;  // older than the initialisation
    window_->start(frame, FrameParams::from(dead_reckoned_at(frame.t_s), accel_bias_, gyro_bias_),
                   start_sigmas());
  } else if (restart_window_) {
    // The camera was not believed: a fresh window on probation, at the IMU's dead-reckoned state.
    window_->start(frame, FrameParams::from(dead_reckoned_at(frame.t_s), accel_bias_, gyro_bias_),
                   restart_sigmas());
  } else {
    if (!(frame.t_s > window_->newest_t_s())) return;
    const FrameParams& newest = window_->newest();
    const ImuPreintegration imu =
        preintegrate(window_->newest_t_s(), frame.t_s, newest.accel_bias(), newest.gyro_bias());
    if (frame.t_s - window_->newest_t_s() > config_.frame_timeout_s) {
      // After a blackout the window's landmarks are out of view and its newest frame is long
      // past: start a new window at the IMU's prediction (the pose carries on without a jump)
      // rather than join the new features to stale frames through one long IMU factor.
      const NavState x = imu.predict(newest.nav(window_->newest_t_s()));
      window_->start(frame, FrameParams::from(x, newest.accel_bias(), newest.gyro_bias()),
                     restart_sigmas());
      believed_.clear();  // a rewind must not reach back across the blackout
    } else {
      window_->add(frame, imu);
    }
  }
  const WindowStats& w = window_->stats();
  last_constraints_ = w.newest_constraints;
  last_reprojection_rms_px_ = w.reprojection_rms_px;
  if (judge_consistency(frame.t_s, w)) {
    repropagate_from_window();
  } else {
    // The estimate dead-reckons on (add_imu).
    prune_imu(window_->newest_t_s() - config_.distrust_rewind_s - 0.1);
  }
  int with_depth = 0;
  for (const FeatureObservation& f : frame.features) with_depth += f.depth_m > 0.0 ? 1 : 0;
  log::debug("vio t=" + text::format_number("%.3f", frame.t_s) +
             " features=" + std::to_string(frame.features.size()) +
             " tracked=" + std::to_string(frame.tracked) + " depth=" + std::to_string(with_depth) +
             " constraints=" + std::to_string(w.newest_constraints) + " landmarks=" +
             std::to_string(w.landmarks) + " triangulated=" + std::to_string(w.triangulated) +
             " outliers=" + std::to_string(w.outliers_dropped) +
             " reproj_px=" + text::significant3(w.reprojection_rms_px) +
             " imu_chi2=" + text::significant3(w.newest_imu_chi2) +
             " window_chi2=" + text::significant3(w.window_imu_chi2) + " shift_m=" +
             text::significant3(w.max_frame_shift_m) + " iters=" + std::to_string(w.iterations));
}

// Whether the believed window has been starved of observations too long. Leaky: the time after
// a starved frame adds, the time after a good one pays it back, so the occasional good frame in a
// blur (2.5 m/s: 5-14 observations per frame) or among a textureless wall's few false tracks
// does not restart the count as it restarts the health's degraded clock. Counted only while the
// camera is believed; a probation has its own test (judge_consistency).
bool VisualInertialOdometry::count_starvation(double t_s, const WindowStats& w) {
  const double dt = last_judged_t_s_ < 0.0 ? 0.0 : t_s - last_judged_t_s_;
  last_judged_t_s_ = t_s;
  const bool was_starved = last_starved_;
  last_starved_ = w.newest_constraints < config_.min_features;
  if (!camera_believed_) {
    starved_debt_s_ = 0.0;
    starved_since_s_ = -1.0;
    return false;
  }
  starved_debt_s_ = was_starved ? starved_debt_s_ + dt : std::max(0.0, starved_debt_s_ - dt);
  if (starved_debt_s_ == 0.0) starved_since_s_ = -1.0;
  if (starved_since_s_ < 0.0 && starved_debt_s_ > 0.0) starved_since_s_ = t_s;
  return starved_debt_s_ > config_.lost_after_s;
}

// The camera is no longer believed: dead-reckon on the IMU from the oldest believed state kept
// (the solves just before may have begun to follow false features already; at 1.5 m/s the one
// before a trip carried 12.6), and the next frame starts a fresh window on probation.
void VisualInertialOdometry::stop_believing_camera(double t_s, const std::string& reason) {
  if (!believed_.empty()) propagate_from(believed_.front());
  believed_.clear();  // from before the trip: a later trip must not rewind to them
  camera_believed_ = false;
  distrusted_since_s_ = t_s;
  distrust_reason_ = reason;
  restart_window_ = true;
  consistent_since_s_ = -1.0;
}

// A solve that leaves the window's IMU factors far outside their noise means the features
// contradict the IMU: on a textureless wall the front end's "features" are sensor noise and
// lighting that move with the camera, so they say the vehicle stands still while it flies on.
// Such a solve (estimation.vio.consistency_chi2 and consistency_shift) stops the camera being
// believed: the estimate dead-reckons on the IMU from the last believed state and is lost (the
// mission stops on it), and each next frame starts a fresh window there, believed again once it
// stayed consistent with enough observations for estimation.vio.rejoin_after. Returns whether the
// estimate follows this solve.
bool VisualInertialOdometry::judge_consistency(double t_s, const WindowStats& w) {
  const bool imu_disagrees = w.window_imu_chi2 > config_.consistency_chi2;
  const bool reprojection_disagrees = w.reprojection_rms_px > config_.consistency_reproj_px;
  const bool contradicts = imu_disagrees || reprojection_disagrees;
  // A believed window trips only if the solve also moved frames it had already placed: on a
  // correct estimate one solve can spike in chi2 alone (the fresh set's world 58: 30, moving
  // them 1.2 mm), while the textureless wall drags them 13-75 mm on its first.
  const bool trips = contradicts && w.max_frame_shift_m > config_.consistency_shift_m;
  const bool starved = count_starvation(t_s, w);
  if (camera_believed_ && trips) {
    const std::string why = imu_disagrees
                                ? "window chi2 " + text::significant3(w.window_imu_chi2) + " > " +
                                      text::significant3(config_.consistency_chi2)
                                : "newest frame's reprojection RMS " +
                                      text::significant3(w.reprojection_rms_px) + " px > " +
                                      text::significant3(config_.consistency_reproj_px) + " px";
    stop_believing_camera(t_s, "the camera contradicts the IMU (" + why + ", placed frames moved " +
                                   text::significant3(w.max_frame_shift_m) + " m)");
  } else if (camera_believed_ && starved) {
    stop_believing_camera(t_s, "fewer than " + std::to_string(config_.min_features) +
                                   " landmark observations per frame for " +
                                   text::significant3(t_s - starved_since_s_) + " s");
    return false;  // the next frame starts a fresh window
  }
  if (camera_believed_) return true;
  // On probation any contradiction starts a fresh window; the probation needs the IMU's
  // agreement, and over a silent IMU the window's factors are widened and agree with anything.
  restart_window_ = contradicts;
  if (restart_window_ || w.newest_constraints < config_.min_features ||
      imu_silent_within(t_s - config_.frame_timeout_s, t_s)) {
    consistent_since_s_ = -1.0;
    return false;
  }
  if (consistent_since_s_ < 0.0) consistent_since_s_ = t_s;
  camera_believed_ = t_s - consistent_since_s_ >= config_.rejoin_after_s;
  return camera_believed_;
}

// The propagated state at t_s: integrated on to a later time, or moved back along its velocity
// to a frame stamped a few milliseconds before the last IMU sample.
NavState VisualInertialOdometry::dead_reckoned_at(double t_s) const {
  NavState x = propagated_;
  if (t_s > x.t_s) return preintegrate(x.t_s, t_s, accel_bias_, gyro_bias_).predict(x);
  x.p_world_body -= x.v_world * (x.t_s - t_s);
  x.t_s = t_s;
  return x;
}

ImuPreintegration VisualInertialOdometry::preintegrate(double t_from, double t_to, const Vec3& ba,
                                                       const Vec3& bg) const {
  ImuPreintegration m(sample_at(t_from), ba, bg, config_.imu);
  for (const ImuSample& s : imu_) {
    if (s.t_s > t_from && s.t_s < t_to) m.add(s);
  }
  m.add(sample_at(t_to));
  // The IMU fell silent inside the interval: sample_at() held its last sample, which is a guess,
  // so the window leans on the features for this step (a pose the mission can still stop on).
  if (imu_silent_within(t_from, t_to)) m.widen(kSilentImuWidening);
  return m;
}

// The IMU at t_s, interpolated between the samples around it (held beyond the ends).
ImuSample VisualInertialOdometry::sample_at(double t_s) const {
  if (t_s <= imu_.front().t_s) return lerp(imu_.front(), imu_.front(), t_s);
  for (size_t k = 1; k < imu_.size(); ++k) {
    if (imu_[k].t_s >= t_s) return lerp(imu_[k - 1], imu_[k], t_s);
  }
  return lerp(imu_.back(), imu_.back(), t_s);
}

void VisualInertialOdometry::repropagate_from_window() {
  const double t_n = window_->newest_t_s();
  const FrameParams& x = window_->newest();
  believed_.push_back({x.nav(t_n), x.accel_bias(), x.gyro_bias()});
  while (believed_.size() > 1 && believed_[1].x.t_s < t_n - config_.distrust_rewind_s) {
    believed_.pop_front();
  }
  propagate_from(believed_.back());
  prune_imu(std::min(believed_.front().x.t_s, t_n - config_.distrust_rewind_s) - 0.1);
}

// The estimate from a believed state on: its biases, and the IMU samples since integrated on.
void VisualInertialOdometry::propagate_from(const BelievedState& b) {
  accel_bias_ = b.accel_bias;
  gyro_bias_ = b.gyro_bias;
  propagated_ = b.x;
  ImuSample prev = sample_at(b.x.t_s);
  for (const ImuSample& s : imu_) {
    if (s.t_s <= b.x.t_s) continue;
    if (s.t_s - prev.t_s <= config_.imu_timeout_s) {
      step(propagated_, prev, s, accel_bias_, gyro_bias_);
    } else {
      propagated_.t_s = s.t_s;  // across a silence: coast
    }
    prev = s;
  }
}

void VisualInertialOdometry::prune_imu(double keep_from_s) {
  while (imu_.size() > 2 && imu_[1].t_s < keep_from_s) imu_.pop_front();
}

std::vector<FeaturePrediction> VisualInertialOdometry::predict_features(
    double t_s, const CameraIntrinsics& k, const CameraExtrinsics& e) const {
  std::vector<FeaturePrediction> out;
  if (!initialised_ || window_->empty()) return out;
  const double ahead = t_s - propagated_.t_s;  // a frame is stamped mid-exposure, near the sample
  const Vec3 p_wb = propagated_.p_world_body + propagated_.v_world * ahead;
  const Mat3 R_cw = (propagated_.q_world_body.toRotationMatrix() * e.R_body_cam).transpose();
  const Vec3 p_wc = p_wb + propagated_.q_world_body * e.p_body_cam;
  for (const auto& [id, p_world] : window_->landmark_positions()) {
    const Vec3 c = R_cw * (p_world - p_wc);
    if (c.z() < 0.1) continue;
    out.push_back({id, k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy});
  }
  return out;
}

PoseEstimate VisualInertialOdometry::estimate(double t_s) {
  PoseEstimate out;
  if (!initialised_) {
    out.state.t_s = t_s;
    out.state.p_world_body = p_world_start_;
    if (!imu_.empty()) {
      out.state.q_world_body = level_from(imu_.back().specific_force_body, yaw_start_rad_);
      out.state.w_body = imu_.back().w_body;
    }
    out.healthy = false;
    const double imu_gap = imu_.empty() ? 0.0 : t_s - imu_.back().t_s;
    out.health = "initialising: " + (imu_gap > config_.imu_timeout_s
                                         ? "IMU silent for " + text::significant3(imu_gap) + " s"
                                         : init_why_not_);
    return out;
  }
  out.state.t_s = t_s;
  const double ahead = std::max(0.0, t_s - propagated_.t_s);
  out.state.p_world_body = propagated_.p_world_body + propagated_.v_world * ahead;
  out.state.v_world = propagated_.v_world;
  out.state.q_world_body = propagated_.q_world_body;
  // A silent IMU's last rate is stale: report none rather than a wrong one to the controller.
  const bool silent = t_s - imu_.back().t_s > config_.imu_timeout_s;
  out.state.w_body = silent ? Vec3::Zero() : Vec3(imu_.back().w_body - gyro_bias_);
  out.landmark_observations = last_constraints_;
  out.reprojection_rms_px = last_reprojection_rms_px_;
  update_health(t_s, out);
  return out;
}

void VisualInertialOdometry::update_health(double t_s, PoseEstimate& out) {
  const double imu_gap = t_s - imu_.back().t_s;
  if (imu_gap > config_.imu_timeout_s) {
    out.healthy = false;
    out.health = "lost: IMU silent for " + text::significant3(imu_gap) + " s";
    return;
  }
  if (!camera_believed_) {
    out.healthy = false;
    out.health = "lost: " + distrust_reason_ + "; on the IMU alone for " +
                 text::significant3(t_s - distrusted_since_s_) + " s";
    return;
  }
  std::string why;
  const double frame_gap = last_frame_t_s_ < 0.0 ? 1e9 : t_s - last_frame_t_s_;
  if (window_->empty() || frame_gap > config_.frame_timeout_s) {
    why = window_->empty() ? "no camera frame yet"
                           : "no camera frame for " + text::significant3(frame_gap) + " s";
  } else if (last_constraints_ < config_.min_features) {
    why = std::to_string(last_constraints_) + " landmark observations (fewer than " +
          std::to_string(config_.min_features) + ")";
  }
  if (why.empty()) {
    degraded_since_s_ = -1.0;
    out.health = "ok";
    return;
  }
  if (degraded_since_s_ < 0.0) degraded_since_s_ = t_s;
  const double degraded_for = t_s - degraded_since_s_;
  out.healthy = degraded_for <= config_.lost_after_s;
  out.health = (out.healthy ? "degraded: " : "lost: ") + why;
}

}  // namespace tunnelfly::estimation
