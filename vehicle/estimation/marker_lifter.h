#pragma once
// Lifts a detected marker quad to 3-D in the grey camera frame. The depth and grey cameras may sit
// at different mounts and resolutions, so the depth image is first registered into the grey camera
// (depth pixel -> depth camera -> body -> grey camera -> grey pixel). The registered points inside
// the quad get a robust local plane; each corner's and the centre's pixel ray is intersected with
// it, which bridges holes in the depth and is exact on a flat face.
#include <array>
#include <string>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"
#include "vehicle/estimation/entrance_config.h"
#include "vehicle/estimation/marker_detector.h"

namespace tunnelfly::estimation {

// Valid depth points expressed in the grey camera frame, with their grey image projections.
struct RegisteredDepth {
  std::vector<Vec3> p_grey;    // [m], grey camera optical frame
  std::vector<Pixel> uv_grey;  // [px], projection into the grey image (may lie outside it)
};

// Empty depth -> no points. Throws std::invalid_argument if depth_m is neither empty nor
// width*height, or an intrinsics focal length is not positive.
RegisteredDepth register_depth(const DepthFrame& depth, const CameraIntrinsics& grey_k,
                               const CameraExtrinsics& grey_extrinsics,
                               const MarkerLiftConfig& config);

struct MarkerLift {
  bool ok = false;
  std::string reason;                  // why not lifted ("12 depth points < 20", ...); empty if ok
  std::array<Vec3, 4> p_grey_corners;  // [m], grey camera frame, ArUco corner order
  Vec3 p_grey_center = Vec3::Zero();   // [m], the ray through the image of the marker's centre
  int depth_points = 0;                // registered points inside the (grown) quad
  double plane_rms_m = 0.0;            // local plane residual after outlier rejection
};

MarkerLift lift_marker(const std::array<Pixel, 4>& corners_px, const RegisteredDepth& depth,
                       const CameraIntrinsics& grey_k, const MarkerLiftConfig& config);

// Image of the centre of a planar square: the intersection of the quad's diagonals (projective,
// unlike the mean of the corners). Falls back to the corner mean for a degenerate quad.
Pixel quad_center(const std::array<Pixel, 4>& corners_px);

}  // namespace tunnelfly::estimation
