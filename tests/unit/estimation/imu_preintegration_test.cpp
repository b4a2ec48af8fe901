// IMU preintegration against motions whose IMU readings and end states are known in closed form,
// and two consecutive preintegrations appended against one over the whole stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "vehicle/estimation/imu_preintegration.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kRateHz = 400.0;

// A trajectory: the body's state and its acceleration in the world at time t.
struct Motion {
  std::function<NavState(double)> state;
  std::function<Vec3(double)> accel_world;
  std::function<Vec3(double)> w_body;
};

ImuSample reading(const Motion& m, double t) {
  const NavState x = m.state(t);
  ImuSample s;
  s.t_s = t;
  s.specific_force_body = x.q_world_body.conjugate() * (m.accel_world(t) - gravity_world());
  s.w_body = m.w_body(t);
  return s;
}

ImuPreintegration integrate(const Motion& m, double duration_s, const Vec3& ba = Vec3::Zero(),
                            const Vec3& bg = Vec3::Zero()) {
  ImuPreintegration pre(reading(m, 0.0), ba, bg);
  const int n = static_cast<int>(std::lround(duration_s * kRateHz));
  for (int k = 1; k <= n; ++k) pre.add(reading(m, k / kRateHz));
  return pre;
}

Quat yaw(double rad) { return Quat(Eigen::AngleAxisd(rad, Vec3::UnitZ())); }

// On a circle of radius r at rate w, facing along the velocity.
Motion circle(double r, double w) {
  Motion m;
  m.state = [=](double t) {
    NavState x;
    x.t_s = t;
    x.p_world_body = r * Vec3(std::cos(w * t), std::sin(w * t), 0.0);
    x.v_world = r * w * Vec3(-std::sin(w * t), std::cos(w * t), 0.0);
    x.q_world_body = yaw(w * t + M_PI / 2);
    return x;
  };
  m.accel_world = [=](double t) -> Vec3 {  // a Vec3, not an expression over a temporary
    return -w * w * r * Vec3(std::cos(w * t), std::sin(w * t), 0.0);
  };
  m.w_body = [=](double) { return Vec3(0.0, 0.0, w); };
  return m;
}

TEST(ImuPreintegration, AConstantAccelerationAtATiltIsIntegratedExactly) {
  const Quat tilt = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 0).normalized()));
  const Vec3 a(1.0, 0.5, -0.2);
  Motion m;
  m.state = [&](double t) {
    NavState x;
    x.t_s = t;
    x.p_world_body = 0.5 * a * t * t;
    x.v_world = a * t;
    x.q_world_body = tilt;
    return x;
  };
  m.accel_world = [&](double) { return a; };
  m.w_body = [](double) { return Vec3::Zero(); };
  const ImuPreintegration pre = integrate(m, 1.5);
  const NavState j = pre.predict(m.state(0.0));
  EXPECT_NEAR(pre.duration_s(), 1.5, 1e-12);
  EXPECT_LT((j.p_world_body - m.state(1.5).p_world_body).norm(), 1e-9);
  EXPECT_LT((j.v_world - m.state(1.5).v_world).norm(), 1e-9);
  EXPECT_LT(j.q_world_body.angularDistance(tilt), 1e-12);
}

TEST(ImuPreintegration, ACircleFlownFacingForwardEndsWhereItShould) {
  const Motion m = circle(1.5, 0.8);
  const ImuPreintegration pre = integrate(m, 2.0);
  const NavState j = pre.predict(m.state(0.0));
  const NavState truth = m.state(2.0);
  EXPECT_LT((j.p_world_body - truth.p_world_body).norm(), 1e-5) << "midpoint: ~1e-6 m";
  EXPECT_LT((j.v_world - truth.v_world).norm(), 1e-5);
  EXPECT_LT(j.q_world_body.angularDistance(truth.q_world_body), 1e-9);
}

