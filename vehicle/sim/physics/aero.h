#pragma once
// Confined-space aerodynamics, all zero in open air far from surfaces:
//  - steady per-rotor proximity factors from each hub's clearances: ground effect (repels),
//    ceiling effect (attracts), both as thrust multipliers;
//  - near-wall attraction: a lateral force on each rotor toward the closer side wall, growing as
//    (R/d)^2 and with the axial airflow (wake blockage in the rotor-wall gap), so an offset feeds
//    itself, more so at speed;
//  - recirculating-downwash turbulence (turbulence.h) scaled by the CFD disturbance table.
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
  double wall_blockage_speed_mps = 0.8;  // airflow factor 1 + (v/this)^2
  TurbulenceParams turbulence;
};

// "aero.*" and "aero.turbulence.*".
void declare_params(ParamSet& params, AeroParams& config);

struct AeroForces {
  Vec3 f_world_proximity = Vec3::Zero();    // near-wall lateral attraction, sum over rotors [N]
  Vec3 f_world_turbulence = Vec3::Zero();   // [N]
  Vec3 tau_body_turbulence = Vec3::Zero();  // [N m]
  std::array<double, 4> thrust_factor = {1.0, 1.0, 1.0, 1.0};  // ground x ceiling, per rotor
  double turbulence_intensity_N = 0.0;  // force std per axis at this instant [N]
  double confinement = 0.0;             // 1 inside the tunnel, 0 well outside
  double axial_speed_mps = 0.0;         // airspeed along the tunnel axis
};

// Cheeseman-Bennett ground effect T_IGE/T_OGE = 1/(1 - (R/4z)^2), z clamped to min_clearance.
double ground_effect_factor(double z_m, double R_m, double min_clearance_m);
// Ceiling effect T/T0 = 1/(1 - (1/k)(R/(z + c))^2) (Conyers et al. 2019 form), z clamped.
double ceiling_effect_factor(double z_m, double R_m, double k, double c_m, double min_clearance_m);
// (R/d)^2 with d clamped to min_clearance, 0 beyond cutoff: the shape of the near-wall attraction.
double wall_proximity_shape(double d_m, double R_m, double min_clearance_m, double cutoff_m);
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
  void update_proximity(const RigidBodyState& state, const std::array<double, 4>& w_rotor,
                        const Vec3& left_world, double v_axial);
  QuadrotorParams quad_;
  AeroParams aero_;
  const World* world_;
  uint64_t seed_;
  TurbulenceGenerator turbulence_;
  AeroForces last_;
};

}  // namespace tunnelfly::sim
