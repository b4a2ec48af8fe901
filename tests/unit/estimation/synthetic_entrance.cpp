#include "tests/unit/estimation/synthetic_entrance.h"

#include <cmath>
#include <limits>
#include <opencv2/aruco.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace tunnelfly::estimation::testing {
namespace {

constexpr double kTexelM = 0.001;  // face texture resolution [m]
constexpr int kSupersample = 2;    // grey image rendered at 2x, then area-averaged
constexpr uint8_t kFaceDn = 150, kWhiteDn = 235, kBlackDn = 25, kHoleDn = 15, kBackgroundDn = 90;
constexpr double kQuietZone = 0.25;  // white margin around a marker, fraction of its side

Mat3 optical_in_body() {
  Mat3 r;
  r.col(0) = -Vec3::UnitY();  // x right
  r.col(1) = -Vec3::UnitZ();  // y down
  r.col(2) = Vec3::UnitX();   // z forward
  return r;
}

CameraIntrinsics pinhole(int w, int h, double hfov, double vfov) {
  CameraIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = 0.5 * w / std::tan(0.5 * hfov);
  k.fy = 0.5 * h / std::tan(0.5 * vfov);
  k.cx = 0.5 * (w - 1);
  k.cy = 0.5 * (h - 1);
  return k;
}

// Index of the texel whose left (top) edge lies at face coordinate m; texel centres sit at
// (i - (n - 1) / 2) * kTexelM, so with n even the edges fall on whole millimetres.
int texel(double m, int n) { return static_cast<int>(std::lround(m / kTexelM + 0.5 * n)); }

// The face as an albedo texture: face grey, dark opening, white quiet zones, ArUco codes.
cv::Mat face_texture(const EntranceFace& face) {
  const int n = 2 * static_cast<int>(std::lround(face.face_half_m / kTexelM));
  cv::Mat tex(n, n, CV_8UC1, cv::Scalar(kFaceDn));
  const int h0 = texel(-face.opening_half_m, n), h1 = texel(face.opening_half_m, n);
  tex(cv::Rect(h0, h0, h1 - h0, h1 - h0)).setTo(kHoleDn);
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const double side = face.marker_side_m, quiet = (1.0 + 2.0 * kQuietZone) * side;
  for (const auto& m : face.markers) {
    const int q0u = texel(m.u_m - 0.5 * quiet, n), q0v = texel(m.v_m - 0.5 * quiet, n);
    const int qs = static_cast<int>(std::lround(quiet / kTexelM));
    tex(cv::Rect(q0u, q0v, qs, qs)).setTo(kWhiteDn);
    const int s = static_cast<int>(std::lround(side / kTexelM));
    cv::Mat code;
    cv::aruco::drawMarker(dictionary, m.id, s, code, 1);
    code = code * ((kWhiteDn - kBlackDn) / 255.0) + kBlackDn;
    code.copyTo(tex(cv::Rect(texel(m.u_m - 0.5 * side, n), texel(m.v_m - 0.5 * side, n), s, s)));
  }
  return tex;
}

Vec3 world_to_cam(const CameraExtrinsics& ext, const BodyPose& body, const Vec3& p_world) {
  const Mat3 R_world_cam = body.q_world_body.toRotationMatrix() * ext.R_body_cam;
  const Vec3 p_world_cam = body.q_world_body * ext.p_body_cam + body.p_world_body;
  return R_world_cam.transpose() * (p_world - p_world_cam);
}

}  // namespace

EntranceFace yawed_face(double yaw_rad) {
  EntranceFace face;
  const Eigen::AngleAxisd yaw(yaw_rad, Vec3::UnitZ());
  face.normal_world = yaw * face.normal_world;
  face.right_world = yaw * face.right_world;
  return face;
}

