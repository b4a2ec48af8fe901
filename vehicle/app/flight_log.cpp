#include "vehicle/app/flight_log.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/text/number_format.h"

namespace tunnelfly::app {

FlightCsvLog::FlightCsvLog(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error("cannot write flight log '" + path + "'");
  out_ << "t_s,p_x,p_y,p_z,v_x,v_y,v_z,roll_rad,pitch_rad,yaw_rad,"
          "cmd_p_x,cmd_p_y,cmd_p_z,cmd_v_x,cmd_v_y,cmd_v_z,cmd_yaw_rad,"
          "clearance_m,s_m,in_tunnel,err_longitudinal_m,err_lateral_m,err_vertical_m\n";
  out_.precision(6);
}

void FlightCsvLog::write(const RigidBodyState& x, const ReferenceState& r, double clearance_m,
                         const TunnelFrame& f, double s_m) {
  // ZYX Euler angles of R_world_body (yaw about z, then pitch about y, then roll about x), computed
  // directly so that they keep their usual ranges (Eigen's eulerAngles may flip them).
  const Mat3 R = x.q_world_body.toRotationMatrix();
  const Vec3 ypr(std::atan2(R(1, 0), R(0, 0)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                 std::atan2(R(2, 1), R(2, 2)));
  const Vec3 e = x.p_world_body - r.p_world;
  out_ << x.t_s << ',' << x.p_world_body.x() << ',' << x.p_world_body.y() << ','
       << x.p_world_body.z() << ',' << x.v_world.x() << ',' << x.v_world.y() << ',' << x.v_world.z()
       << ',' << ypr[2] << ',' << ypr[1] << ',' << ypr[0] << ',' << r.p_world.x() << ','
       << r.p_world.y() << ',' << r.p_world.z() << ',' << r.v_world.x() << ',' << r.v_world.y()
       << ',' << r.v_world.z() << ',' << r.yaw_rad << ',' << clearance_m << ',' << s_m << ','
       << (f.inside ? 1 : 0) << ',' << e.dot(f.tangent) << ',' << e.dot(f.left) << ','
       << e.dot(f.up) << '\n';
}

TumTrajectoryLog::TumTrajectoryLog(const std::string& path) : out_(path) {
  if (!out_) throw std::runtime_error("cannot write trajectory log '" + path + "'");
  out_ << "# timestamp tx ty tz qx qy qz qw\n";
}

void TumTrajectoryLog::write(const RigidBodyState& x) {
  const Quat q = x.q_world_body.normalized();
  out_ << text::format_number("%.6f", x.t_s) << ' '
       << text::format_vec3("%.9f %.9f %.9f", x.p_world_body) << ' '
       << text::format_vec3("%.9f %.9f %.9f", Vec3(q.x(), q.y(), q.z())) << ' '
       << text::format_number("%.9f", q.w()) << '\n';
}

}  // namespace tunnelfly::app
