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
  std::vector<Vec3> points_world;      // returns within [min_depth, max_depth]
  // For pixels with no return (0, NaN, +inf or beyond max_depth): the point at range
  // no_return_clear_m along the pixel's ray; only free space is carved towards it.
  std::vector<Vec3> clear_endpoints_world;
};

// Samples every pixel_stride-th pixel in u and v. Returns within [min, max] depth become points;
// negative and too-close (< min_depth) pixels are skipped (too close is not free space). A frame
// whose depth buffer does not match width*height throws std::invalid_argument naming the sizes.
WorldCloud depth_to_world_cloud(const DepthFrame& frame, const Vec3& p_world_body,
                                const Quat& q_world_body, const DepthToCloudConfig& config);

}  // namespace tunnelfly::mapping
