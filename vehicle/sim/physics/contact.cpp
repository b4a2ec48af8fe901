#include "vehicle/sim/physics/contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

void add_point(ContactGeometry* g, const Vec3& p, int part) {
  g->points_body.push_back(p);
  g->part.push_back(part);
  g->bounding_radius_m = std::max(g->bounding_radius_m, p.norm());
}

void close_part(ContactGeometry* g, int part, const Vec3& center_body, int first) {
  g->part_center_body[part] = center_body;
  g->part_first[part] = first;
  g->part_last[part] = static_cast<int>(g->points_body.size());
  double r = 0.0;
  for (int k = first; k < g->part_last[part]; ++k) {
    r = std::max(r, (g->points_body[k] - center_body).norm());
  }
  g->part_radius_m[part] = r;
}

void add_body_box(const QuadrotorParams& p, ContactGeometry* g) {
  const Vec3 half(0.5 * p.body_length_m, 0.5 * p.body_width_m, 0.5 * p.body_height_m);
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      for (int sz = -1; sz <= 1; sz += 2) add_point(g, half.cwiseProduct(Vec3(sx, sy, sz)), 0);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {  // face centres, for flat contact on a face
    for (int s = -1; s <= 1; s += 2) {
      Vec3 c = Vec3::Zero();
      c[axis] = s * half[axis];
      add_point(g, c, 0);
    }
  }
  close_part(g, 0, Vec3::Zero(), 0);
}

}  // namespace

ContactGeometry make_contact_geometry(const QuadrotorParams& p) {
  ContactGeometry g;
  add_body_box(p, &g);
  for (int i = 0; i < kNumRotors; ++i) {
    const Vec3 hub = rotor_position_body(p, i);
    const int first = static_cast<int>(g.points_body.size());
    for (int k = 0; k < p.rim_points; ++k) {
      const double a = 2.0 * M_PI * k / p.rim_points;
      add_point(&g, hub + p.rotor_radius_m * Vec3(std::cos(a), std::sin(a), 0.0), 1 + i);
    }
    close_part(&g, 1 + i, hub, first);
  }
  return g;
}

ContactModel::ContactModel(const QuadrotorParams& p, const World* world)
    : params_(p), world_(world), geometry_(make_contact_geometry(p)) {}

ContactWrench ContactModel::wrench(const Vec3& p_world, const Quat& q_world_body,
                                   const Vec3& v_world, const Vec3& w_body) const {
  ContactWrench out;
  if (world_ == nullptr) return out;
  // A signed distance is 1-Lipschitz: no point can penetrate while the centre is this far out.
  if (world_->signed_distance(p_world) > geometry_.bounding_radius_m) return out;
  const Mat3 R_world_body = q_world_body.toRotationMatrix();
  for (int part = 0; part < kNumContactParts; ++part) {
    const Vec3 c_world = p_world + R_world_body * geometry_.part_center_body[part];
    if (world_->signed_distance(c_world) > geometry_.part_radius_m[part]) continue;
    add_part_wrench(part, p_world, R_world_body, v_world, w_body, &out);
  }
  return out;
}

void ContactModel::add_part_wrench(int part, const Vec3& p_world, const Mat3& R_world_body,
                                   const Vec3& v_world, const Vec3& w_body,
                                   ContactWrench* out) const {
  const ContactParams& c = params_.contact;
  for (int k = geometry_.part_first[part]; k < geometry_.part_last[part]; ++k) {
    const Vec3& r_body = geometry_.points_body[k];
    const Vec3 p_point = p_world + R_world_body * r_body;
    const double depth = -world_->signed_distance(p_point);
    if (depth <= 0.0) continue;
    const Vec3 n = world_->surface_normal(p_point);
    const Vec3 v_point = v_world + R_world_body * w_body.cross(r_body);
    const double v_n = v_point.dot(n);
    const double f_n = std::max(0.0, c.stiffness_N_per_m * depth - c.damping_N_s_per_m * v_n);
    const Vec3 v_t = v_point - v_n * n;
    const double slip =
        std::sqrt(v_t.squaredNorm() + c.friction_slip_speed_mps * c.friction_slip_speed_mps);
    const Vec3 f = f_n * n - c.friction_coefficient * f_n * v_t / slip;
    out->f_world += f;
    out->tau_body += r_body.cross(R_world_body.transpose() * f);
    out->active = true;
  }
}

ContactScan ContactModel::scan(const Vec3& p_world, const Quat& q_world_body) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ContactScan s;
  s.part_clearance_m.fill(kInf);
  s.deepest_point.fill(-1);
  s.clearance_m = kInf;
  if (world_ == nullptr) return s;
  const Mat3 R_world_body = q_world_body.toRotationMatrix();
  // Lower bound of each part's clearance from its centre's distance; visit the closest first so
  // that the others are usually culled.
  std::array<double, kNumContactParts> lower{};
  std::array<int, kNumContactParts> order{};
  for (int part = 0; part < kNumContactParts; ++part) {
    const Vec3 c_world = p_world + R_world_body * geometry_.part_center_body[part];
    lower[part] = world_->signed_distance(c_world) - geometry_.part_radius_m[part];
    order[part] = part;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lower[a] < lower[b]; });
  for (int part : order) {
    if (lower[part] >= s.clearance_m && lower[part] > params_.contact.release_clearance_m) {
      s.part_clearance_m[part] = lower[part];
      continue;
    }
    for (int k = geometry_.part_first[part]; k < geometry_.part_last[part]; ++k) {
      const double d = world_->signed_distance(p_world + R_world_body * geometry_.points_body[k]);
      if (d < s.part_clearance_m[part]) {
        s.part_clearance_m[part] = d;
        s.deepest_point[part] = k;
      }
    }
    s.clearance_m = std::min(s.clearance_m, s.part_clearance_m[part]);
  }
  return s;
}

double ContactModel::approach_speed(int point, const Vec3& p_world, const Quat& q_world_body,
                                    const Vec3& v_world, const Vec3& w_body) const {
  if (world_ == nullptr || point < 0) return 0.0;
  const Mat3 R_world_body = q_world_body.toRotationMatrix();
  const Vec3& r_body = geometry_.points_body[point];
  const Vec3 n = world_->surface_normal(p_world + R_world_body * r_body);
  const Vec3 v_point = v_world + R_world_body * w_body.cross(r_body);
  return -v_point.dot(n);
}

}  // namespace tunnelfly::sim
