#include "vehicle/estimation/static_initializer.h"

#include <cmath>
#include <stdexcept>

#include "common/text/number_format.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kGravityMps2 = kGravity;  // the world's standard gravity (common/math/types.h)

struct MeanStd {
  Vec3 mean = Vec3::Zero();
  Vec3 std = Vec3::Zero();
};

template <typename Get>
MeanStd mean_std(const std::deque<ImuSample>& samples, Get get) {
  MeanStd m;
  for (const ImuSample& s : samples) m.mean += get(s);
  m.mean /= static_cast<double>(samples.size());
  for (const ImuSample& s : samples) m.std += (get(s) - m.mean).cwiseAbs2();
  m.std = (m.std / static_cast<double>(samples.size())).cwiseSqrt();
  return m;
}

}  // namespace

StaticInitializer::StaticInitializer(const StaticInitConfig& config) : config_(config) {}

void StaticInitializer::add(const ImuSample& sample) {
  if (!std::isfinite(sample.t_s) || !sample.specific_force_body.allFinite() ||
      !sample.w_body.allFinite()) {
    throw std::invalid_argument("StaticInitializer: IMU sample at t = " +
                                text::format_number("%g", sample.t_s) + " s is not finite");
  }
  if (!window_.empty() && !(sample.t_s > window_.back().t_s)) {
    throw std::invalid_argument(
        "StaticInitializer: sample at t = " + text::format_number("%.6f", sample.t_s) +
        " s is not later than the last");
  }
  window_.push_back(sample);
  while (window_.size() > 2 && window_.back().t_s - window_[1].t_s >= config_.window_s) {
    window_.pop_front();
  }
}

StaticInitResult StaticInitializer::result(double yaw_rad) const {
  StaticInitResult r;
  const double span = window_.empty() ? 0.0 : window_.back().t_s - window_.front().t_s;
  if (span < 0.9 * config_.window_s) {
    r.why_not = "IMU window " + text::format_number("%.2f", span) + " s of " +
                text::format_number("%.2f", config_.window_s) + " s";
    return r;
  }
  const MeanStd f = mean_std(window_, [](const ImuSample& s) { return s.specific_force_body; });
  const MeanStd w = mean_std(window_, [](const ImuSample& s) { return s.w_body; });
  if (w.std.maxCoeff() > config_.max_gyro_std_radps ||
      f.std.maxCoeff() > config_.max_accel_std_mps2) {
    r.why_not = "moving: gyro std " + text::format_number("%.3f", w.std.maxCoeff()) +
                " rad/s, accel std " + text::format_number("%.3f", f.std.maxCoeff()) + " m/s^2";
    return r;
  }
  const double f_norm = f.mean.norm();
  if (std::abs(f_norm - kGravityMps2) > config_.max_gravity_error_mps2) {
    r.why_not =
        "mean specific force " + text::format_number("%.3f", f_norm) + " m/s^2 is not gravity";
    return r;
  }
  // The body's up in the world is +z: rotate the measured up (mean f) onto it, then the yaw.
  const Quat tilt = Quat::FromTwoVectors(f.mean / f_norm, Vec3::UnitZ());
  const Vec3 heading = tilt * Vec3::UnitX();
  const double tilt_yaw = std::atan2(heading.y(), heading.x());
  r.q_world_body = (Quat(Eigen::AngleAxisd(yaw_rad - tilt_yaw, Vec3::UnitZ())) * tilt).normalized();
  r.gyro_bias = w.mean;
  r.accel_bias = (f_norm - kGravityMps2) * f.mean / f_norm;
  r.ready = true;
  return r;
}

}  // namespace tunnelfly::estimation
