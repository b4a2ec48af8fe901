#include "vehicle/mapping/depth_to_cloud.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::mapping {
namespace {

void check_frame(const DepthFrame& frame) {
  const CameraIntrinsics& k = frame.intrinsics;
  const std::size_t expected = static_cast<std::size_t>(std::max(k.width, 0)) *
                               static_cast<std::size_t>(std::max(k.height, 0));
  if (frame.depth_m.size() != expected) {
    throw std::invalid_argument("DepthFrame.depth_m has " + std::to_string(frame.depth_m.size()) +
                                " values, expected width*height = " + std::to_string(k.width) +
                                "*" + std::to_string(k.height));
  }
  if (expected > 0 && !(k.fx > 0.0 && k.fy > 0.0)) {
    throw std::invalid_argument("DepthFrame.intrinsics fx = " + std::to_string(k.fx) +
                                ", fy = " + std::to_string(k.fy) + " must be > 0");
  }
}

}  // namespace

WorldCloud depth_to_world_cloud(const DepthFrame& frame, const Vec3& p_world_body,
                                const Quat& q_world_body, const DepthToCloudConfig& config) {
  check_frame(frame);
  const CameraIntrinsics& k = frame.intrinsics;
  const Mat3 R_world_body = q_world_body.normalized().toRotationMatrix();
  const Mat3 R_world_cam = R_world_body * frame.extrinsics.R_body_cam;
  WorldCloud cloud;
  cloud.p_world_sensor = R_world_body * frame.extrinsics.p_body_cam + p_world_body;

  const int stride = std::max(config.pixel_stride, 1);
  const float min_depth = static_cast<float>(config.min_depth_m);
  const float max_depth = static_cast<float>(config.max_depth_m);
  const double clear_range_m = config.no_return_clear_m;
  const bool clear = clear_range_m > 0.0;
  cloud.points_world.reserve(
      static_cast<std::size_t>((k.width / stride + 1) * (k.height / stride + 1)));
  for (int v = 0; v < k.height; v += stride) {
    const double ray_y = (v - k.cy) / k.fy;
    const float* row = frame.depth_m.data() + static_cast<std::size_t>(v) * k.width;
    for (int u = 0; u < k.width; u += stride) {
      const float z = row[u];
      const Vec3 ray_cam((u - k.cx) / k.fx, ray_y, 1.0);
      if (z >= min_depth && z <= max_depth) {
        cloud.points_world.push_back(R_world_cam * (ray_cam * z) + cloud.p_world_sensor);
      } else if (clear && (z == 0.0f || std::isnan(z) || z > max_depth)) {
        cloud.clear_endpoints_world.push_back(
            R_world_cam * (ray_cam * (clear_range_m / ray_cam.norm())) + cloud.p_world_sensor);
      }
    }
  }
  return cloud;
}

}  // namespace tunnelfly::mapping
