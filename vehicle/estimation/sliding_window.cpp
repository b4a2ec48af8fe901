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
  solve();
  drop_outliers();
  measure_newest();
  while (static_cast<int>(frames_.size()) > config_.window_size) marginalize_oldest();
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

// Known features add an observation; a new one becomes a landmark where its depth is trusted.
void SlidingWindow::associate(const VisualFrame& frame) {
  const Frame& f = frames_.back();
  for (const FeatureObservation& obs : frame.features) {
    auto it = landmarks_.find(obs.id);
    if (it != landmarks_.end()) {
      it->second.observations.push_back({f.serial, obs});
      continue;
    }
    if (!(obs.depth_m >= config_.min_depth_m && obs.depth_m <= config_.max_depth_m)) continue;
    Landmark l;
    const Vec3 p = landmark_from_depth(obs, f.extrinsics, f.x);
    l.p_world = {p.x(), p.y(), p.z()};
    l.observations.push_back({f.serial, obs});
    landmarks_.emplace(obs.id, std::move(l));
  }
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

const SlidingWindow::Frame* SlidingWindow::frame_by_serial(int64_t serial) const {
  const int64_t k = serial - frames_.front().serial;
  if (k < 0 || k >= static_cast<int64_t>(frames_.size())) return nullptr;
  return &frames_[static_cast<size_t>(k)];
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
      const size_t i = static_cast<size_t>(o.frame_serial - frames_.front().serial);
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

void SlidingWindow::marginalize_oldest() {
  Frame& oldest = frames_[0];
  Frame& next = frames_[1];
  prior_ = marginalize_first(prior_, *next.imu_from_previous, oldest.x, next.x);
  const int64_t gone = oldest.serial;
  for (auto& [id, l] : landmarks_) {
    std::erase_if(l.observations, [gone](const Observation& o) { return o.frame_serial == gone; });
  }
  std::erase_if(landmarks_, [](const auto& kv) { return kv.second.observations.empty(); });
  next.imu_from_previous.reset();
  frames_.pop_front();
}

}  // namespace tunnelfly::estimation
