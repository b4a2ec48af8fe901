#include "vehicle/sim/sensors/camera_config.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

void declare_image(ParamSet& p, const std::string& prefix, PinholeConfig& c, const char* why) {
  p.add_int(&c.width, {prefix + "width", 16, 2048, "px", std::string("image width; ") + why, true});
  p.add_int(&c.height,
            {prefix + "height", 12, 1536, "px", std::string("image height; ") + why, true});
  p.add(&c.hfov_rad, {prefix + "hfov", 10 * kDeg, 150 * kDeg, "rad",
                      "horizontal field of view; L515 depth and RGB are both ~70 deg wide"});
  p.add(&c.vfov_rad, {prefix + "vfov", 10 * kDeg, 120 * kDeg, "rad",
                      "vertical field of view; L515 depth is ~55 deg tall (4:3 at 70 deg)"});
}

void declare_mount(ParamSet& p, const std::string& prefix, CameraMountConfig& c) {
  p.add(&c.x_m, {prefix + "mount_x", -0.5, 0.5, "m",
                 "camera origin along body x (forward); front of a 5-inch frame ~0.10 m"});
  p.add(&c.y_m, {prefix + "mount_y", -0.5, 0.5, "m", "camera origin along body y (left)"});
  p.add(&c.z_m, {prefix + "mount_z", -0.5, 0.5, "m", "camera origin along body z (up)"});
  p.add(&c.pitch_down_rad, {prefix + "mount_pitch_down", -0.8, 0.8, "rad",
                            "optical axis tilt below body x; 0 looks straight ahead"});
}

void declare_depth(ParamSet& p, DepthCameraConfig& c) {
  const std::string k = "camera.depth.";
  declare_image(p, k, c.image, "L515 offers up to 1024x768; 320x240 keeps ray casting ~4 ms");
  declare_mount(p, k, c.mount);
  p.add(&c.min_range_m, {k + "min_range", 0.0, 2.0, "m",
                         "closer returns are invalid (0); L515 minimum range is 0.25 m"});
  p.add(&c.max_range_m, {k + "max_range", 0.5, 40.0, "m",
                         "farther returns are invalid (0); L515 reaches ~9 m at 95% reflectivity"});
  p.add(&c.noise_sigma_1m_m,
        {k + "noise_sigma_1m", 0.0, 0.05, "m",
         "1-sigma range noise at 1 m; L515 datasheet precision 2.5 mm at 1 m"});
  p.add(
      &c.noise_range_exponent,
      {k + "noise_range_exponent", 0.0, 2.0, "1",
       "sigma grows as (range/1 m)^exponent; 0.8 gives ~14 mm at 9 m, the datasheet's far figure"});
}

void declare_grey_lighting(ParamSet& p, const std::string& k, GreyCameraConfig& c) {
  p.add(&c.led_intensity_cd,
        {k + "led_intensity", 0.0, 10000.0, "cd",
         "onboard LED on-axis intensity; ~100 cd is a 1-2 W white LED with a "
         "wide lens (the paper's drone carries LEDs for VIO in the dark tunnel)"});
  p.add(&c.led_beam_exponent,
        {k + "led_beam_exponent", 0.0, 20.0, "1",
         "LED intensity falls as cos(off-axis angle)^n; 1 = Lambertian emitter"});
  p.add(&c.ambient_lux,
        {k + "ambient", 0.0, 100000.0, "lx",
         "ambient illuminance on an upward surface outside; ~500 lx is a lit hall"});
  p.add(&c.ambient_penetration_m,
        {k + "ambient_penetration", 0.0, 5.0, "m",
         "ambient fades to zero over this depth into the tunnel from an open end (abrupt "
         "entrance lighting change; the paper: tunnels lack external illumination)"});
  p.add(&c.ground_albedo, {k + "ground_albedo", 0.0, 1.0, "1",
                           "mean ground albedo (concrete ~0.35), modulated by a seeded texture"});
  p.add(&c.face_albedo, {k + "face_albedo", 0.0, 1.0, "1",
                         "mean albedo of the entrance face around the markers (painted board)"});
  p.add(&c.marker_black_albedo, {k + "marker_black_albedo", 0.0, 1.0, "1",
                                 "printed black of the ArUco markers (matte toner ~0.04)"});
  p.add(&c.marker_white_albedo, {k + "marker_white_albedo", 0.0, 1.0, "1",
                                 "white paper of the markers and their quiet zone (~0.9)"});
  p.add(&c.marker_quiet_zone, {k + "marker_quiet_zone", 0.0, 1.0, "1",
                               "white margin around each marker as a fraction of its side; ArUco "
                               "needs >= 1 bit (1/6 of a 4x4 marker's side)"});
  p.add(&c.wall_texel_m, {k + "wall_texel", 0.0, 0.05, "m",
                          "texel of the cached wall albedo (World::wall_albedo sampled once per "
                          "texel: ~140 ms a frame saved); 0 evaluates it per ray (exact, slow)"});
}

