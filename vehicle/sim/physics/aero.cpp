#include "vehicle/sim/physics/aero.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

// The unsteady near-wall force draws from its own stream so the recirculation turbulence of a seed
// stays what it was without it.
constexpr uint64_t kWallNoiseSeedSalt = 0x9E3779B97F4A7C15ULL;
constexpr uint64_t kGustSeedSalt = 0xC2B2AE3D27D4EB4FULL;
// Near the ground vertical gusts are about half the horizontal ones (WindSpec).
constexpr double kVerticalGustRatio = 0.5;
constexpr double kMinConvectionSpeedMps = 0.1;

double smoothstep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double confinement_from_section(const WorldSpec& spec, const SectionQuery& sec,
                                double outside_decay_over_D) {
  if (spec.cross_section == CrossSection::kNone || spec.size_m <= 0.0) return 0.0;
  const double half = 0.5 * spec.size_m;
  const double radial = spec.cross_section == CrossSection::kCircle
                            ? std::hypot(sec.lateral, sec.vertical)
                            : std::max(std::abs(sec.lateral), std::abs(sec.vertical));
  const double outside = std::hypot(sec.along, std::max(0.0, radial - half));
  if (outside <= 0.0) return 1.0;
  return smoothstep01(1.0 - outside / (outside_decay_over_D * spec.size_m));
}

}  // namespace

void declare_params(ParamSet& params, AeroParams& c) {
  const std::string p = "aero.";
  params.add_int(&c.enabled, {p + "enabled", 0, 1, "1",
                              "1 simulates proximity effects and turbulence, 0 flies in still "
                              "free air (for comparisons with open-air flights).",
                              true});
  params.add(&c.min_clearance_m,
             {p + "min_clearance", 0.005, 0.2, "m",
              "Clearances below this (~R/2) are clamped in the proximity formulas: Cheeseman-"
              "Bennett diverges at z = R/4 and measured gains saturate near the surface."});
  params.add(&c.cutoff_m,
             {p + "cutoff", 0.1, 100.0, "m",
              "Surfaces farther than this have no steady effect (the formulas give < 0.01% of "
              "thrust there), so open air is exactly free of proximity forces."});
  params.add(&c.ceiling_k,
             {p + "ceiling_k", 1.0, 1000.0, "1",
              "Ceiling effect T/T0 = 1/(1 - (1/k)(R/(z+c))^2), the Conyers et al. 2019 form; k=8 "
              "with c=R/4 gives +9% at z=R, +0.5% at the centre of a 0.6 m tunnel, in the range "
              "measured for small rotors (Powers 2013, Conyers 2019)."});
  params.add(&c.ceiling_offset_over_R,
             {p + "ceiling_offset_over_R", 0.0, 5.0, "1",
              "Offset c/R of the ceiling-effect fit: keeps the gain finite (+31% at 3 cm) "
              "when the prop nearly touches."});
  params.add(&c.wall_k,
             {p + "wall_k", 0.0, 1.0, "1",
              "Near-wall attraction per rotor = k T (R/d)^2 toward each side wall (net of both): "
              "3% of the rotor thrust with the hub one radius from the wall, the few-percent "
              "lateral pull reported near walls (Conyers 2019, Wang 2021)."});
  params.add(&c.wall_blockage_speed_mps,
             {p + "wall_blockage_speed", 0.05, 100.0, "m/s",
              "The wall pull grows as 1 + (|v|/this)^n with the axial airflow (n = "
              "wall_blockage_exponent): the bypass flow through the rotor-wall gap is faster "
              "than v because the vehicle and its wake block most of the section. Calibrated "
              "against the paper's straight-tunnel flights (no published force figure): 1.05 m/s "
              "gives a destabilising stiffness on the axis of 0.39/0.72/2.0/5.6/13.0 N/m at "
              "0/1/1.5/2/2.5 m/s against the 6.2 N/m of the 5 1/s^2 position loop, so the centre "
              "line loses static stability just above 2 m/s and an offset then grows at about "
              "(k - 6.2)/5.7 1/s within the ~2.5 s in the tunnel: the paper's divert-then-"
              "contact failures above 2.0 m/s (Sec. IV-B, Table I)."});
  params.add(&c.wall_blockage_exponent,
             {p + "wall_blockage_exponent", 0.0, 8.0, "1",
              "n in the airflow factor: 2 for the gap flow's dynamic pressure times 2 for the "
              "blocked fraction of the gap growing linearly with the wake skew v/v_i (the wake "
              "swept aft spreads toward the walls), squared in the suction. With n = 2 the "
              "stiffness that makes 2.5 m/s fail would already destabilise 1.5 m/s, and the fail "
              "rate became flat in speed (tunnelfly-sweep, docs/speed-selection.md)."});
  params.add(&c.wall_unsteady_intensity,
             {p + "wall_unsteady_intensity", 0.0, 2.0, "1",
              "Standard deviation of each side wall's airflow-driven gap suction relative to "
              "its mean, the two sides independent: the wake swept aft at speed impinges on the "
              "wall and the gap flow separates and reattaches. Grows with speed and toward the "
              "wall like the suction itself: the 'unsteady flow' that reaches the control "
              "bandwidth at high speed (paper Sec. IV-B). Calibrated: 0.1 keeps 2.0 m/s "
              "contact-free over 10 seeds; 0.15 already touches once at 2.0 m/s."});
  params.add(&c.wall_unsteady_length_over_D,
             {p + "wall_unsteady_length_over_D", 0.05, 10.0, "1",
              "Correlation length of the gap-flow fluctuation relative to the tunnel size, "
              "convected at the airspeed: tau = L/|v| = 0.3 s at 2 m/s in 0.6 m, a 0.5 Hz "
              "disturbance within the ~0.35 Hz position loop's reach to feel it but not "
              "reject it."});
  params.add(&c.gust_drag_per_s,
             {p + "gust_drag", 0.0, 5.0, "1/s",
              "Mass-normalised linear rotor drag turning the world's wind gusts into force: "
              "F = m * this * u_gust. 0.40 1/s is the drag behind the paper's open-air pitch of "
              "0.041 rad per m/s (g tan 0.041); identified racing quads have 0.39-0.54 1/s "
              "horizontally. Applied to the vertical gust too (a small overestimate there)."});
  declare_params(params, c.turbulence);
}