CameraRig default_rig() {
  CameraRig rig;
  rig.grey_k = pinhole(640, 480, 70.0 * M_PI / 180.0, 55.0 * M_PI / 180.0);
  rig.depth_k = pinhole(320, 240, 70.0 * M_PI / 180.0, 55.0 * M_PI / 180.0);
  rig.grey_ext.p_body_cam = Vec3(0.10, -0.015, 0.005);
  rig.grey_ext.R_body_cam = optical_in_body();
  rig.depth_ext.p_body_cam = Vec3(0.095, 0.02, -0.01);
  rig.depth_ext.R_body_cam =
      Eigen::AngleAxisd(1.0 * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix() * optical_in_body();
  return rig;
}

BodyPose pose_facing(const EntranceFace& face, double distance_m, double right_m, double down_m,
                     double yaw_rad, double pitch_rad) {
  BodyPose pose;
  pose.p_world_body = face.point(right_m, down_m) - distance_m * face.normal_world;
  const double yaw0 = std::atan2(face.normal_world.y(), face.normal_world.x());
  pose.q_world_body = Eigen::AngleAxisd(yaw0 + yaw_rad, Vec3::UnitZ()) *
                      Eigen::AngleAxisd(pitch_rad, Vec3::UnitY());
  return pose;
}

GreyFrame render_grey(const EntranceFace& face, const CameraRig& rig, const BodyPose& body,
                      double noise_sigma_dn, uint64_t seed) {
  const cv::Mat tex = face_texture(face);
  const double c = 0.5 * (tex.cols - 1) * kTexelM;
  // texel -> face (u, v, 1) -> camera frame -> supersampled pixel.
  Eigen::Matrix3d texel_to_face;
  texel_to_face << kTexelM, 0, -c, 0, kTexelM, -c, 0, 0, 1;
  Eigen::Matrix3d face_to_cam;
  const Vec3 origin = world_to_cam(rig.grey_ext, body, face.p_world_center);
  face_to_cam.col(0) =
      world_to_cam(rig.grey_ext, body, face.p_world_center + face.right_world) - origin;
  face_to_cam.col(1) =
      world_to_cam(rig.grey_ext, body, face.p_world_center + face.down_world()) - origin;
  face_to_cam.col(2) = origin;
  const CameraIntrinsics& k = rig.grey_k;
  Eigen::Matrix3d K2;
  K2 << kSupersample * k.fx, 0, kSupersample * k.cx + 0.5 * (kSupersample - 1), 0,
      kSupersample * k.fy, kSupersample * k.cy + 0.5 * (kSupersample - 1), 0, 0, 1;
  const Eigen::Matrix3d H = K2 * face_to_cam * texel_to_face;
  cv::Mat H_cv;
  cv::eigen2cv(H, H_cv);
  cv::Mat big;
  cv::warpPerspective(tex, big, H_cv, cv::Size(k.width * kSupersample, k.height * kSupersample),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(kBackgroundDn));
  cv::Mat img;
  cv::resize(big, img, cv::Size(k.width, k.height), 0, 0, cv::INTER_AREA);
  GreyFrame frame;
  frame.intrinsics = k;
  frame.extrinsics = rig.grey_ext;
  frame.pixels.assign(img.datastart, img.dataend);
  if (noise_sigma_dn > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noise_sigma_dn);
    for (auto& p : frame.pixels) p = cv::saturate_cast<uint8_t>(p + noise(rng));
  }
  return frame;
}

DepthFrame render_depth(const EntranceFace& face, const CameraRig& rig, const BodyPose& body,
                        double noise_sigma_m, uint64_t seed) {
  DepthFrame frame;
  const CameraIntrinsics& k = rig.depth_k;
  frame.intrinsics = k;
  frame.extrinsics = rig.depth_ext;
  frame.depth_m.assign(static_cast<size_t>(k.width) * k.height, 0.0f);
  const Mat3 R_world_cam = body.q_world_body.toRotationMatrix() * rig.depth_ext.R_body_cam;
  const Vec3 o = body.q_world_body * rig.depth_ext.p_body_cam + body.p_world_body;
  const Vec3& n = face.normal_world;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma_m);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 dir = R_world_cam * Vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double t = n.dot(face.p_world_center - o) / n.dot(dir);  // z-depth: dir has z = 1
      if (!(t > 0.0)) continue;
      const Vec3 rel = o + t * dir - face.p_world_center;
      const double a = rel.dot(face.right_world), b = rel.dot(face.down_world());
      if (std::abs(a) > face.face_half_m || std::abs(b) > face.face_half_m) continue;
      if (std::abs(a) < face.opening_half_m && std::abs(b) < face.opening_half_m) {
        t = n.dot(face.p_world_center + face.interior_depth_m * n - o) / n.dot(dir);
      }
      const double z = t + (noise_sigma_m > 0.0 ? noise(rng) : 0.0);
      frame.depth_m[static_cast<size_t>(v) * k.width + u] = static_cast<float>(z);
    }
  }
  return frame;
}

Vec3 marker_center_world(const EntranceFace& face, const FaceMarker& m) {
  return face.point(m.u_m, m.v_m);
}

std::vector<Vec3> marker_corners_world(const EntranceFace& face, const FaceMarker& m) {
  const double h = 0.5 * face.marker_side_m;
  return {face.point(m.u_m - h, m.v_m - h), face.point(m.u_m + h, m.v_m - h),
          face.point(m.u_m + h, m.v_m + h), face.point(m.u_m - h, m.v_m + h)};
}

Eigen::Vector2d project(const CameraIntrinsics& k, const CameraExtrinsics& ext,
                        const BodyPose& body, const Vec3& p_world) {
  const Vec3 p = world_to_cam(ext, body, p_world);
  if (!(p.z() > 0.0)) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

}  // namespace tunnelfly::estimation::testing