TEST(ImuPreintegration, ABiasChangeIsFollowedToFirstOrder) {
  const Motion m = circle(1.5, 0.8);
  const Vec3 ba(0.02, -0.03, 0.01), bg(1e-3, -2e-3, 5e-4);
  const ImuPreintegration at_zero = integrate(m, 1.0);
  ImuPreintegration again = integrate(m, 1.0);
  again.repropagate(ba, bg);
  const Vec3 moved_p = again.delta_p() - at_zero.delta_p();
  const Vec3 first_order_p = at_zero.corrected_delta_p(ba, bg) - at_zero.delta_p();
  EXPECT_GT(moved_p.norm(), 5e-3) << "the bias change must matter for the test to mean anything";
  EXPECT_LT((first_order_p - moved_p).norm(), 0.02 * moved_p.norm());
  const Vec3 moved_v = again.delta_v() - at_zero.delta_v();
  EXPECT_LT((at_zero.corrected_delta_v(ba, bg) - at_zero.delta_v() - moved_v).norm(),
            0.02 * moved_v.norm());
  const double moved_q = again.delta_q().angularDistance(at_zero.delta_q());
  EXPECT_GT(moved_q, 1e-3);
  EXPECT_LT(at_zero.corrected_delta_q(bg).angularDistance(again.delta_q()), 0.02 * moved_q);
}

// A still IMU reads gravity, so an attitude error (gyro noise) tilts it into the horizontal
// velocity; along gravity only the accelerometer's own noise and bias walk remain:
//   var(v_z) = na^2 T + wa^2 T^3 / 3,   var(v_x) = var(v_z) + g^2 ng^2 T^3 / 3.
TEST(ImuPreintegration, TheVelocityVarianceOfAStillImuFollowsItsNoiseFigures) {
  Motion still;
  still.state = [](double t) {
    NavState x;
    x.t_s = t;
    return x;
  };
  still.accel_world = [](double) { return Vec3::Zero(); };
  still.w_body = [](double) { return Vec3::Zero(); };
  const ImuPreintegration pre = integrate(still, 2.0);
  const Mat15& P = pre.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-15);
  const ImuNoise n;
  const double T = 2.0, g = 9.81;
  const double var_vz = n.accel_noise_density * n.accel_noise_density * T +
                        n.accel_bias_random_walk * n.accel_bias_random_walk * T * T * T / 3.0;
  const double var_vx =
      var_vz + g * g * n.gyro_noise_density * n.gyro_noise_density * T * T * T / 3.0;
  EXPECT_NEAR(P(8, 8), var_vz, 0.02 * var_vz);
  EXPECT_NEAR(P(6, 6), var_vx, 0.02 * var_vx);
  EXPECT_NEAR(P(7, 7), var_vx, 0.02 * var_vx);
  EXPECT_GT(P(0, 0), 0.0);
  EXPECT_GT(P(3, 3), 0.0);
  EXPECT_GT(P(12, 12), 0.0);
  const ImuPreintegration longer = integrate(still, 4.0);
  EXPECT_GT(longer.covariance()(0, 0), 4.0 * P(0, 0)) << "position variance grows faster than t";
}

// Each noise term alone, where its variance has a closed form: velocity random walk of the
// accelerometer noise integrates to na^2 T^3 / 3 in position; the bias walks to w^2 T^3 / 3 in
// velocity (accelerometer) and in attitude (gyro).
TEST(ImuPreintegration, EachNoiseTermAloneHasItsClosedFormVariance) {
  ImuSample s;
  s.specific_force_body = -gravity_world();
  const double T = 2.0;
  const auto covariance = [&](const ImuNoise& noise) {
    ImuPreintegration pre(s, Vec3::Zero(), Vec3::Zero(), noise);
    for (int k = 1; k <= std::lround(T * kRateHz); ++k) {
      s.t_s = k / kRateHz;
      pre.add(s);
    }
    s.t_s = 0.0;
    return pre.covariance();
  };
  const double T3 = T * T * T / 3.0;
  const Mat15 accel_noise = covariance({1e-2, 0.0, 0.0, 0.0});
  EXPECT_NEAR(accel_noise(2, 2), 1e-4 * T3, 0.01 * 1e-4 * T3) << "position, along gravity";
  EXPECT_NEAR(accel_noise(8, 8), 1e-4 * T, 0.01 * 1e-4 * T);
  const Mat15 accel_walk = covariance({0.0, 0.0, 1e-2, 0.0});
  EXPECT_NEAR(accel_walk(8, 8), 1e-4 * T3, 0.01 * 1e-4 * T3) << "velocity from the bias walk";
  EXPECT_NEAR(accel_walk(11, 11), 1e-4 * T, 0.01 * 1e-4 * T) << "the bias itself";
  const Mat15 gyro_walk = covariance({0.0, 0.0, 0.0, 1e-3});
  EXPECT_NEAR(gyro_walk(5, 5), 1e-6 * T3, 0.01 * 1e-6 * T3) << "yaw from the gyro bias walk";
}

