#pragma once
// Sensor frames at the seam between drivers (sim today, a RealSense L515 driver tomorrow) and the
// onboard modules. Images are plain row-major buffers so public headers stay free of OpenCV. What
// a real driver delivers and nothing more: no ground truth travels inside a frame (the simulator
// gives it beside, sim::camera_pose).
#include <cstdint>
#include <vector>

#include "common/math/types.h"

namespace tunnelfly {

// Pinhole intrinsics [px]; camera frame: x right, y down, z forward (optical convention).
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

// Rigid mounting of a camera on the body: p_body_cam [m], R_body_cam (camera axes in body).
struct CameraExtrinsics {
  Vec3 p_body_cam = Vec3::Zero();
  Mat3 R_body_cam = Mat3::Identity();
};

struct DepthFrame {
  double t_s = 0.0;               // sample (mid-exposure) time [s]
  CameraIntrinsics intrinsics;
  CameraExtrinsics extrinsics;
  std::vector<float> depth_m;     // width*height, z-depth [m]; 0 or NaN = invalid
};

struct GreyFrame {
  double t_s = 0.0;
  CameraIntrinsics intrinsics;
  CameraExtrinsics extrinsics;
  std::vector<uint8_t> pixels;    // width*height, 8-bit grey
  double exposure_s = 0.0;
};

}  // namespace tunnelfly
