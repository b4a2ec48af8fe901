#include "common/math/bspline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace tunnelfly {
namespace {

std::vector<Vec3> random_points(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  std::vector<Vec3> pts(n);
  for (auto& p : pts) p = Vec3(uni(rng), uni(rng), uni(rng));
  return pts;
}

// A smooth helix-like curve and its first two derivatives, used as ground truth for fit().
Vec3 helix(double t) { return Vec3(std::cos(t), std::sin(t), 0.3 * t); }
Vec3 helix_v(double t) { return Vec3(-std::sin(t), std::cos(t), 0.3); }
Vec3 helix_a(double t) { return Vec3(-std::cos(t), -std::sin(t), 0.0); }

// Passes when f throws std::invalid_argument whose message contains expected.
::testing::AssertionResult ThrowsWith(const std::function<void()>& f, const std::string& expected) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(expected) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "message '" << e.what() << "' lacks '" << expected << "'";
  }
  return ::testing::AssertionFailure() << "no std::invalid_argument thrown";
}

TEST(UniformBSpline, DerivativesMatchCentralFiniteDifferences) {
  for (int degree = 3; degree <= 5; ++degree) {
    const double dt = 0.3;
    const UniformBSpline spline(degree, dt, random_points(12, 7 + degree));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> in_segment(0.1, 0.9);  // stay off knots for d = p
    for (int trial = 0; trial < 50; ++trial) {
      const int segment = static_cast<int>(rng() % spline.num_segments());
      const double t = (segment + in_segment(rng)) * dt;
      const double h = 1e-5;
      for (int d = 1; d <= degree; ++d) {
        const Vec3 fd = (spline.evaluate(t + h, d - 1) - spline.evaluate(t - h, d - 1)) / (2 * h);
        const Vec3 analytic = spline.evaluate(t, d);
        EXPECT_LT((fd - analytic).norm(), 1e-5 * (1.0 + analytic.norm()))
            << "degree " << degree << " derivative " << d << " t " << t;
      }
    }
  }
}

TEST(UniformBSpline, EquallySpacedCollinearControlPointsGiveConstantVelocity) {
  const Vec3 origin(1.0, -2.0, 0.5), step(0.2, 0.1, -0.05);
  for (int degree : {3, 5}) {
    std::vector<Vec3> ctrl;
    for (int i = 0; i < 10; ++i) ctrl.push_back(origin + i * step);
    const double dt = 0.25;
    const UniformBSpline spline(degree, dt, ctrl);
    for (double t = 0.0; t <= spline.duration(); t += 0.037) {
      const FlatState s = spline.sample(t);
      EXPECT_LT((s.v - step / dt).norm(), 1e-12) << "t " << t;
      EXPECT_LT(s.a.norm(), 1e-10);
      EXPECT_LT(s.j.norm(), 1e-8);
    }
  }
}

TEST(UniformBSpline, DurationAndSegmentsFollowControlPointCount) {
  const UniformBSpline spline(4, 0.5, random_points(9, 3));
  EXPECT_EQ(spline.num_segments(), 5);
  EXPECT_DOUBLE_EQ(spline.duration(), 2.5);
}

TEST(UniformBSpline, ContinuousUpToDegreeMinusOneAcrossKnots) {
  // Segment k ends with weights w(1) on Q_k..Q_{k+p}; segment k+1 starts with w(0) on
  // Q_{k+1}..Q_{k+p+1}. C^{p-1} continuity means w(1) is w(0) shifted by one control point.
  for (int degree = 3; degree <= 6; ++degree) {
    for (int d = 0; d <= degree; ++d) {
      const auto end = UniformBSpline::basis_weights(degree, 1.0, d, 0.4);
      const auto start = UniformBSpline::basis_weights(degree, 0.0, d, 0.4);
      double mismatch = std::abs(end[0]) + std::abs(start[degree]);
      for (int i = 1; i <= degree; ++i) mismatch += std::abs(end[i] - start[i - 1]);
      if (d < degree) {
        EXPECT_LT(mismatch, 1e-9) << "degree " << degree << " derivative " << d;
      } else {
        EXPECT_GT(mismatch, 1.0) << "the degree-th derivative jumps at knots";
      }
    }
  }
}

TEST(UniformBSpline, PositionVelocityAccelerationContinuousOnARealSpline) {
  const double dt = 0.2;
  const UniformBSpline spline(3, dt, random_points(10, 5));
  const double eps = 1e-9;
  for (int k = 1; k < spline.num_segments(); ++k) {
    const double t = k * dt;
    for (int d = 0; d <= 2; ++d) {
      const Vec3 before = spline.evaluate(t - eps, d), after = spline.evaluate(t + eps, d);
      EXPECT_LT((before - after).norm(), 1e-6) << "knot " << k << " derivative " << d;
    }
  }
}

TEST(UniformBSpline, BasisWeightsArePartitionOfUnityAndDerivativesSumToZero) {
  for (int degree = 3; degree <= 7; ++degree) {
    for (double u : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const auto w0 = UniformBSpline::basis_weights(degree, u, 0, 0.3);
      ASSERT_EQ(static_cast<int>(w0.size()), degree + 1);
      EXPECT_NEAR(std::accumulate(w0.begin(), w0.end(), 0.0), 1.0, 1e-12);
      for (double w : w0) EXPECT_GE(w, -1e-15);
      for (int d = 1; d <= degree; ++d) {
        const auto wd = UniformBSpline::basis_weights(degree, u, d, 0.3);
        EXPECT_NEAR(std::accumulate(wd.begin(), wd.end(), 0.0), 0.0, 1e-9);
      }
    }
  }
}

