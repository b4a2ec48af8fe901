#include "vehicle/estimation/sliding_window.h"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <cmath>

namespace tunnelfly::estimation {
namespace {

// A bias estimate further than this from the one a preintegration was integrated with makes its
// first-order correction too coarse: integrate again (VINS-Mono re-propagates likewise).
constexpr double kRepropagateAccelBias = 0.05;  // [m/s^2]
constexpr double kRepropagateGyroBias = 0.005;  // [rad/s]

Vec3 landmark_from_depth(const FeatureObservation& f, const CameraExtrinsics& ext,
                         const FrameParams& x) {
  const Vec3 p_cam = f.depth_m * Vec3(f.x_norm, f.y_norm, 1.0);
  const NavState s = x.nav(0.0);
  return s.p_world_body + s.q_world_body * (ext.p_body_cam + ext.R_body_cam * p_cam);
}

}  // namespace

SlidingWindow::SlidingWindow(const VioConfig& config) : config_(config) {}
SlidingWindow::~SlidingWindow() = default;

void SlidingWindow::start(const VisualFrame& frame, const FrameParams& x, const Vec15& sigmas) {
  frames_.clear();
  landmarks_.clear();
  pending_.clear();
  stats_ = {};
  prior_ = independent_prior(x, sigmas);
  push_frame(frame, x, nullptr);
  associate(frame);
  measure_newest();
}

void SlidingWindow::add(const VisualFrame& frame, const ImuPreintegration& imu) {
  const FrameParams& last = newest();
  const NavState predicted = imu.predict(last.nav(newest_t_s()));
  push_frame(frame, FrameParams::from(predicted, last.accel_bias(), last.gyro_bias()),
             std::make_unique<ImuPreintegration>(imu));
  associate(frame);
  repropagate_if_biases_moved();
  std::vector<FrameParams> states_before;
  for (const Frame& f : frames_) states_before.push_back(f.x);
  solve();
  drop_outliers();
  measure_newest();
  measure_consistency(states_before);

  while (static_cast<int>(frames_.size()) > config_.window_size) {
    if (second_newest_is_keyframe()) {
      marginalize_oldest();
    } else {
      drop_second_newest();
    }
  }
  stats_.frames = static_cast<int>(frames_.size());
}

void SlidingWindow::push_frame(const VisualFrame& frame, const FrameParams& x,
                               std::unique_ptr<ImuPreintegration> imu) {
  Frame f;
  f.serial = next_serial_++;
  f.t_s = frame.t_s;
  f.x = x;
  f.imu_from_previous = std::move(imu);
  f.extrinsics = frame.extrinsics;
  f.focal_px = frame.focal_px > 0.0 ? frame.focal_px : 1.0;
  frames_.push_back(std::move(f));
}

// Known features add an observation; a new one becomes a landmark where its depth is trusted, and
// waits for triangulation where it has none.
void SlidingWindow::associate(const VisualFrame& frame) {
  const Frame& f = frames_.back();
  stats_.triangulated = 0;
  for (const FeatureObservation& obs : frame.features) {
    auto it = landmarks_.find(obs.id);
    if (it != landmarks_.end()) {
      it->second.observations.push_back({f.serial, obs});
      continue;
    }
    if (!(obs.depth_m >= config_.min_depth_m && obs.depth_m <= config_.max_depth_m)) {
      pending_[obs.id].push_back({f.serial, obs});
      try_triangulate(obs.id);
      continue;
    }
    Landmark l;
    const Vec3 p = landmark_from_depth(obs, f.extrinsics, f.x);
    l.p_world = {p.x(), p.y(), p.z()};
    auto earlier = pending_.find(obs.id);  // its depth-less observations still constrain poses
    if (earlier != pending_.end()) {
      l.observations = std::move(earlier->second);
      pending_.erase(earlier);
    }
    l.observations.push_back({f.serial, obs});
    landmarks_.emplace(obs.id, std::move(l));
  }
}

// The midpoint of the closest approach of the rays from the feature's oldest and newest
// observation in the window, at the frames' current estimates. Refused while the rays meet at
// less than triangulation_min_angle (the depth along them is then ill-conditioned) or the point
// lies outside [min_depth, max_depth] along either ray.
void SlidingWindow::try_triangulate(int64_t id) {
  std::vector<Observation>& obs = pending_[id];
  if (obs.size() < 2) return;
  const Frame* a = frame_by_serial(obs.front().frame_serial);
  const Frame* b = frame_by_serial(obs.back().frame_serial);
  if (a == nullptr || b == nullptr) return;
  auto ray = [](const Frame& f, const FeatureObservation& o, Vec3* origin) -> Vec3 {
    const NavState s = f.x.nav(0.0);
    *origin = s.p_world_body + s.q_world_body * f.extrinsics.p_body_cam;
    return (s.q_world_body * (f.extrinsics.R_body_cam * Vec3(o.x_norm, o.y_norm, 1.0)))
        .normalized();
  };
  Vec3 ca, cb;
  const Vec3 da = ray(*a, obs.front().feature, &ca), db = ray(*b, obs.back().feature, &cb);
  const double cos_angle = da.dot(db);
  if (cos_angle > std::cos(config_.triangulation_min_angle_rad)) return;
  // Minimise |ca + s da - (cb + t db)|: the 2x2 normal equations of the two ray lengths.
  const Vec3 w = ca - cb;
  const double denom = 1.0 - cos_angle * cos_angle;
  const double s = (cos_angle * db.dot(w) - da.dot(w)) / denom;
  const double t = (db.dot(w) - cos_angle * da.dot(w)) / denom;
  const double z_a =
      s * da.dot(a->x.nav(0.0).q_world_body * (a->extrinsics.R_body_cam * Vec3::UnitZ()));
  const double z_b =
      t * db.dot(b->x.nav(0.0).q_world_body * (b->extrinsics.R_body_cam * Vec3::UnitZ()));
  for (double z : {z_a, z_b}) {
    if (!(z >= config_.min_depth_m && z <= config_.max_depth_m)) return;
  }
  const Vec3 p = 0.5 * (ca + s * da + cb + t * db);
  Landmark l;
  l.p_world = {p.x(), p.y(), p.z()};
  l.observations = std::move(obs);
  pending_.erase(id);
  landmarks_.emplace(id, std::move(l));
  ++stats_.triangulated;
}

void SlidingWindow::repropagate_if_biases_moved() {
  for (size_t k = 1; k < frames_.size(); ++k) {
    ImuPreintegration& m = *frames_[k].imu_from_previous;
    const FrameParams& from = frames_[k - 1].x;
    if ((from.accel_bias() - m.accel_bias()).norm() > kRepropagateAccelBias ||
        (from.gyro_bias() - m.gyro_bias()).norm() > kRepropagateGyroBias) {
      m.repropagate(from.accel_bias(), from.gyro_bias());
    }
  }
}

std::vector<std::pair<int64_t, Vec3>> SlidingWindow::landmark_positions() const {
  std::vector<std::pair<int64_t, Vec3>> out;
  out.reserve(landmarks_.size());
  for (const auto& [id, l] : landmarks_) {
    out.emplace_back(id, Vec3(l.p_world[0], l.p_world[1], l.p_world[2]));
  }
  return out;
}

// Serials rise along the window but have gaps where a frame was dropped.
size_t SlidingWindow::index_of(int64_t serial) const {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), serial,
                                   [](const Frame& f, int64_t s) { return f.serial < s; });
  return static_cast<size_t>(it - frames_.begin());
}

