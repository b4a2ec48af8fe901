#include "vehicle/sim/physics/turbulence.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tunnelfly::sim {
namespace {

// CFD-trained normalised disturbance vs axial speed (domain facts).
constexpr std::array<double, 4> kSpeeds = {0.0, 1.0, 2.0, 2.5};
constexpr std::array<double, 4> kDisturbance060 = {0.81, 0.47, 0.25, 0.16};
constexpr std::array<double, 4> kDisturbance070 = {0.85, 0.26, 0.12, 0.09};
constexpr double kSmallD = 0.6;
constexpr double kLargeD = 0.7;

double interpolate_speed(const std::array<double, 4>& table, double v) {
  v = std::abs(v);
  if (v >= kSpeeds.back()) return table.back() * kSpeeds.back() / v;
  for (std::size_t i = 1; i < kSpeeds.size(); ++i) {
    if (v <= kSpeeds[i]) {
      const double f = (v - kSpeeds[i - 1]) / (kSpeeds[i] - kSpeeds[i - 1]);
      return table[i - 1] + f * (table[i] - table[i - 1]);
    }
  }
  return table.back();
}

}  // namespace

void declare_params(ParamSet& params, TurbulenceParams& c) {
  const std::string p = "aero.turbulence.";
  params.add(&c.force_ref_over_weight,
             {p + "force_ref_over_weight", 0.0, 1.0, "1",
              "Force std per unit normalised disturbance, as a fraction of the weight: 0.06 "
              "gives 0.53 N std at 0.2 m/s in the 0.6 m tunnel, ~3 cm lateral RMS under a "
              "5 1/s^2 position loop (the paper's visible low-speed shaking) without wall "
              "contact (sim_physics_tunnel_calib)."});
  params.add(&c.torque_arm_m,
             {p + "torque_arm", 0.0, 0.2, "m",
              "Torque std = force std times this arm: the disturbance acts unevenly on the four "
              "rotors (~15% of the arm length of imbalance)."});
  params.add(&c.length_scale_over_D,
             {p + "length_scale_over_D", 0.05, 10.0, "1",
              "Correlation length of the recirculating eddies relative to the tunnel size D: "
              "the largest eddies fill the cross-section."});
  params.add(&c.recirculation_speed_mps,
             {p + "recirculation_speed", 0.1, 20.0, "m/s",
              "Speed of the downwash returning to the rotors after hitting the floor and walls, "
              "~25% of the 9.8 m/s hover induced velocity; sets tau = L/(v + this) ~ 0.2 s."});
  params.add(&c.outside_decay_over_D,
             {p + "outside_decay_over_D", 0.01, 10.0, "1",
              "Confinement falls smoothly from 1 at the tunnel mouth to 0 this many diameters "
              "outside it (the wake escapes freely in the open)."});
  params.add(&c.large_tunnel_decay_m,
             {p + "large_tunnel_decay", 0.01, 10.0, "m",
              "For tunnels wider than the 0.7 m CFD case the disturbance decays as "
              "exp(-(D-0.7)/this): a 1.3 m tunnel keeps ~14% of the 0.7 m value."});
}

double normalised_disturbance(double v_axial_mps, double D_m, double large_tunnel_decay_m) {
  const double n060 = interpolate_speed(kDisturbance060, v_axial_mps);
  const double n070 = interpolate_speed(kDisturbance070, v_axial_mps);
  if (D_m <= kSmallD) return n060;
  if (D_m <= kLargeD) return n060 + (D_m - kSmallD) / (kLargeD - kSmallD) * (n070 - n060);
  return n070 * std::exp(-(D_m - kLargeD) / large_tunnel_decay_m);
}

double turbulence_time_scale(const TurbulenceParams& p, double D_m, double v_axial_mps) {
  const double length = p.length_scale_over_D * std::max(D_m, 0.05);
  return length / (std::abs(v_axial_mps) + p.recirculation_speed_mps);
}

double DrydenFilter::step(double white_unit, double tau_s, double dt_s) {
  // Continuous variance of H driven by white noise of intensity q is q / tau, so a discrete
  // white sequence of std sqrt(tau / dt) (intensity tau) yields a unit-variance output.
  const double x = white_unit * std::sqrt(tau_s / dt_s);
  const double k = 2.0 / dt_s;
  const double a = std::sqrt(3.0) * tau_s;
  const double tk = tau_s * k;
  const double b0 = 1.0 + a * k, b1 = 2.0, b2 = 1.0 - a * k;
  const double a0 = tk * tk + 2.0 * tk + 1.0;
  const double a1 = 2.0 - 2.0 * tk * tk;
  const double a2 = tk * tk - 2.0 * tk + 1.0;
  const double y = (b0 * x + b1 * x_[0] + b2 * x_[1] - a1 * y_[0] - a2 * y_[1]) / a0;
  x_ = {x, x_[0]};
  y_ = {y, y_[0]};
  return y;
}

void DrydenFilter::reset() {
  x_ = {};
  y_ = {};
}

TurbulenceGenerator::TurbulenceGenerator(uint64_t seed) : rng_(seed) {}

void TurbulenceGenerator::reset(uint64_t seed) {
  rng_.seed(seed);
  normal_.reset();
  for (auto& f : filters_) f.reset();
}

void TurbulenceGenerator::step(double tau_s, double dt_s, Vec3* force_unit, Vec3* torque_unit) {
  for (int i = 0; i < 3; ++i) (*force_unit)[i] = filters_[i].step(normal_(rng_), tau_s, dt_s);
  for (int i = 0; i < 3; ++i) {
    (*torque_unit)[i] = filters_[3 + i].step(normal_(rng_), tau_s, dt_s);
  }
}

}  // namespace tunnelfly::sim
