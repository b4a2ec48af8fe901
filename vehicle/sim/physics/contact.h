#pragma once
// Contact between the vehicle's body geometry and the world's solids: the central body box
// (8 corners + 6 face centres) and the four propeller disks (rim samples), checked against
// World::signed_distance. Penetrating points get a spring-damper normal force plus regularised
// Coulomb friction. Detection of contact starts (events, hard impacts) runs once per step.
#include <array>
#include <vector>

#include "common/math/types.h"
#include "vehicle/sim/physics/quadrotor_params.h"

namespace tunnelfly::sim {

class World;

// Part 0 is the central body, parts 1..4 are the propeller disks of rotors 0..3.
constexpr int kNumContactParts = 1 + kNumRotors;

struct ContactGeometry {
  std::vector<Vec3> points_body;   // sample points [m], body frame, grouped by part
  std::vector<int> part;           // part index of each point
  double bounding_radius_m = 0.0;  // max |point|: no contact possible while sdf(centre) exceeds it
  // Per part: centre (body frame), radius of the sphere around it holding its points, and the
  // range [first, last) of its points. Signed distances are 1-Lipschitz, so a part whose centre
  // is farther than its radius from every solid cannot touch and needs no per-point queries.
  std::array<Vec3, kNumContactParts> part_center_body{};
  std::array<double, kNumContactParts> part_radius_m{};
  std::array<int, kNumContactParts> part_first{}, part_last{};
};

ContactGeometry make_contact_geometry(const QuadrotorParams& p);

struct ContactWrench {
  Vec3 f_world = Vec3::Zero();
  Vec3 tau_body = Vec3::Zero();
  bool active = false;
};

// Result of the per-step contact scan at the end of a step.
struct ContactScan {
  double clearance_m = 0.0;  // min signed distance over all points (exact)
  // Exact for parts near a surface; for a part that can be neither the closest one nor touching,
  // a lower bound above the release clearance (its points were not queried).
  std::array<double, kNumContactParts> part_clearance_m{};
  std::array<int, kNumContactParts> deepest_point{};  // index into points_body, -1 if not queried
};

class ContactModel {
 public:
  ContactModel(const QuadrotorParams& p, const World* world);
  // Contact wrench at a state (used inside every RK4 stage). Zero without a world.
  ContactWrench wrench(const Vec3& p_world, const Quat& q_world_body, const Vec3& v_world,
                       const Vec3& w_body) const;
  // Signed distances for clearance and contact starts (per-part culling, see ContactScan).
  ContactScan scan(const Vec3& p_world, const Quat& q_world_body) const;
  // Normal approach speed (>0 when moving into the solid) of a body point.
  double approach_speed(int point, const Vec3& p_world, const Quat& q_world_body,
                        const Vec3& v_world, const Vec3& w_body) const;
  const ContactGeometry& geometry() const { return geometry_; }

 private:
  void add_part_wrench(int part, const Vec3& p_world, const Mat3& R_world_body, const Vec3& v_world,
                       const Vec3& w_body, ContactWrench* out) const;
  QuadrotorParams params_;
  const World* world_;
  ContactGeometry geometry_;
};

}  // namespace tunnelfly::sim