const SlidingWindow::Frame* SlidingWindow::frame_by_serial(int64_t serial) const {
  const size_t k = index_of(serial);
  if (k >= frames_.size() || frames_[k].serial != serial) return nullptr;
  return &frames_[k];
}

double SlidingWindow::sigma_norm(const Frame& f) const {
  return config_.pixel_sigma_px / f.focal_px;
}

double SlidingWindow::sigma_depth(double depth_m) const {
  return config_.depth_sigma_1m_m * std::max(depth_m, config_.min_depth_m);
}

// Ceres orders the blocks of each elimination group by their addresses, and the order changes
// the solution's rounding: the solve works on contiguous copies (frames in window order,
// landmarks in id order), so the same inputs give the same flight on every run.
void SlidingWindow::solve() {
  std::vector<FrameParams> x;
  x.reserve(frames_.size());
  for (const Frame& f : frames_) x.push_back(f.x);
  std::vector<Landmark*> used;
  for (auto& [id, l] : landmarks_) {
    if (l.observations.size() >= 2) used.push_back(&l);  // one observation says nothing of poses
  }
  std::vector<std::array<double, 3>> p(used.size());
  for (size_t k = 0; k < used.size(); ++k) p[k] = used[k]->p_world;
  run_solver(x, used, p);
  for (size_t k = 0; k < frames_.size(); ++k) {
    frames_[k].x = x[k];
    Eigen::Map<Eigen::Vector4d>(frames_[k].x.q.data()).normalize();  // unit to round-off
  }
  for (size_t k = 0; k < used.size(); ++k) used[k]->p_world = p[k];
  stats_.landmarks = static_cast<int>(used.size());
}

