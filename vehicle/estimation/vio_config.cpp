#include "vehicle/estimation/vio_config.h"

#include <string>

namespace tunnelfly::estimation {
namespace {

void declare_window(ParamSet& p, const std::string& k, VioConfig& c) {
  p.add_int(&c.window_size, {k + "window_size", 3, 30, "1",
                             "Frames in the sliding window (VINS-Mono 10); the oldest is "
                             "marginalised into a prior when a keyframe arrives."});
  p.add(&c.keyframe_parallax_px,
        {k + "keyframe_parallax", 0.5, 100.0, "px",
         "Mean motion of the shared features that makes a frame a keyframe; with less, and most "
         "features shared, the frame is dropped from the window instead of the oldest keyframe "
         "(VINS-Mono: 10 px at 460 px focal, the same angle as 5 px at the 320x240 camera's "
         "228 px)."});
  p.add(&c.keyframe_max_interval_s,
        {k + "keyframe_max_interval", 0.05, 5.0, "s",
         "A frame this long after the keyframe before it is a keyframe whatever its parallax: "
         "the window spans at most window_size times this while hovering."});
  p.add_int(&c.max_iterations, {k + "max_iterations", 1, 50, "1",
                                "Levenberg-Marquardt iterations per frame (VINS-Mono 8); the "
                                "window starts from the last solution, so few are needed."});
  p.add(&c.function_tolerance,
        {k + "function_tolerance", 1e-10, 1e-2, "1",
         "A solve stops once an iteration lowers the cost by less than this fraction of it. "
         "Measured on curved_2: the first two iterations make 99.8 % of a solve's decrease, "
         "later ones 3e-5 each (Ceres' default 1e-6 never stops them early). 1e-4 of a typical "
         "cost of 150 is a chi-square change of 0.015, a step of about a tenth of a sigma."});
}

void declare_vision(ParamSet& p, const std::string& k, VioConfig& c) {
  p.add(&c.pixel_sigma_px, {k + "pixel_sigma", 0.1, 10.0, "px",
                            "1-sigma feature position noise (VINS-Mono: 1.5 px at 460 px focal)."});
  p.add(&c.depth_sigma_1m_m,
        {k + "depth_sigma_1m", 1e-4, 0.2, "m",
         "1-sigma feature depth noise at 1 m, growing linearly with depth: the L515's range "
         "noise (2.5 mm) plus sampling the depth image at a feature on a slanted wall."});
  p.add(&c.huber_sigmas, {k + "huber_sigmas", 0.5, 10.0, "1",
                          "Huber loss knee of the visual residuals, in sigmas."});
  p.add(&c.outlier_sigmas, {k + "outlier_sigmas", 2.0, 50.0, "1",
                            "After a solve, an observation whose residual exceeds this many sigmas "
                            "is dropped (a mistracked feature)."});
  p.add(&c.min_depth_m, {k + "min_depth", 0.1, 2.0, "m",
                         "Nearest depth a landmark is initialised from (the L515's 0.25 m)."});
  p.add(&c.max_depth_m, {k + "max_depth", 0.5, 20.0, "m",
                         "Farthest depth a landmark is initialised from: range noise grows and "
                         "the far tunnel is dark."});
  p.add(&c.triangulation_min_angle_rad,
        {k + "triangulation_min_angle", 0.005, 0.5, "rad",
         "A feature without a registered depth (invalid pixel, depth edge, a noisy depth camera) "
         "becomes a landmark once the rays of its oldest and newest observation in the window "
         "meet at this angle: 0.035 rad (2 deg) puts the depth error near 1.5 px / (228 px x "
         "0.035) = 19 % at the 320x240 camera, which the window's later frames refine."});
}

void declare_imu(ParamSet& p, const std::string& k, VioConfig& c) {
  p.add(&c.imu.accel_noise_density,
        {k + "accel_noise_density", 1e-5, 1.0, "m/s^2/sqrt(Hz)",
         "Accelerometer white noise assumed by the preintegration: the BMI088 datasheet's "
         "1.7e-3 inflated x10 for rotor vibration, as VIO configurations do."});
  p.add(&c.imu.gyro_noise_density,
        {k + "gyro_noise_density", 1e-6, 0.1, "rad/s/sqrt(Hz)",
         "Gyro white noise assumed (BMI088 2.44e-4, inflated x10 for vibration)."});
  p.add(&c.imu.accel_bias_random_walk, {k + "accel_bias_random_walk", 1e-7, 0.1, "m/s^3/sqrt(Hz)",
                                        "Accelerometer bias random walk."});
  p.add(&c.imu.gyro_bias_random_walk,
        {k + "gyro_bias_random_walk", 1e-8, 0.01, "rad/s^2/sqrt(Hz)", "Gyro bias random walk."});
}

void declare_init(ParamSet& p, const std::string& k, VioConfig& c) {
  p.add(&c.init.window_s, {k + "init_window", 0.1, 5.0, "s",
                           "IMU samples averaged by the static initialisation (gravity, biases) "
                           "while the vehicle holds still before the mission."});
  p.add(&c.init.max_gyro_std_radps, {k + "init_max_gyro_std", 1e-3, 1.0, "rad/s",
                                     "Still enough to initialise: gyro std per axis below this."});
  p.add(&c.init.max_accel_std_mps2,
        {k + "init_max_accel_std", 0.01, 5.0, "m/s^2",
         "Still enough: accelerometer std per axis below this (hover vibration passes)."});
}

void declare_health(ParamSet& p, const std::string& k, VioConfig& c) {
  p.add_int(&c.min_features, {k + "min_features", 3, 500, "1",
                              "Fewer landmark observations in a frame: the estimate is degraded "
                              "(it runs on the IMU alone)."});
  p.add(&c.lost_after_s, {k + "lost_after", 0.05, 10.0, "s",
                          "Degraded for longer than this: lost. IMU-only position error grows as "
                          "t^2 (about 1 cm after 0.5 s at a 0.05 m/s^2 bias error)."});
  p.add(&c.frame_timeout_s,
        {k + "frame_timeout", 0.05, 5.0, "s", "No camera frame for longer than this: degraded."});
  p.add(&c.imu_timeout_s, {k + "imu_timeout", 0.005, 1.0, "s",
                           "No IMU sample for longer than this: lost (more than two sample "
                           "gaps at 400 Hz)."});
  p.add(&c.consistency_chi2,
        {k + "consistency_chi2", 1.0, 1e6, "1",
         "After a solve, the sum over the window's IMU factors of their whitened squared "
         "residuals above this: the camera contradicts the IMU (features on a textureless wall "
         "that move with the camera; see consistency_shift): the estimate dead-reckons on the "
         "IMU and is lost. Normal flights: p50 1.1, p99.9 6.4, max 8.0 over 54 catalogue "
         "flights at 0.5-1.5 m/s; a textureless wall section: 24-177 on its first solve."});
  p.add(&c.consistency_shift_m,
        {k + "consistency_shift", 0.0, 1.0, "m",
         "A solve above consistency_chi2 stops the camera being believed only if it also moved "
         "a frame the window had already placed by more than this. The textureless wall's first "
         "such solve moved them 12.8-74.8 mm (15 flights at 0.5-2 m/s); a correct estimate on "
         "an unseen generated world (gen-seed 27182, world 58) had one solve at chi2 30 that "
         "moved them 1.2 mm. Normal flights: 1.5 mm p50, 27 mm at most (at low chi2)."});
  p.add(&c.consistency_reproj_px,
        {k + "consistency_reproj_px", 0.5, 100.0, "px",
         "After a solve, the RMS reprojection error of the newest frame's landmark observations "
         "above this, with a placed frame moved more than consistency_shift, is a contradiction "
         "too: the few false features a 9 px KLT window keeps on a textureless wall pull the "
         "window 2-11 cm with 4-9 px of error while the IMU chi2 stays under consistency_chi2. "
         "Normal flights: at most 1.1 px with such a shift over the catalogue at 1 m/s and "
         "straight at 0.5-2 m/s (24 flights); 3.3 px at 2.5 m/s in the blur."});
  p.add(&c.distrust_rewind_s,
        {k + "distrust_rewind", 0.0, 1.0, "s",
         "When the camera stops being believed, the estimate dead-reckons from the believed state "
         "this long before (the solves just before may already follow the false features)."});
  p.add(&c.rejoin_after_s,
        {k + "rejoin_after", 0.1, 30.0, "s",
         "After the camera was not believed, a window restarted at the IMU's dead-reckoned "
         "state must stay consistent, with enough landmark observations, this long before the "
         "estimate follows it again."});
}

}  // namespace

void declare_params(ParamSet& p, VioConfig& c) {
  const std::string k = "estimation.vio.";
  declare_window(p, k, c);
  declare_vision(p, k, c);
  declare_imu(p, k, c);
  declare_init(p, k, c);
  declare_health(p, k, c);
}

}  // namespace tunnelfly::estimation
