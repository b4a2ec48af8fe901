#include "vehicle/sim/physics/quadrotor_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

void declare_contact(ParamSet& params, ContactParams& c) {
  const std::string p = "physics.contact.";
  params.add(&c.stiffness_N_per_m,
             {p + "stiffness", 100.0, 20000.0, "N/m",
              "Normal spring per penetrating sample point; resting on four body corners sinks "
              "~1.5 mm, and 32 rim points at once stay stable under RK4 at dt <= 2 ms."});
  params.add(&c.damping_N_s_per_m,
             {p + "damping", 0.0, 100.0, "N s/m",
              "Normal damper per penetrating point: damping ratio ~0.1 for one point, ~0.2 for "
              "four, i.e. a restitution of 0.5-0.7, typical of a plastic frame on a hard wall."});
  params.add(&c.friction_coefficient,
             {p + "friction_coefficient", 0.0, 2.0, "1",
              "Coulomb friction of nylon/carbon on concrete or PVC (handbook range 0.3-0.5)."});
  params.add(&c.friction_slip_speed_mps,
             {p + "friction_slip_speed", 1e-4, 1.0, "m/s",
              "Regularisation of the friction law: full Coulomb force above this slip speed, so "
              "the integrator never sees a discontinuity."});
  params.add(&c.hard_impact_speed_mps,
             {p + "hard_impact_speed", 0.1, 10.0, "m/s",
              "Body normal speed at contact start that ends the flight: above ~1.5 m/s a 1.2 kg "
              "frame hitting concrete breaks props/mounts or flips (racing-crash experience)."});
  params.add(&c.prop_strike_speed_mps,
             {p + "prop_strike_speed", 0.05, 10.0, "m/s",
              "Normal speed of a propeller rim at contact start that ends the flight: a spinning "
              "5-inch blade striking a wall faster than ~1 m/s shatters or stalls the motor."});
  params.add(&c.max_penetration_m,
             {p + "max_penetration", 0.001, 0.1, "m",
              "Penetration deeper than this means the vehicle is being driven into the wall: a "
              "crash even if the first touch was slow."});
  params.add(&c.release_clearance_m,
             {p + "release_clearance", 0.0, 0.05, "m",
              "Hysteresis: a contact ends (and a new one can start) only once every point of "
              "that part is this far out, so one grazing touch is one event."});
}

void declare_mass_and_geometry(ParamSet& params, QuadrotorParams& c, const QuadrotorParams& d) {
  const std::string p = "physics.";
  params.add(&c.mass_kg, {p + "mass", 0.1, 20.0, "kg",
                          "Take-off mass of the paper's quadrotor (Sec. V: 1.23 kg)."});
  const char* inertia_reason =
      "RotorS hummingbird (0.68 kg, arm 0.17 m: 0.007/0.007/0.012) scaled by mass and arm^2 gives "
      "0.0082/0.014; a point-mass sum of motors, battery, computer and L515 gives 0.004/0.0074; "
      "defaults 0.0075/0.0075/0.013 sit near the scaled reference (payload mounted off-centre).";
  params.add(&c.inertia_xx_kg_m2,
             {p + "inertia_xx", 1e-4, 1.0, "kg m^2", inertia_reason});
  params.add(&c.inertia_yy_kg_m2,
             {p + "inertia_yy", 1e-4, 1.0, "kg m^2", inertia_reason});
  params.add(&c.inertia_zz_kg_m2,
             {p + "inertia_zz", 1e-4, 1.0, "kg m^2",
              "Yaw inertia ~ Ixx + Iyy minus the vertical spread of the payload."});
  params.add(&c.arm_length_m,
             {p + "arm_length", 0.05, 1.0, "m",
              "Centre to rotor hub along the diagonal: 0.40 m tip-to-tip (paper) / 2 minus the "
              "prop radius 0.0635 m = 0.1365 m."});
  params.add(&c.rotor_radius_m, {p + "rotor_radius", 0.01, 0.5, "m",
                                 "5-inch propeller: 2.5 in = 0.0635 m."});
  params.add(&c.rotor_height_m,
             {p + "rotor_height", -0.1, 0.1, "m",
              "Rotor plane above the centre of mass: props on top of 2207 motors, battery and "
              "computer below the arms."});
  params.add(&c.body_length_m, {p + "body_length", 0.01, 0.5, "m",
                                "Central body box along x (stack, computer, L515 front)."});
  params.add(&c.body_width_m,
             {p + "body_width", 0.01, 0.5, "m", "Central body box along y."});
  params.add(&c.body_height_m, {p + "body_height", 0.01, 0.3, "m",
                                "Central body box along z, centred on the centre of mass."});
  params.add_int(&c.rim_points,
                 {p + "rim_points", 4, 64, "1",
                  "Contact samples per propeller-disk rim: 16 leaves <= 1.6 mm sagitta on the "
                  "0.0635 m rim.",
                  true});
}