// The covariance against the spread of many noisy integrations of a still, level IMU: diagonal
// and the cross terms whose sign a wrong Jacobian would flip (a tilt error about y shows up as
// velocity along x; about x, along -y).
TEST(ImuPreintegration, TheCovarianceMatchesAMonteCarloOfTheNoiseItModels) {
  const ImuNoise noise{5e-3, 5e-3, 0.0, 0.0};
  const double T = 1.0;
  const int n = static_cast<int>(std::lround(T * kRateHz)), runs = 400;
  ImuSample still;
  still.specific_force_body = -gravity_world();
  const auto run = [&](std::mt19937_64* rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    const double sa = rng ? noise.accel_noise_density * std::sqrt(kRateHz) : 0.0;
    const double sg = rng ? noise.gyro_noise_density * std::sqrt(kRateHz) : 0.0;
    const auto sample = [&](int k) {
      ImuSample s = still;
      s.t_s = k / kRateHz;
      if (rng) {
        s.specific_force_body += sa * Vec3(g(*rng), g(*rng), g(*rng));
        s.w_body += sg * Vec3(g(*rng), g(*rng), g(*rng));
      }
      return s;
    };
    ImuPreintegration pre(sample(0), Vec3::Zero(), Vec3::Zero(), noise);
    for (int k = 1; k <= n; ++k) pre.add(sample(k));
    return pre;
  };
  const ImuPreintegration nominal = run(nullptr);
  std::mt19937_64 rng(3);
  Eigen::Matrix<double, 9, 9> spread = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < runs; ++r) {
    const ImuPreintegration noisy = run(&rng);
    const Eigen::AngleAxisd dtheta(nominal.delta_q().conjugate() * noisy.delta_q());
    Eigen::Matrix<double, 9, 1> e;
    e << noisy.delta_p() - nominal.delta_p(), dtheta.angle() * dtheta.axis(),
        noisy.delta_v() - nominal.delta_v();
    spread += e * e.transpose() / runs;
  }
  const Mat15& P = nominal.covariance();
  for (int i : {0, 2, 3, 5, 6, 8}) {
    EXPECT_NEAR(spread(i, i), P(i, i), 0.2 * P(i, i)) << "variance " << i;
  }
  const auto correlation = [](const auto& m, int i, int j) {
    return m(i, j) / std::sqrt(m(i, i) * m(j, j));
  };
  EXPECT_GT(correlation(P, 6, 4), 0.3);
  EXPECT_NEAR(correlation(spread, 6, 4), correlation(P, 6, 4), 0.15) << "v_x with theta_y";
  EXPECT_LT(correlation(P, 7, 3), -0.3);
  EXPECT_NEAR(correlation(spread, 7, 3), correlation(P, 7, 3), 0.15) << "v_y with theta_x";
  EXPECT_NEAR(correlation(spread, 0, 6), correlation(P, 0, 6), 0.15) << "p_x with v_x";
}