double ground_effect_factor(double z_m, double R_m, double min_clearance_m) {
  const double z = std::max(z_m, min_clearance_m);
  const double r = R_m / (4.0 * z);
  return 1.0 / (1.0 - r * r);
}

double ceiling_effect_factor(double z_m, double R_m, double k, double c_m, double min_clearance_m) {
  const double z = std::max(z_m, min_clearance_m);
  const double r = R_m / (z + c_m);
  return 1.0 / (1.0 - r * r / k);
}

double wall_proximity_shape(double d_m, double R_m, double min_clearance_m, double cutoff_m) {
  if (!(d_m < cutoff_m)) return 0.0;  // also +inf / NaN: no wall
  const double r = R_m / std::max(d_m, min_clearance_m);
  return r * r;
}

double wall_airflow_factor(double v_axial_mps, double blockage_speed_mps, double exponent) {
  return 1.0 + std::pow(std::abs(v_axial_mps) / blockage_speed_mps, exponent);
}

double wall_unsteady_time_scale(double length_m, double v_axial_mps) {
  return length_m / std::max(std::abs(v_axial_mps), kMinConvectionSpeedMps);
}

double tunnel_confinement(const World& world, const Vec3& p_world, double outside_decay_over_D) {
  return confinement_from_section(world.spec(), world.section(p_world), outside_decay_over_D);
}

AeroModel::AeroModel(const QuadrotorParams& quad, const AeroParams& aero, const World* world,
                     uint64_t seed)
    : quad_(quad),
      aero_(aero),
      world_(world),
      seed_(seed),
      turbulence_(seed),
      wall_noise_(seed ^ kWallNoiseSeedSalt),
      gusts_(seed ^ kGustSeedSalt) {}

void AeroModel::reset() {
  turbulence_.reset(seed_);
  wall_noise_.reset(seed_ ^ kWallNoiseSeedSalt);
  gusts_.reset(seed_ ^ kGustSeedSalt);
  last_ = AeroForces{};
}

const AeroForces& AeroModel::update(const RigidBodyState& state,
                                    const std::array<double, 4>& w_rotor_rad_s, double dt_s) {
  last_ = AeroForces{};
  if (!aero_.enabled || world_ == nullptr) return last_;
  const SectionQuery sec = world_->section(state.p_world_body);
  const double v_axial = state.v_world.dot(sec.tangent);
  last_.axial_speed_mps = v_axial;
  const std::array<double, 2> flow_suction =
      update_proximity(state, w_rotor_rad_s, sec.left, v_axial);
  update_wall_unsteady(flow_suction, sec.left, v_axial, dt_s);
  last_.f_world_proximity = last_.f_world_wall_steady + last_.f_world_wall_unsteady;

  const TurbulenceParams& tp = aero_.turbulence;
  const double D = world_->spec().size_m;
  last_.confinement = confinement_from_section(world_->spec(), sec, tp.outside_decay_over_D);
  const double n = normalised_disturbance(v_axial, D, tp.large_tunnel_decay_m);
  const double sigma_N =
      tp.force_ref_over_weight * quad_.mass_kg * kGravity * n * last_.confinement;
  last_.turbulence_intensity_N = sigma_N;
  Vec3 f_unit, tau_unit;
  turbulence_.step(turbulence_time_scale(tp, D, v_axial), dt_s, &f_unit, &tau_unit);
  last_.f_world_turbulence = sigma_N * f_unit;
  last_.tau_body_turbulence = sigma_N * tp.torque_arm_m * tau_unit;
  update_gusts(state, dt_s);
  return last_;
}

