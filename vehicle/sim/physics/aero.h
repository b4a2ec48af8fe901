#pragma once
// Confined-space aerodynamics, all zero in open air far from surfaces:
//  - steady per-rotor proximity factors from each hub's clearances: ground effect (repels),
//    ceiling effect (attracts), both as thrust multipliers;
//  - near-wall attraction: a lateral suction on each rotor toward each side wall, growing as
//    (R/d)^2 and with the axial airflow (wake blockage in the rotor-wall gap), so an offset feeds
//    itself, more so at speed; the two walls' pulls cancel only on the axis;
//  - its unsteady part: the airflow-driven gap suction of each side wall fluctuates (the swept wake
//    impinging on the wall), independently per side, so it does not cancel even on the axis and
//    grows with speed and with proximity;
//  - recirculating-downwash turbulence (turbulence.h) scaled by the CFD disturbance table;
//  - the world's wind gusts (WindSpec, none by default) as linear rotor drag, sheltered inside.
// Evaluated once per physics step at the step's start state and held over the step.
#include <array>
#include <cstdint>

#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/state.h"
#include "vehicle/sim/physics/quadrotor_params.h"
#include "vehicle/sim/physics/turbulence.h"

namespace tunnelfly::sim {

class World;

struct AeroParams {
  int enabled = 1;                       // 0 turns every aerodynamic disturbance off
  double min_clearance_m = 0.03;         // clearances are clamped to this in the formulas
  double cutoff_m = 2.0;                 // surfaces farther than this have no steady effect
  double ceiling_k = 8.0;                // Conyers-form T/T0 = 1/(1 - (1/k)(R/(z+c))^2)
  double ceiling_offset_over_R = 0.25;   // c = this * R
  double wall_k = 0.03;                  // lateral force = k T (R/d)^2 per wall, static part
  double wall_blockage_speed_mps = 1.05;  // airflow factor 1 + (|v|/this)^n
  double wall_blockage_exponent = 4.0;   // n: dynamic pressure (2) x squared blockage growth (2)
  double wall_unsteady_intensity = 0.1;  // std of each side's airflow-driven suction / its mean
  double wall_unsteady_length_over_D = 1.0;  // correlation length of the gap-flow fluctuation
  double gust_drag_per_s = 0.40;  // mass-normalised rotor drag on the world's wind gusts [1/s]
  TurbulenceParams turbulence;
};

// "aero.*" and "aero.turbulence.*".
void declare_params(ParamSet& params, AeroParams& config);

struct AeroForces {
  Vec3 f_world_proximity = Vec3::Zero();      // near-wall lateral force: steady + unsteady [N]
  Vec3 f_world_wall_steady = Vec3::Zero();    // its steady attraction, sum over rotors [N]
  Vec3 f_world_wall_unsteady = Vec3::Zero();  // its fluctuating part [N]
  Vec3 f_world_turbulence = Vec3::Zero();     // [N]
  Vec3 f_world_gust = Vec3::Zero();           // the world's wind gusts, as rotor drag [N]
  Vec3 tau_body_turbulence = Vec3::Zero();    // [N m]
  std::array<double, 4> thrust_factor = {1.0, 1.0, 1.0, 1.0};  // ground x ceiling, per rotor
  double turbulence_intensity_N = 0.0;  // force std per axis at this instant [N]
  double confinement = 0.0;             // 1 inside the tunnel, 0 well outside
  double axial_speed_mps = 0.0;         // airspeed along the tunnel axis
  double wall_unsteady_std_N = 0.0;     // std of the unsteady near-wall force at this instant [N]
};

// Cheeseman-Bennett ground effect T_IGE/T_OGE = 1/(1 - (R/4z)^2), z clamped to min_clearance.
double ground_effect_factor(double z_m, double R_m, double min_clearance_m);
// Ceiling effect T/T0 = 1/(1 - (1/k)(R/(z + c))^2) (Conyers et al. 2019 form), z clamped.
double ceiling_effect_factor(double z_m, double R_m, double k, double c_m, double min_clearance_m);
// (R/d)^2 with d clamped to min_clearance, 0 beyond cutoff: the shape of the near-wall attraction.
double wall_proximity_shape(double d_m, double R_m, double min_clearance_m, double cutoff_m);
// Growth of the near-wall suction with the airflow along the tunnel: 1 + (|v|/v_blockage)^n.
double wall_airflow_factor(double v_axial_mps, double blockage_speed_mps, double exponent);
// Correlation time of the gap-flow fluctuation: tau = L / |v|, with |v| floored at 0.1 m/s.
double wall_unsteady_time_scale(double length_m, double v_axial_mps);
// 1 inside the tube, smoothly to 0 at outside_decay_over_D * D outside it (world geometry).
double tunnel_confinement(const World& world, const Vec3& p_world, double outside_decay_over_D);

class AeroModel {
 public:
  // world may be null: open air with no surfaces at all (every effect zero).
  AeroModel(const QuadrotorParams& quad, const AeroParams& aero, const World* world, uint64_t seed);
  void reset();  // re-seeds the turbulence and clears its filter state
  // Advances the turbulence by dt and evaluates every effect at `state` with the given rotor
  // speeds.
  const AeroForces& update(const RigidBodyState& state, const std::array<double, 4>& w_rotor_rad_s,
                           double dt_s);
  const AeroForces& last() const { return last_; }

 private:
  // Steady pulls and thrust factors; returns the airflow-driven part of each side's suction
  // (left, right) [N] for the unsteady part.
  std::array<double, 2> update_proximity(const RigidBodyState& state,
                                         const std::array<double, 4>& w_rotor,
                                         const Vec3& left_world, double v_axial);
  void update_wall_unsteady(const std::array<double, 2>& flow_suction_N, const Vec3& left_world,
                            double v_axial, double dt_s);
  void update_gusts(const RigidBodyState& state, double dt_s);
  QuadrotorParams quad_;
  AeroParams aero_;
  const World* world_;
  uint64_t seed_;
  TurbulenceGenerator turbulence_;
  TurbulenceGenerator wall_noise_;  // own stream: channels x, y = left, right wall
  TurbulenceGenerator gusts_;       // own stream: the wind's gust velocity, x y z
  AeroForces last_;
};

}  // namespace tunnelfly::sim
