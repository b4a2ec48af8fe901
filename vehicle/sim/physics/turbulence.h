#pragma once
// Recirculating-downwash turbulence inside a tunnel: seeded Dryden-type coloured noise whose
// intensity follows the CFD-trained normalised disturbance of horizontal circular tunnels
// (HKUST follow-up work, 2025; see domain facts) and fades out within about one diameter outside.
#include <array>
#include <cstdint>
#include <random>

#include "common/math/types.h"
#include "common/params/param_set.h"

namespace tunnelfly::sim {

struct TurbulenceParams {
  double force_ref_over_weight = 0.06;   // F_ref / (m g): force std at normalised disturbance 1
  double torque_arm_m = 0.02;            // torque std = force std * this arm
  double length_scale_over_D = 1.0;      // correlation length L = this * D
  double recirculation_speed_mps = 2.5;  // speed of the downwash that comes back to the rotors
  double outside_decay_over_D = 1.0;     // confinement reaches 0 this many D outside the tube
  double large_tunnel_decay_m = 0.3;     // e-folding of the disturbance for D beyond the 0.7 m data
};

// "aero.turbulence.*".
void declare_params(ParamSet& params, TurbulenceParams& config);

// Normalised disturbance n(v, D) in [0, 1]: piecewise linear in the axial airspeed v over the
// CFD samples (0, 1, 2, 2.5 m/s); beyond 2.5 m/s it keeps falling as 1/v (the wake is swept
// away). In D: linear between the 0.6 m and 0.7 m tables, held at the 0.6 m table below 0.6 m
// (the vehicle barely fits), and decaying exponentially beyond 0.7 m (larger tunnels let the
// downwash escape before it comes back).
double normalised_disturbance(double v_axial_mps, double D_m, double large_tunnel_decay_m);

// Correlation time of the recirculating flow seen by the vehicle: tau = L / (|v| + v_recirc).
double turbulence_time_scale(const TurbulenceParams& p, double D_m, double v_axial_mps);

// Unit-variance Dryden transverse filter H(s) = (1 + sqrt(3) tau s) / (1 + tau s)^2 driven by
// white noise, discretised with Tustin. tau may change between steps (coefficients recomputed).
class DrydenFilter {
 public:
  // white_unit: a standard-normal draw for this step.
  double step(double white_unit, double tau_s, double dt_s);
  void reset();

 private:
  std::array<double, 2> x_{};  // past inputs
  std::array<double, 2> y_{};  // past outputs
};

// Six independent filters: 3 force axes (world) and 3 torque axes (body), seeded.
class TurbulenceGenerator {
 public:
  explicit TurbulenceGenerator(uint64_t seed);
  void reset(uint64_t seed);
  // Advances every filter by dt with correlation time tau; returns unit-variance samples.
  void step(double tau_s, double dt_s, Vec3* force_unit, Vec3* torque_unit);

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<DrydenFilter, 6> filters_{};
};

}  // namespace tunnelfly::sim