// Frozen turbulence (Taylor): the vehicle flies through the gust field and the mean wind carries it
// past, so the correlation time is L over their sum. The tube shelters its inside (1 - confinement,
// computed above). Still air (gust_std 0) draws nothing, so tunnel worlds fly as before.
void AeroModel::update_gusts(const RigidBodyState& state, double dt_s) {
  const WindSpec& wind = world_->spec().wind;
  if (!(wind.gust_std_mps > 0.0)) return;
  const double tau_s = wind.length_m / std::max(state.v_world.norm() + wind.advection_mps,
                                                kMinConvectionSpeedMps);
  Vec3 u_unit, unused;
  gusts_.step(tau_s, dt_s, &u_unit, &unused);
  const Vec3 gust_mps =
      wind.gust_std_mps * Vec3(u_unit.x(), u_unit.y(), kVerticalGustRatio * u_unit.z());
  last_.f_world_gust =
      quad_.mass_kg * aero_.gust_drag_per_s * (1.0 - last_.confinement) * gust_mps;
}

std::array<double, 2> AeroModel::update_proximity(const RigidBodyState& state,
                                                  const std::array<double, 4>& w_rotor,
                                                  const Vec3& left_world, double v_axial) {
  const Mat3 R_world_body = state.q_world_body.toRotationMatrix();
  const double R = quad_.rotor_radius_m;
  const double airflow =
      wall_airflow_factor(v_axial, aero_.wall_blockage_speed_mps, aero_.wall_blockage_exponent);
  std::array<double, 2> flow_suction = {0.0, 0.0};  // airflow-driven part only: left, right
  for (int i = 0; i < kNumRotors; ++i) {
    const Vec3 p_hub = state.p_world_body + R_world_body * rotor_position_body(quad_, i);
    const Clearances cl = world_->clearances(p_hub);
    double factor = 1.0;
    if (cl.ground < aero_.cutoff_m)
      factor *= ground_effect_factor(cl.ground, R, aero_.min_clearance_m);
    if (cl.ceiling < aero_.cutoff_m) {
      factor *= ceiling_effect_factor(cl.ceiling, R, aero_.ceiling_k,
                                      aero_.ceiling_offset_over_R * R, aero_.min_clearance_m);
    }
    last_.thrust_factor[i] = factor;
    const double thrust_N = factor * quad_.thrust_coefficient * w_rotor[i] * w_rotor[i];
    const double pull_left =
        aero_.wall_k * thrust_N *
        wall_proximity_shape(cl.wall_left, R, aero_.min_clearance_m, aero_.cutoff_m);
    const double pull_right =
        aero_.wall_k * thrust_N *
        wall_proximity_shape(cl.wall_right, R, aero_.min_clearance_m, aero_.cutoff_m);
    last_.f_world_wall_steady += airflow * (pull_left - pull_right) * left_world;
    flow_suction[0] += (airflow - 1.0) * pull_left;
    flow_suction[1] += (airflow - 1.0) * pull_right;
  }
  return flow_suction;
}

void AeroModel::update_wall_unsteady(const std::array<double, 2>& flow_suction_N,
                                     const Vec3& left_world, double v_axial, double dt_s) {
  const double length_m = aero_.wall_unsteady_length_over_D * world_->spec().size_m;
  Vec3 side_unit, unused;
  // Always advanced, so the stream of a seed does not depend on where the vehicle has been.
  wall_noise_.step(wall_unsteady_time_scale(std::max(length_m, 0.05), v_axial), dt_s, &side_unit,
                   &unused);
  const double I = aero_.wall_unsteady_intensity;
  last_.wall_unsteady_std_N = I * std::hypot(flow_suction_N[0], flow_suction_N[1]);
  last_.f_world_wall_unsteady =
      I * (flow_suction_N[0] * side_unit.x() - flow_suction_N[1] * side_unit.y()) * left_world;
}

}  // namespace tunnelfly::sim