TEST(UniformBSpline, CubicWeightsMatchTextbookValuesWithKnotSpanScaling) {
  const auto w = UniformBSpline::basis_weights(3, 0.0, 0, 1.0);
  EXPECT_NEAR(w[0], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[1], 4.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[2], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(w[3], 0.0, 1e-15);
  // Velocity at u = 0 is (Q2 - Q0) / (2 dt); acceleration (Q0 - 2 Q1 + Q2) / dt^2.
  const double dt = 0.5;
  const auto v = UniformBSpline::basis_weights(3, 0.0, 1, dt);
  EXPECT_NEAR(v[0], -1.0 / (2 * dt), 1e-14);
  EXPECT_NEAR(v[2], 1.0 / (2 * dt), 1e-14);
  const auto a = UniformBSpline::basis_weights(3, 0.0, 2, dt);
  EXPECT_NEAR(a[1], -2.0 / (dt * dt), 1e-13);
}

TEST(UniformBSpline, SampleHoldsEndPositionAtRestAfterTheEnd) {
  const UniformBSpline spline(3, 0.3, random_points(8, 9));
  const FlatState after = spline.sample(spline.duration() + 1.0);
  EXPECT_LT((after.p - spline.evaluate(spline.duration(), 0)).norm(), 1e-12);
  EXPECT_EQ(after.v, Vec3::Zero());
  const FlatState before = spline.sample(-1.0);
  EXPECT_LT((before.v - spline.evaluate(0.0, 1)).norm(), 1e-12);
}

TEST(UniformBSpline, FitReproducesWaypointsOfASmoothCurve) {
  const double dt = 0.2;
  std::vector<Vec3> waypoints;
  for (int i = 0; i < 40; ++i) waypoints.push_back(helix(i * dt));
  const double t_end = 39 * dt;
  UniformBSpline::FitBoundary bc;
  bc.use_start = bc.use_end = true;
  bc.v_start = helix_v(0.0);
  bc.a_start = helix_a(0.0);
  bc.v_end = helix_v(t_end);
  bc.a_end = helix_a(t_end);
  for (int degree : {3, 5}) {
    const UniformBSpline spline = UniformBSpline::fit(degree, dt, waypoints, bc);
    EXPECT_EQ(static_cast<int>(spline.control_points().size()), 40 + degree - 1);
    EXPECT_NEAR(spline.duration(), t_end, 1e-12);
    for (int i = 0; i < 40; ++i) {
      EXPECT_LT((spline.evaluate(i * dt, 0) - waypoints[i]).norm(), 1e-4) << "waypoint " << i;
    }
    for (double t = 0.05; t < t_end; t += 0.1) {  // between the waypoints too
      EXPECT_LT((spline.evaluate(t, 0) - helix(t)).norm(), 1e-3) << "t " << t;
      EXPECT_LT((spline.evaluate(t, 1) - helix_v(t)).norm(), 1e-2) << "t " << t;
    }
    EXPECT_LT((spline.evaluate(0.0, 1) - bc.v_start).norm(), 1e-2);
    EXPECT_LT((spline.evaluate(t_end, 1) - bc.v_end).norm(), 1e-2);
  }
}

TEST(UniformBSpline, FitWithoutBoundaryRowsInterpolatesTwoWaypoints) {
  const std::vector<Vec3> waypoints{Vec3(0, 0, 1), Vec3(2, -1, 1)};
  const UniformBSpline spline = UniformBSpline::fit(3, 0.5, waypoints);
  EXPECT_LT((spline.evaluate(0.0, 0) - waypoints[0]).norm(), 1e-5);
  EXPECT_LT((spline.evaluate(0.5, 0) - waypoints[1]).norm(), 1e-5);
}

TEST(UniformBSpline, RejectsBadInputNamingTheLimit) {
  EXPECT_TRUE(
      ThrowsWith([] { UniformBSpline(2, 0.1, random_points(6, 1)); }, "degree = 2 must be >= 3"));
  EXPECT_TRUE(ThrowsWith([] { UniformBSpline(3, 0.0, random_points(6, 1)); },
                         "knot_span_s = 0 must be finite and > 0"));
  EXPECT_TRUE(ThrowsWith([] { UniformBSpline(3, 0.1, random_points(3, 1)); },
                         "control_points.size() = 3 must be >= degree + 1 = 4"));
  EXPECT_TRUE(ThrowsWith([] { UniformBSpline::fit(3, 0.1, random_points(1, 1)); },
                         "waypoints.size() = 1 must be >= 2"));
  std::vector<Vec3> bad = random_points(5, 1);
  bad[3].y() = std::nan("");
  EXPECT_TRUE(ThrowsWith([&] { UniformBSpline::fit(3, 0.1, bad); }, "waypoints[3]"));
  EXPECT_TRUE(ThrowsWith([] { UniformBSpline::basis_weights(3, 0.5, -1, 0.1); },
                         "derivative = -1 must be >= 0"));
}

}  // namespace
}  // namespace tunnelfly
