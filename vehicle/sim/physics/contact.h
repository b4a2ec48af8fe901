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
  std::vector<Vec3> points_body;  // sample points [m], body frame
  std::vector<int> part;          // part index of each point
  double bounding_radius_m = 0.0;  // max |point|: no contact possible while sdf(centre) exceeds it
};

ContactGeometry make_contact_geometry(const QuadrotorParams& p);

struct ContactWrench {
  Vec3 f_world = Vec3::Zero();
  Vec3 tau_body = Vec3::Zero();
  bool active = false;
};

// Result of the per-step contact scan at the end of a step.
struct ContactScan {
  double clearance_m = 0.0;                       // min signed distance over all points
  std::array<double, kNumContactParts> part_clearance_m{};
  std::array<int, kNumContactParts> deepest_point{};  // index into points_body
};

class ContactModel {
 public:
  ContactModel(const QuadrotorParams& p, const World* world);
  // Contact wrench at a state (used inside every RK4 stage). Zero without a world.
  ContactWrench wrench(const Vec3& p_world, const Quat& q_world_body, const Vec3& v_world,
                       const Vec3& w_body) const;
  // Signed distances of every point (exact), for clearance and contact starts.
  ContactScan scan(const Vec3& p_world, const Quat& q_world_body) const;
  // Normal approach speed (>0 when moving into the solid) of a body point.
  double approach_speed(int point, const Vec3& p_world, const Quat& q_world_body,
                        const Vec3& v_world, const Vec3& w_body) const;
  const ContactGeometry& geometry() const { return geometry_; }

 private:
  QuadrotorParams params_;
  const World* world_;
  ContactGeometry geometry_;
};

}  // namespace tunnelfly::sim