// A keyframe dropped from the window joins the two intervals around it: the first preintegration
// continued with the second's samples (which start at the first's last sample, and were integrated
// with other biases) must be the preintegration of the whole stream with the first's biases, to
// rounding: deltas, covariance, bias Jacobians and duration. The widening is the larger.
TEST(ImuPreintegration, AppendingTheNextIntervalEqualsIntegratingTheWholeStream) {
  const Motion m = circle(1.5, 0.8);
  const Vec3 ba(0.03, -0.02, 0.05), bg(2e-3, -1e-3, 4e-3);
  const ImuNoise noise{1.7e-2, 2.44e-3, 2.0e-4, 2.0e-5};
  const int n = 160, split = 67;  // 0.4 s at 400 Hz, split at an odd sample
  ImuPreintegration whole(reading(m, 0.0), ba, bg, noise);
  for (int k = 1; k <= n; ++k) whole.add(reading(m, k / kRateHz));
  const auto part = [&](int from, int to, const Vec3& a, const Vec3& g) {
    ImuPreintegration pre(reading(m, from / kRateHz), a, g, noise);
    for (int k = from + 1; k <= to; ++k) pre.add(reading(m, k / kRateHz));
    return pre;
  };
  ImuPreintegration joined = part(0, split, ba, bg);
  const ImuPreintegration later = part(split, n, ba + Vec3(0.2, 0.1, -0.3), bg + Vec3(0.01, 0, 0));
  ASSERT_GT((later.delta_p() - part(split, n, ba, bg).delta_p()).norm(), 1e-4)
      << "the later part's own biases must matter for the test to mean anything";
  joined.append(later);

  const auto rel = [](const auto& got, const auto& want) {
    return (got - want).norm() / std::max(1e-300, want.norm());
  };
  EXPECT_NEAR(joined.duration_s(), whole.duration_s(), 1e-12);
  EXPECT_NEAR(joined.duration_s(), n / kRateHz, 1e-12);
  EXPECT_LT(rel(joined.delta_p(), whole.delta_p()), 1e-12);
  EXPECT_LT(rel(joined.delta_v(), whole.delta_v()), 1e-12);
  EXPECT_LT(joined.delta_q().angularDistance(whole.delta_q()), 1e-12);
  EXPECT_GT(whole.covariance().norm(), 0.0);
  EXPECT_LT(rel(joined.covariance(), whole.covariance()), 1e-12);
  EXPECT_LT(rel(joined.dp_dba(), whole.dp_dba()), 1e-12);
  EXPECT_LT(rel(joined.dp_dbg(), whole.dp_dbg()), 1e-12);
  EXPECT_LT(rel(joined.dv_dba(), whole.dv_dba()), 1e-12);
  EXPECT_LT(rel(joined.dv_dbg(), whole.dv_dbg()), 1e-12);
  EXPECT_LT(rel(joined.dq_dbg(), whole.dq_dbg()), 1e-12);
  EXPECT_EQ(joined.accel_bias(), ba);
  EXPECT_EQ(joined.gyro_bias(), bg);
  EXPECT_EQ(joined.widening(), 1.0);
  // Its samples are the whole stream's: integrating them again agrees too.
  joined.repropagate(ba + Vec3(0.01, 0.0, 0.0), bg);
  whole.repropagate(ba + Vec3(0.01, 0.0, 0.0), bg);
  EXPECT_LT(rel(joined.delta_p(), whole.delta_p()), 1e-12);
  EXPECT_LT(rel(joined.covariance(), whole.covariance()), 1e-12);

  // The widening is the larger of the two, whichever it is.
  for (const auto& [first_w, later_w] : {std::pair{3.0, 7.0}, std::pair{7.0, 2.0}}) {
    ImuPreintegration a = part(0, split, ba, bg);
    ImuPreintegration b = part(split, n, ba, bg);
    a.widen(first_w);
    b.widen(later_w);
    a.append(b);
    EXPECT_EQ(a.widening(), std::max(first_w, later_w)) << first_w << " then " << later_w;
    EXPECT_NEAR(a.duration_s(), n / kRateHz, 1e-12);
  }
}

TEST(ImuPreintegration, SamplesOutOfOrderOrNotFiniteAreRefused) {
  ImuSample first;
  first.specific_force_body = Vec3(0, 0, 9.81);
  ImuPreintegration pre(first, Vec3::Zero(), Vec3::Zero());
  ImuSample same = first;
  EXPECT_THROW(pre.add(same), std::invalid_argument);
  ImuSample nan = first;
  nan.t_s = 0.01;
  nan.w_body.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pre.add(nan), std::invalid_argument);
  EXPECT_EQ(pre.duration_s(), 0.0) << "a refused sample changes nothing";
}

}  // namespace
}  // namespace tunnelfly::estimation