void declare_grey_sensor(ParamSet& p, const std::string& k, GreyCameraConfig& c) {
  p.add_int(&c.auto_exposure, {k + "auto_exposure", 0, 1, "1",
                               "1: exposure follows the previous frame's mean; 0: fixed", true});
  p.add(&c.exposure_initial_s, {k + "exposure_initial", 1e-5, 0.1, "s",
                                "first frame's exposure (the fixed exposure if AE is off)"});
  p.add(&c.exposure_min_s, {k + "exposure_min", 1e-5, 0.1, "s",
                            "shortest auto exposure (rolling-shutter sensors reach ~0.1 ms)"});
  p.add(&c.exposure_max_s, {k + "exposure_max", 1e-5, 0.1, "s",
                            "longest auto exposure; below the 33 ms frame period at 30 Hz"});
  p.add(&c.ae_target_dn,
        {k + "ae_target", 10, 245, "DN", "auto exposure aims the image mean at this 8-bit level"});
  p.add(&c.ae_gain, {k + "ae_gain", 0.0, 1.0, "1",
                     "fraction of the log-brightness error the AE corrects each frame"});
  p.add(&c.sensitivity_e_per_lux_s,
        {k + "sensitivity", 1.0, 1e6, "e-/(lx*s)",
         "electrons per pixel per lux-second on an albedo-1 Lambertian surface (lens included); "
         "1200 puts 500 lx on albedo 0.5 at 8 ms near mid-scale"});
  p.add(&c.full_well_e,
        {k + "full_well", 100, 1e6, "e-", "electrons at 255 DN; ~6000 e- for a 1.4 um pixel"});
  p.add(&c.read_noise_e,
        {k + "read_noise", 0.0, 100.0, "e-", "1-sigma read noise; small CMOS sensors ~2-5 e-"});
  p.add_int(&c.blur_subframes, {k + "blur_subframes", 1, 32, "1",
                                "ray passes averaged across the exposure for motion blur; cost "
                                "scales linearly, 1 disables blur",
                                true});
}

}  // namespace

void declare_params(ParamSet& params, RgbdCameraConfig& config) {
  declare_depth(params, config.depth);
  const std::string k = "camera.grey.";
  declare_image(params, k, config.grey.image,
                "320x240 is what the VIO tracks on (a blurred frame renders in ~12 ms; "
                "640x480 takes ~50 ms, which would hold the mission below real time) and "
                "gives the entrance markers from the start pose; a 10 cm marker seen from "
                "2.8 m and 0.2 m high is not decoded (8 px), which 640x480 decodes");
  declare_mount(params, k, config.grey.mount);
  declare_grey_lighting(params, k, config.grey);
  declare_grey_sensor(params, k, config.grey);
  params.add(&config.rate_hz,
             {"camera.rate", 1.0, 120.0, "Hz",
              "capture rate of the RGB-D camera: each capture is a depth and a grey frame of the "
              "same instant; the L515 streams depth and colour at 30 Hz"});
  params.add_int(&config.threads,
                 {"camera.threads", 1, 16, "1",
                  "threads splitting image rows; output is identical for any count", true});
}

void validate(const RgbdCameraConfig& c) {
  if (c.depth.min_range_m >= c.depth.max_range_m) {
    throw std::invalid_argument("camera.depth.min_range (" + std::to_string(c.depth.min_range_m) +
                                ") must be below camera.depth.max_range (" +
                                std::to_string(c.depth.max_range_m) + ")");
  }
  if (c.grey.exposure_min_s > c.grey.exposure_max_s) {
    throw std::invalid_argument("camera.grey.exposure_min (" +
                                std::to_string(c.grey.exposure_min_s) +
                                ") must not exceed camera.grey.exposure_max (" +
                                std::to_string(c.grey.exposure_max_s) + ")");
  }
  for (const PinholeConfig* im : {&c.depth.image, &c.grey.image}) {
    if (im->width < 2 || im->height < 2 || im->hfov_rad <= 0 || im->hfov_rad >= M_PI ||
        im->vfov_rad <= 0 || im->vfov_rad >= M_PI) {
      throw std::invalid_argument(
          "camera image: width/height must be >= 2 and fov in (0, pi), got " +
          std::to_string(im->width) + "x" + std::to_string(im->height));
    }
  }
  if (c.threads < 1) {
    throw std::invalid_argument("camera.threads (" + std::to_string(c.threads) + ") must be >= 1");
  }
  if (c.grey.blur_subframes < 1) {
    throw std::invalid_argument("camera.grey.blur_subframes (" +
                                std::to_string(c.grey.blur_subframes) + ") must be >= 1");
  }
}

// Pixel centres sit at integer coordinates (OpenCV convention), so the principal point of a
// centred sensor is ((W-1)/2, (H-1)/2) and the FOV spans the outer pixel edges.
CameraIntrinsics make_intrinsics(const PinholeConfig& image) {
  CameraIntrinsics k;
  k.width = image.width;
  k.height = image.height;
  k.fx = 0.5 * image.width / std::tan(0.5 * image.hfov_rad);
  k.fy = 0.5 * image.height / std::tan(0.5 * image.vfov_rad);
  k.cx = 0.5 * (image.width - 1);
  k.cy = 0.5 * (image.height - 1);
  return k;
}

// Optical z = body x, optical x = body -y, optical y = body -z, then pitched down about body y.
CameraExtrinsics make_extrinsics(const CameraMountConfig& mount) {
  Mat3 R_body_opticalLevel;
  R_body_opticalLevel.col(0) = Vec3(0, -1, 0);
  R_body_opticalLevel.col(1) = Vec3(0, 0, -1);
  R_body_opticalLevel.col(2) = Vec3(1, 0, 0);
  // Positive rotation about body y turns +x towards -z (down).
  const Mat3 R_pitch = Eigen::AngleAxisd(mount.pitch_down_rad, Vec3::UnitY()).toRotationMatrix();
  CameraExtrinsics e;
  e.p_body_cam = Vec3(mount.x_m, mount.y_m, mount.z_m);
  e.R_body_cam = R_pitch * R_body_opticalLevel;
  return e;
}

}  // namespace tunnelfly::sim
