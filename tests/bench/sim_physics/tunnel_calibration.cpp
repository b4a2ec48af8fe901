// Calibration figures for the confined-space disturbance model: flies the straight 0.6 m tunnel
// (and the open world) at several speeds with a plain reference controller at 1 kHz on the true
// state, and prints the lateral / vertical RMS error, wall contacts and crashes over seeds.
// The reference controller (PD position loop with the nominal drag feed-forward, geometric
// attitude P, rate P, exact mixer) lives here only to size the disturbances; the product
// controller is vehicle/control.
#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <string>

#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

struct Gains {
  double kp = 5.0, kv = 4.2;  // position loop, like the control module's defaults
  double k_att = 10.0;        // [1/s] attitude error -> rate
  double k_rate = 30.0;       // [1/s] rate error -> angular acceleration
};

Vec3 vee(const Mat3& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

MotorCommand control(const QuadrotorSim& sim, const Vec3& p_ref, const Vec3& v_ref,
                     const Gains& g) {
  const QuadrotorParams& qp = sim.params();
  const RigidBodyState& s = sim.state();
  const Mat3 R = s.q_world_body.toRotationMatrix();
  const Vec3 a_drag = R * drag_matrix(qp) * R.transpose() * v_ref;
  const Vec3 a_des =
      g.kp * (p_ref - s.p_world_body) + g.kv * (v_ref - s.v_world) + a_drag + Vec3(0, 0, kGravity);
  const Vec3 z_des = a_des.normalized();
  const Vec3 x_c = Vec3::UnitX();
  const Vec3 y_des = z_des.cross(x_c).normalized();
  Mat3 R_des;
  R_des << y_des.cross(z_des), y_des, z_des;
  const Vec3 e_R = 0.5 * vee(R_des.transpose() * R - R.transpose() * R_des);
  const Vec3 w_des = -g.k_att * e_R;
  const Mat3 J = inertia_matrix(qp);
  const Vec3 tau = J * (g.k_rate * (w_des - s.w_body)) + s.w_body.cross(J * s.w_body);
  const double thrust = qp.mass_kg * a_des.dot(R.col(2));
  const Eigen::Vector4d w2 =
      allocation_matrix(qp).inverse() * Eigen::Vector4d(thrust, tau.x(), tau.y(), tau.z());
  MotorCommand cmd;
  for (int i = 0; i < 4; ++i) cmd.w_rad_s[i] = std::sqrt(std::max(w2[i], 0.0));
  return cmd;
}

struct FlightStats {
  double rms_lateral = 0, rms_vertical = 0, max_lateral = 0;
  int contacts = 0;
  bool crashed = false;
};

FlightStats fly(const World& world, double speed, uint64_t seed, double z_axis) {
  QuadrotorSim sim(QuadrotorParams{}, AeroParams{}, &world, seed);
  const double x0 = 0.3, x1 = 5.7;
  RigidBodyState s0;
  s0.p_world_body = Vec3(x0, 0.0, z_axis);
  s0.v_world = Vec3(speed, 0, 0);
  sim.reset(s0);
  FlightStats st;
  double sum_y2 = 0, sum_z2 = 0;
  int n = 0;
  const Gains g;
  while (sim.state().p_world_body.x() < x1 && sim.state().t_s < 60.0 && !sim.crashed()) {
    const Vec3 p_ref(x0 + speed * sim.state().t_s, 0.0, z_axis);
    sim.step(0.001, control(sim, p_ref, Vec3(speed, 0, 0), g));
    const Vec3 e = sim.state().p_world_body - p_ref;
    if (sim.state().t_s > 1.0) {  // after the first second: settled filter, no start transient
      sum_y2 += e.y() * e.y();
      sum_z2 += e.z() * e.z();
      st.max_lateral = std::max(st.max_lateral, std::abs(e.y()));
      ++n;
    }
  }
  st.rms_lateral = std::sqrt(sum_y2 / std::max(n, 1));
  st.rms_vertical = std::sqrt(sum_z2 / std::max(n, 1));
  st.contacts = static_cast<int>(sim.contacts().size());
  st.crashed = sim.crashed();
  return st;
}

void report(const char* name, const World& world, double z_axis) {
  std::printf("%s: speed  rms_lat[cm]  rms_vert[cm]  max_lat[cm]  flights_with_contact  crashes\n",
              name);
  for (double v : {0.2, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}) {
    const int seeds = 10;
    double lat = 0, vert = 0, max_lat = 0;
    int touched = 0, crashed = 0;
    for (int k = 0; k < seeds; ++k) {
      const FlightStats s = fly(world, v, 1000 + k, z_axis);
      lat += s.rms_lateral / seeds;
      vert += s.rms_vertical / seeds;
      max_lat = std::max(max_lat, s.max_lateral);
      touched += s.contacts > 0;
      crashed += s.crashed;
    }
    std::printf("  %4.1f   %8.2f   %8.2f   %8.2f   %4d/%d   %4d/%d\n", v, 100 * lat, 100 * vert,
                100 * max_lat, touched, seeds, crashed, seeds);
  }
}

// Destabilising lateral stiffness of the near-wall attraction: d(pull)/d(offset) [N/m], hovering.
void report_wall_stiffness(const World& world, double z_axis) {
  std::printf("near-wall pull: speed  stiffness_on_axis[N/m]  pull_at_5cm[N]  pull_at_10cm[N]\n");
  const double w = hover_rotor_speed(QuadrotorParams{});
  for (double v : {0.0, 1.0, 1.5, 2.0, 2.5}) {
    auto pull = [&](double y) {
      AeroModel model(QuadrotorParams{}, AeroParams{}, &world, 1);
      RigidBodyState s;
      s.p_world_body = Vec3(3.0, y, z_axis);
      s.v_world = Vec3(v, 0, 0);
      return model.update(s, {w, w, w, w}, 0.001).f_world_wall_steady.y();
    };
    std::printf("  %4.1f   %8.3f   %8.4f   %8.4f\n", v, (pull(0.005) - pull(-0.005)) / 0.01,
                pull(0.05), pull(0.10));
  }
}

}  // namespace
}  // namespace tunnelfly::sim

int main() {
  using namespace tunnelfly::sim;
  const World straight(resolve_world("straight"));
  const World open(resolve_world("open"));
  report_wall_stiffness(straight, 0.5);
  report("straight 0.6 m", straight, 0.5);
  report("open air", open, 1.0);
  return 0;
}