void declare_propulsion(ParamSet& params, QuadrotorParams& c, const QuadrotorParams& d) {
  const std::string p = "physics.";
  params.add(&c.thrust_coefficient,
             {p + "thrust_coefficient", 1e-8, 1e-4, "N s^2/rad^2",
              "k_f = C_T rho D^4 / (4 pi^2) with C_T ~ 0.11 for a 5x4.3x3 prop, rho 1.225: "
              "hover at 1841 rad/s (17.6k rpm), 43% of max thrust."});
  params.add(&c.torque_coefficient,
             {p + "torque_coefficient", 1e-10, 1e-5, "N m s^2/rad^2",
              "k_m = k_f * (C_Q/C_T) * D ~ k_f * 0.077 * 0.127 m ~ 0.01 k_f (C_P ~ 0.055 for "
              "5-inch props)."});
  params.add(&c.motor_tau_up_s,
             {p + "motor_tau_up", 0.001, 0.5, "s",
              "First-order spin-up lag; public simulators use 5-50 ms (RotorS 12.5 ms), 30-33 ms "
              "is the common racing-quad figure (domain facts)."});
  params.add(&c.motor_tau_down_s,
             {p + "motor_tau_down", 0.001, 0.5, "s",
              "Spin-down lag, slower than spin-up (no active braking; RotorS 25 ms vs 12.5 ms)."});
  params.add(&c.motor_speed_min_rad_s,
             {p + "motor_speed_min", 0.0, 1000.0, "rad/s",
              "Idle speed of an armed motor (airmode idle ~5% throttle)."});
  params.add(&c.motor_speed_max_rad_s,
             {p + "motor_speed_max", 100.0, 10000.0, "rad/s",
              "Loaded full-throttle speed of a 5-inch prop (~26.7k rpm): 6.98 N per rotor, "
              "thrust-to-weight 2.31."});
}

void declare_drag(ParamSet& params, QuadrotorParams& c, const QuadrotorParams& d) {
  const std::string p = "physics.";
  const char* horizontal =
      "Mass-normalised linear rotor drag (Faessler 2018): level flight balances at "
      "tan(pitch) = d v / g, so the paper's 0.041 rad per m/s gives d = g tan(0.041) = 0.402; "
      "identified racing-quad values 0.39-0.54.";
  params.add(&c.drag_x_per_s, {p + "drag_x", 0.0, 5.0, "1/s", horizontal});
  params.add(&c.drag_y_per_s, {p + "drag_y", 0.0, 5.0, "1/s", horizontal});
  params.add(&c.drag_z_per_s,
             {p + "drag_z", 0.0, 5.0, "1/s",
              "Vertical rotor drag is ~0 in published identifications (domain facts)."});
  params.add(&c.rate_damping_N_m_s,
             {p + "rate_damping", 0.0, 0.1, "N m s/rad",
              "Aerodynamic body-rate damping (rotor inflow asymmetry); small: time constant "
              "Ixx/c ~ 37 s, so the rate loop, not the air, damps rotation."});
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("QuadrotorParams: " + what);
}

}  // namespace

void declare_params(ParamSet& params, QuadrotorParams& config) {
  const QuadrotorParams defaults{};
  declare_mass_and_geometry(params, config, defaults);
  declare_propulsion(params, config, defaults);
  declare_drag(params, config, defaults);
  declare_contact(params, config.contact);
}

void validate(const QuadrotorParams& p) {
  require(p.mass_kg > 0.0, "physics.mass must be positive, got " + std::to_string(p.mass_kg));
  require(p.motor_speed_min_rad_s < p.motor_speed_max_rad_s,
          "physics.motor_speed_min (" + std::to_string(p.motor_speed_min_rad_s) +
              ") must be below physics.motor_speed_max (" +
              std::to_string(p.motor_speed_max_rad_s) + ")");
  const double w_hover = hover_rotor_speed(p);
  require(w_hover > p.motor_speed_min_rad_s && w_hover < p.motor_speed_max_rad_s,
          "hover speed " + std::to_string(w_hover) +
              " rad/s lies outside [physics.motor_speed_min, "
              "physics.motor_speed_max] = [" +
              std::to_string(p.motor_speed_min_rad_s) + ", " +
              std::to_string(p.motor_speed_max_rad_s) + "]: the vehicle cannot hover");
  require(p.arm_length_m > p.rotor_radius_m,
          "physics.arm_length (" + std::to_string(p.arm_length_m) +
              ") must exceed physics.rotor_radius (" + std::to_string(p.rotor_radius_m) + ")");
}

Mat3 inertia_matrix(const QuadrotorParams& p) {
  return Vec3(p.inertia_xx_kg_m2, p.inertia_yy_kg_m2, p.inertia_zz_kg_m2).asDiagonal();
}

Mat3 drag_matrix(const QuadrotorParams& p) {
  return Vec3(p.drag_x_per_s, p.drag_y_per_s, p.drag_z_per_s).asDiagonal();
}

Vec3 rotor_position_body(const QuadrotorParams& p, int rotor) {
  // Front-left, front-right, rear-right, rear-left on the diagonals.
  static constexpr std::array<double, kNumRotors> kSignX = {+1.0, +1.0, -1.0, -1.0};
  static constexpr std::array<double, kNumRotors> kSignY = {+1.0, -1.0, -1.0, +1.0};
  const double a = p.arm_length_m / std::sqrt(2.0);
  return {kSignX.at(rotor) * a, kSignY.at(rotor) * a, p.rotor_height_m};
}

double hover_rotor_speed(const QuadrotorParams& p) {
  return std::sqrt(p.mass_kg * kGravity / (kNumRotors * p.thrust_coefficient));
}

double max_rotor_thrust(const QuadrotorParams& p) {
  return p.thrust_coefficient * p.motor_speed_max_rad_s * p.motor_speed_max_rad_s;
}

Eigen::Matrix4d allocation_matrix(const QuadrotorParams& p) {
  Eigen::Matrix4d a;
  for (int i = 0; i < kNumRotors; ++i) {
    const Vec3 r = rotor_position_body(p, i);
    a(0, i) = p.thrust_coefficient;
    a(1, i) = p.thrust_coefficient * r.y();  // thrust along +z at r: tau = r x F
    a(2, i) = -p.thrust_coefficient * r.x();
    a(3, i) = -kRotorSpinDirection[i] * p.torque_coefficient;  // reaction torque
  }
  return a;
}

}  // namespace tunnelfly::sim
