#pragma once
// Lifts a z-depth image into world points. Pixel (u, v) is the image coordinate of the pixel
// centre (OpenCV convention: the first pixel's centre is (0, 0)), so the camera-frame ray is
// ((u - cx) / fx, (v - cy) / fy, 1) and the point is that ray times the depth.
#include <cstddef>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"
#include "vehicle/mapping/mapping_config.h"

namespace tunnelfly::mapping {

struct WorldCloud {
  Vec3 p_world_sensor = Vec3::Zero();  // ray origin for free-space carving
  std::vector<Vec3> points_world;
};

// Skips NaN, 0, negative and out-of-[min, max]-range pixels; samples every pixel_stride-th
// pixel in u and v. A frame whose depth buffer does not match width*height throws
// std::invalid_argument naming the sizes.
WorldCloud depth_to_world_cloud(const DepthFrame& frame, const Vec3& p_world_body,
                                const Quat& q_world_body, const DepthToCloudConfig& config);

}  // namespace tunnelfly::mapping