void SlidingWindow::run_solver(std::vector<FrameParams>& x, const std::vector<Landmark*>& used,
                               std::vector<std::array<double, 3>>& p) {
  static ceres::EigenQuaternionManifold quaternion;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss huber(config_.huber_sigmas);
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (FrameParams& f : x) {
    problem.AddParameterBlock(f.p.data(), 3);
    problem.AddParameterBlock(f.q.data(), 4, &quaternion);
    problem.AddParameterBlock(f.vb.data(), 9);
    for (double* b : {f.p.data(), f.q.data(), f.vb.data()}) ordering->AddElementToGroup(b, 1);
  }
  problem.AddResidualBlock(make_prior_factor(prior_), nullptr, x[0].p.data(), x[0].q.data(),
                           x[0].vb.data());
  for (size_t k = 1; k < x.size(); ++k) {
    problem.AddResidualBlock(make_imu_factor(*frames_[k].imu_from_previous), nullptr,
                             x[k - 1].p.data(), x[k - 1].q.data(), x[k - 1].vb.data(),
                             x[k].p.data(), x[k].q.data(), x[k].vb.data());
  }
  for (size_t k = 0; k < used.size(); ++k) {
    problem.AddParameterBlock(p[k].data(), 3);
    ordering->AddElementToGroup(p[k].data(), 0);
    for (const Observation& o : used[k]->observations) {
      const size_t i = index_of(o.frame_serial);
      const Frame& f = frames_[i];
      problem.AddResidualBlock(make_feature_factor(o.feature, f.extrinsics, sigma_norm(f),
                                                   sigma_depth(o.feature.depth_m)),
                               &huber, x[i].p.data(), x[i].q.data(), p[k].data());
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.linear_solver_ordering.reset(ordering);
  options.max_num_iterations = config_.max_iterations;
  options.function_tolerance = config_.function_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  stats_.iterations = static_cast<int>(summary.iterations.size());
}

void SlidingWindow::drop_outliers() {
  int dropped = 0;
  for (auto& [id, l] : landmarks_) {
    if (l.observations.size() < 2) continue;
    const Vec3 p(l.p_world[0], l.p_world[1], l.p_world[2]);
    auto bad = [&](const Observation& o) {
      const Frame& f = *frame_by_serial(o.frame_serial);
      const Vec3 r = feature_residual(o.feature, f.extrinsics, sigma_norm(f),
                                      sigma_depth(o.feature.depth_m), f.x, p);
      return !(r.norm() <= config_.outlier_sigmas);
    };
    const size_t before = l.observations.size();
    l.observations.erase(std::remove_if(l.observations.begin(), l.observations.end(), bad),
                         l.observations.end());
    dropped += static_cast<int>(before - l.observations.size());
  }
  std::erase_if(landmarks_, [](const auto& kv) { return kv.second.observations.empty(); });
  stats_.outliers_dropped = dropped;
}

void SlidingWindow::measure_newest() {
  const Frame& f = frames_.back();
  int n = 0;
  double sum_px2 = 0.0, sum_d2 = 0.0;
  int n_depth = 0;
  for (const auto& [id, l] : landmarks_) {
    if (l.observations.size() < 2 || l.observations.back().frame_serial != f.serial) continue;
    const FeatureObservation& obs = l.observations.back().feature;
    const Vec3 r = feature_residual(obs, f.extrinsics, sigma_norm(f), sigma_depth(obs.depth_m), f.x,
                                    Vec3(l.p_world[0], l.p_world[1], l.p_world[2]));
    ++n;
    sum_px2 += r.head<2>().squaredNorm() * config_.pixel_sigma_px * config_.pixel_sigma_px;
    if (obs.depth_m > 0.0) {
      sum_d2 += std::pow(r.z() * sigma_depth(obs.depth_m), 2);
      ++n_depth;
    }
  }
  stats_.frames = static_cast<int>(frames_.size());
  stats_.newest_constraints = n;
  stats_.reprojection_rms_px = n > 0 ? std::sqrt(sum_px2 / n) : 0.0;
  stats_.depth_rms_m = n_depth > 0 ? std::sqrt(sum_d2 / n_depth) : 0.0;
}

// How well the solve agrees with the IMU (its factors' whitened squared residuals) and how far it
// moved the frames it had already placed (the newest was only predicted). The window's IMU chi2
// is the VIO's consistency gate (estimation.vio.consistency_chi2); the rest are debug figures.
void SlidingWindow::measure_consistency(const std::vector<FrameParams>& states_before) {
  const size_t n = frames_.size();
  stats_.newest_imu_chi2 =
      imu_chi2(*frames_[n - 1].imu_from_previous, frames_[n - 2].x, frames_[n - 1].x);
  stats_.window_imu_chi2 = 0.0;
  for (size_t k = 1; k < n; ++k) {
    stats_.window_imu_chi2 +=
        imu_chi2(*frames_[k].imu_from_previous, frames_[k - 1].x, frames_[k].x);
  }
  stats_.max_frame_shift_m = 0.0;
  for (size_t k = 0; k + 1 < n; ++k) {
    const Vec3 d = Eigen::Map<const Vec3>(frames_[k].x.p.data()) -
                   Eigen::Map<const Vec3>(states_before[k].p.data());
    stats_.max_frame_shift_m = std::max(stats_.max_frame_shift_m, d.norm());
  }
}

void SlidingWindow::marginalize_oldest() {
  Frame& oldest = frames_[0];
  Frame& next = frames_[1];
  prior_ = marginalize_first(prior_, *next.imu_from_previous, oldest.x, next.x);
  erase_observations_of(oldest.serial);
  next.imu_from_previous.reset();
  frames_.pop_front();
  ++stats_.keyframes_marginalized;
}

void SlidingWindow::erase_observations_of(int64_t serial) {
  auto of_serial = [serial](const Observation& o) { return o.frame_serial == serial; };
  for (auto& [id, l] : landmarks_) std::erase_if(l.observations, of_serial);
  std::erase_if(landmarks_, [](const auto& kv) { return kv.second.observations.empty(); });
  for (auto& [id, o] : pending_) std::erase_if(o, of_serial);
  std::erase_if(pending_, [](const auto& kv) { return kv.second.empty(); });
}

// VINS-Mono's rule, on the second-newest frame against the keyframe before it: a keyframe if the
// features they share moved by keyframe_parallax_px on average, or fewer than half of its features
// are shared (the view changed), or keyframe_max_interval_s passed (biases and IMU noise grow with
// the interval a preintegration spans).
bool SlidingWindow::second_newest_is_keyframe() const {
  const Frame& f = frames_[frames_.size() - 2];
  const Frame& before = frames_[frames_.size() - 3];
  if (f.t_s - before.t_s >= config_.keyframe_max_interval_s) return true;
  int seen = 0, shared = 0;
  double parallax_norm = 0.0;
  for (const auto& [id, l] : landmarks_) {
    const FeatureObservation* in_f = nullptr;
    const FeatureObservation* in_before = nullptr;
    for (const Observation& o : l.observations) {
      if (o.frame_serial == f.serial) in_f = &o.feature;
      if (o.frame_serial == before.serial) in_before = &o.feature;
    }
    if (in_f == nullptr) continue;
    ++seen;
    if (in_before == nullptr) continue;
    ++shared;
    parallax_norm += std::hypot(in_f->x_norm - in_before->x_norm, in_f->y_norm - in_before->y_norm);
  }
  if (shared == 0 || 2 * shared < seen) return true;
  return parallax_norm / shared * f.focal_px >= config_.keyframe_parallax_px;
}

// The second-newest frame goes without a prior: its IMU interval is joined to the newest frame's
// (the IMU information is kept whole) and its visual observations are dropped.
void SlidingWindow::drop_second_newest() {
  const size_t k = frames_.size() - 2;
  frames_[k].imu_from_previous->append(*frames_[k + 1].imu_from_previous);
  frames_[k + 1].imu_from_previous = std::move(frames_[k].imu_from_previous);
  erase_observations_of(frames_[k].serial);
  frames_.erase(frames_.begin() + static_cast<std::ptrdiff_t>(k));
  ++stats_.frames_dropped;
}

}  // namespace tunnelfly::estimation
