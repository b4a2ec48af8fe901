#include "vehicle/sim/physics/turbulence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace tunnelfly::sim {
namespace {

TEST(Turbulence, NormalisedDisturbanceFollowsTheCfdTables) {
  const double decay = TurbulenceParams{}.large_tunnel_decay_m;
  EXPECT_DOUBLE_EQ(normalised_disturbance(0.0, 0.6, decay), 0.81);
  EXPECT_DOUBLE_EQ(normalised_disturbance(1.0, 0.6, decay), 0.47);
  EXPECT_DOUBLE_EQ(normalised_disturbance(2.0, 0.6, decay), 0.25);
  EXPECT_DOUBLE_EQ(normalised_disturbance(2.5, 0.6, decay), 0.16);
  EXPECT_DOUBLE_EQ(normalised_disturbance(1.0, 0.7, decay), 0.26);
  EXPECT_DOUBLE_EQ(normalised_disturbance(2.5, 0.7, decay), 0.09);
  EXPECT_NEAR(normalised_disturbance(0.5, 0.6, decay), 0.64, 1e-12);    // linear in speed
  EXPECT_NEAR(normalised_disturbance(1.0, 0.65, decay), 0.365, 1e-12);  // linear in D
  EXPECT_NEAR(normalised_disturbance(-1.0, 0.6, decay), 0.47, 1e-12);   // either direction
  EXPECT_LT(normalised_disturbance(3.0, 0.6, decay), 0.16);             // keeps falling
  EXPECT_DOUBLE_EQ(normalised_disturbance(1.0, 0.5, decay), 0.47);      // held below 0.6 m
  EXPECT_LT(normalised_disturbance(1.0, 1.0, decay), 0.5 * 0.26);       // larger tunnels weaker
}

TEST(Turbulence, TimeScaleShrinksWithSpeed) {
  const TurbulenceParams p;
  EXPECT_NEAR(turbulence_time_scale(p, 0.6, 0.0), 0.6 / 2.5, 1e-12);
  EXPECT_LT(turbulence_time_scale(p, 0.6, 2.0), turbulence_time_scale(p, 0.6, 0.2));
}

struct Stats {
  double variance;
  double correlation_at_tau;
};

Stats filter_stats(double tau, double dt, uint64_t seed) {
  DrydenFilter f;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const int n = static_cast<int>(400.0 / dt);
  const int lag = static_cast<int>(std::lround(tau / dt));
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = f.step(normal(rng), tau, dt);
  double s2 = 0.0, c = 0.0;
  const int start = static_cast<int>(10.0 * tau / dt);
  for (int i = start; i < n - lag; ++i) {
    s2 += y[i] * y[i];
    c += y[i] * y[i + lag];
  }
  return {s2 / (n - lag - start), c / s2};
}

TEST(Turbulence, DrydenFilterHasUnitVarianceAndTheDrydenCorrelation) {
  for (double tau : {0.1, 0.25}) {
    const Stats s = filter_stats(tau, 0.001, 4);
    EXPECT_NEAR(s.variance, 1.0, 0.08) << "tau " << tau;
    // Dryden transverse autocorrelation (1 - t/(2 tau)) exp(-t/tau) at t = tau: 0.184.
    EXPECT_NEAR(s.correlation_at_tau, 0.5 * std::exp(-1.0), 0.05) << "tau " << tau;
  }
}

TEST(Turbulence, GeneratorIsDeterministicPerSeed) {
  TurbulenceGenerator a(9), b(9), c(10);
  Vec3 fa, ta, fb, tb, fc, tc;
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    a.step(0.2, 0.001, &fa, &ta);
    b.step(0.2, 0.001, &fb, &tb);
    c.step(0.2, 0.001, &fc, &tc);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(ta, tb);
    differs = differs || fa != fc;
  }
  EXPECT_TRUE(differs);
  a.reset(9);
  TurbulenceGenerator fresh(9);
  a.step(0.2, 0.001, &fa, &ta);
  fresh.step(0.2, 0.001, &fb, &tb);
  EXPECT_EQ(fa, fb);
}

}  // namespace
}  // namespace tunnelfly::sim
