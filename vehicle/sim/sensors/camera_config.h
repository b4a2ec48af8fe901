#pragma once
// Configuration of the simulated RealSense-L515-like RGB-D camera: a LiDAR depth camera and a grey
// image camera with onboard LED illumination. Every field is declared once in declare_params().
#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/sensor.h"

namespace tunnelfly::sim {

// Pinhole image geometry.
struct PinholeConfig {
  int width = 320;
  int height = 240;
  double hfov_rad = 1.2217;  // 70 deg
  double vfov_rad = 0.9599;  // 55 deg
};

// Rigid mount on the body (body x forward, y left, z up). The optical frame (z forward, x right,
// y down) looks along body x, tilted down by pitch_down_rad.
struct CameraMountConfig {
  double x_m = 0.10;
  double y_m = 0.0;
  double z_m = 0.0;
  double pitch_down_rad = 0.0;
};

struct DepthCameraConfig {
  PinholeConfig image;
  CameraMountConfig mount;
  double min_range_m = 0.25;
  double max_range_m = 9.0;
  double noise_sigma_1m_m = 0.0025;   // 1-sigma range noise at 1 m
  double noise_range_exponent = 0.8;  // sigma(r) = sigma_1m * (r / 1 m)^exponent
};

struct GreyCameraConfig {
  PinholeConfig image{320, 240, 1.2217, 0.9599};  // the VIO's camera: camera_config.cpp says why
  CameraMountConfig mount;
  // Lighting.
  double led_intensity_cd = 100.0;     // onboard LED luminous intensity on its axis
  double led_beam_exponent = 1.0;      // intensity falls as cos(off-axis angle)^exponent
  double ambient_lux = 500.0;          // sky/hall illuminance on an upward surface outside
  double ambient_penetration_m = 0.5;  // ambient reaches this far into the tunnel from an open end
  // Surfaces other than tunnel walls (walls use World::wall_albedo).
  double ground_albedo = 0.35;
  double face_albedo = 0.55;
  double marker_black_albedo = 0.04;
  double marker_white_albedo = 0.90;
  double marker_quiet_zone = 0.25;  // white margin around each marker, fraction of its side
  double wall_texel_m = 0.006;      // wall albedo cache resolution; 0 = World::wall_albedo per ray
  // Exposure and sensor.
  int auto_exposure = 1;
  double exposure_initial_s = 0.008;
  double exposure_min_s = 0.0001;
  double exposure_max_s = 0.020;
  double ae_target_dn = 110.0;
  double ae_gain = 0.6;  // fraction of the log-brightness error corrected per frame
  double sensitivity_e_per_lux_s = 1200.0;
  double full_well_e = 6000.0;
  double read_noise_e = 4.0;
  int blur_subframes = 3;  // ray passes averaged over the exposure (1 = no motion blur)
};

struct RgbdCameraConfig {
  DepthCameraConfig depth;
  GreyCameraConfig grey;
  double rate_hz = 30.0;  // one device: the depth and the grey frame of a capture come together
  int threads = 2;        // rows split over this many threads; results do not depend on it
};

// Declares every field under "camera." with default, range, unit and reasoning.
void declare_params(ParamSet& params, RgbdCameraConfig& config);
// Checks relations a single range cannot (min < max); throws std::invalid_argument naming keys.
void validate(const RgbdCameraConfig& config);

CameraIntrinsics make_intrinsics(const PinholeConfig& image);
CameraExtrinsics make_extrinsics(const CameraMountConfig& mount);

}  // namespace tunnelfly::sim
