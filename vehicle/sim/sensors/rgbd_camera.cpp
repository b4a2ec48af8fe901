#include "vehicle/sim/sensors/rgbd_camera.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vehicle/sim/sensors/pixel_noise.h"
#include "vehicle/sim/sensors/row_parallel.h"
#include "vehicle/sim/sensors/scene_appearance.h"

namespace tunnelfly::sim {

CameraPose camera_pose(const RigidBodyState& body, const CameraExtrinsics& e) {
  const Mat3 R_world_body = body.q_world_body.normalized().toRotationMatrix();
  return {body.p_world_body + R_world_body * e.p_body_cam, R_world_body * e.R_body_cam};
}

namespace {

constexpr uint64_t kDepthStream = 1, kGreyStream = 2;
constexpr double kSkyRayLength = 1.0e4;  // [m] grey rays that reach this see the sky
constexpr int kShadeChunkRows = 8;       // rows cast per batch before shading (cache-sized)

// cos^n for the LED beam; the common integer exponents avoid std::pow.
double beam_power(double c, double n) {
  if (n == 1.0) return c;
  if (n == 2.0) return c * c;
  if (n == 0.0) return 1.0;
  return std::pow(c, n);
}

// Length of the camera-frame ray direction ((u-cx)/fx, (v-cy)/fy, 1).
double ray_length(const CameraIntrinsics& k, int col, int row) {
  const double x = (col - k.cx) / k.fx, y = (row - k.cy) / k.fy;
  return std::sqrt(x * x + y * y + 1.0);
}

// ray_length() of every pixel, row-major: read per depth pixel and frame instead of recomputed.
std::vector<double> ray_lengths(const CameraIntrinsics& k) {
  std::vector<double> out(size_t(k.width) * k.height);
  for (int row = 0; row < k.height; ++row) {
    for (int col = 0; col < k.width; ++col)
      out[size_t(row) * k.width + col] = ray_length(k, col, row);
  }
  return out;
}

bool same_rays(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy;
}

bool same_pose(const CameraPose& a, const CameraPose& b) {
  return a.p_world_cam == b.p_world_cam && a.R_world_cam == b.R_world_cam;
}

const RgbdCameraConfig& validated(const RgbdCameraConfig& c) {
  validate(c);
  return c;
}

}  // namespace

struct RgbdCamera::Impl {
  Impl(const World& w, const RgbdCameraConfig& c, uint64_t s)
      : config(validated(c)),
        seed(s),
        scene(w.mesh()),
        appearance(w, scene.triangles(), c.grey),
        depth_k(make_intrinsics(c.depth.image)),
        depth_e(make_extrinsics(c.depth.mount)),
        grey_k(make_intrinsics(c.grey.image)),
        grey_e(make_extrinsics(c.grey.mount)),
        exposure_s(c.grey.exposure_initial_s),
        depth_ray_length(ray_lengths(depth_k)),
        share_depth_rays(same_rays(depth_k, grey_k) && depth_e.p_body_cam == grey_e.p_body_cam &&
                         depth_e.R_body_cam == grey_e.R_body_cam && c.grey.blur_subframes % 2 == 1),
        workers(c.threads) {}

  DepthFrame render_depth(const RigidBodyState& body, double t_s);
  void depth_rows(const CameraPose& cam, const PixelNoise& noise, int row0, int row1,
                  RayHit* shared_hits, float* depth_m) const;
  const RayHit* cast_depth_rows(const CameraPose& cam, int row0, int row1,
                                RayHit* shared_hits) const;
  GreyFrame render_grey(const PoseAtTime& pose_at, double t_s);
  std::vector<float> integrate_exposure(const PoseAtTime& pose_at, double t_s,
                                        double exposure) const;
  void shade_rows(const CameraPose& cam, int row0, int row1, float weight, float* radiance) const;
  void shade_hits(const CameraPose& cam, const RayHit* hits, int row0, int row1, float weight,
                  float* radiance) const;
  double shade(const CameraPose& cam, const RayHit& h, int col, int row) const;
  void expose_rows(const std::vector<float>& radiance, const PixelNoise& noise, double exposure,
                   int row0, int row1, uint8_t* pixels, double* row_sums) const;
  double led_lux(const RayHit& h, const Vec3& d_world, double ray_len) const;
  void update_exposure(double mean_dn);

  RgbdCameraConfig config;
  uint64_t seed;
  RayScene scene;
  SceneAppearance appearance;
  CameraIntrinsics depth_k;
  CameraExtrinsics depth_e;
  CameraIntrinsics grey_k;
  CameraExtrinsics grey_e;
  double exposure_s;
  std::vector<double> depth_ray_length;  // |direction| per depth pixel, row-major
  // With the default cameras (same intrinsics and mount) and an odd number of blur sub-frames, the
  // middle sub-frame of a grey frame (at t_s exactly) casts the very rays the depth frame of the
  // same instant cast: the depth pass keeps its hits, surfaces included, and the grey frame
  // shades them instead of casting a third time. Used once, then dropped.
  bool share_depth_rays;
  struct DepthPass {
    bool valid = false;
    CameraPose cam;
    std::vector<RayHit> hits;  // row-major, the whole frame
  };
  DepthPass depth_pass;
  uint64_t depth_frames = 0, grey_frames = 0;
  mutable RowWorkers workers;  // splits every row pass; output independent of the count
};

DepthFrame RgbdCamera::Impl::render_depth(const RigidBodyState& body, double t_s) {
  const CameraPose cam = camera_pose(body, depth_e);
  const PixelNoise noise(seed, kDepthStream, depth_frames++);
  DepthFrame frame;
  frame.t_s = t_s;
  frame.intrinsics = depth_k;
  frame.extrinsics = depth_e;
  frame.depth_m.assign(size_t(depth_k.width) * depth_k.height, 0.0f);
  depth_pass.valid = false;
  if (share_depth_rays) depth_pass.hits.resize(size_t(depth_k.width) * depth_k.height);
  RayHit* shared_hits = share_depth_rays ? depth_pass.hits.data() : nullptr;
  workers.run(depth_k.height, [&](int row0, int row1) {
    depth_rows(cam, noise, row0, row1, shared_hits, frame.depth_m.data());
  });
  depth_pass.valid = share_depth_rays;
  depth_pass.cam = cam;
  return frame;
}

// The LiDAR measures range along the ray; invalid (0) outside [min_range, max_range]. Noise is
// Gaussian in range with sigma(r) = sigma_1m * (r / 1 m)^exponent; the frame stores z-depth.
void RgbdCamera::Impl::depth_rows(const CameraPose& cam, const PixelNoise& noise, int row0,
                                  int row1, RayHit* shared_hits, float* depth_m) const {
  const DepthCameraConfig& c = config.depth;
  const int w = depth_k.width;
  const RayHit* hits = cast_depth_rows(cam, row0, row1, shared_hits);
  for (int row = row0; row < row1; ++row) {
    for (int col = 0; col < w; ++col) {
      const RayHit& h = hits[size_t(row - row0) * w + col];
      if (!h.hit()) continue;
      const size_t pixel = size_t(row) * w + col;
      const double len = depth_ray_length[pixel];
      const double range = h.t * len;
      if (range < c.min_range_m || range > c.max_range_m) continue;
      // std::pow is ~5 % of a mission's CPU; a 4096-sample table of sigma (1.5e-6 relative error)
      // was tried in issue 13 and flipped float-fragile flights (docs/performance.md), so not yet.
      const double sigma = c.noise_sigma_1m_m * std::pow(range, c.noise_range_exponent);
      const double measured = range + sigma * noise.normal(pixel);
      depth_m[pixel] = float(std::max(measured, 0.0) / len);
    }
  }
}

// The hits of rows [row0, row1), row-major from row0: into the shared depth pass (whole frame,
// with surfaces,
// out to the grey camera's sky distance; the range check drops what the sensor cannot see) or
// into per-thread scratch kept across frames (a fresh 2.5 MB vector per frame cost its zeroing and
// page faults, ~6 % of the render). t is z-depth and range = t |d| >= t, so t_max = max_range
// keeps every ray that can be valid.
const RayHit* RgbdCamera::Impl::cast_depth_rows(const CameraPose& cam, int row0, int row1,
                                                RayHit* shared_hits) const {
  const int w = depth_k.width;
  if (shared_hits != nullptr) {
    RayHit* out = shared_hits + size_t(row0) * w;
    scene.cast_pinhole_rows(cam.p_world_cam, cam.R_world_cam, depth_k, row0, row1, kSkyRayLength,
                            out);
    return out;
  }
  thread_local std::vector<RayHit> hits;
  hits.resize(std::max(hits.size(), size_t(row1 - row0) * w));
  scene.cast_pinhole_rows(cam.p_world_cam, cam.R_world_cam, depth_k, row0, row1,
                          config.depth.max_range_m, hits.data(), RayScene::Fill::kDepthOnly);
  return hits.data();
}

// LED at the camera, on its optical axis: E = I cos(incidence) cos(off-axis)^n / d^2. The ray
// direction in the camera frame has z = 1, so cos(off-axis) = 1 / |d|.
double RgbdCamera::Impl::led_lux(const RayHit& h, const Vec3& d_world, double ray_len) const {
  const double distance = h.t * ray_len;
  if (distance <= 1e-6) return 0.0;
  const double cos_incidence =
      std::max(0.0, -double(h.normal.cast<double>().dot(d_world)) / ray_len);
  const double cos_off_axis = 1.0 / ray_len;
  const double beam = beam_power(cos_off_axis, config.grey.led_beam_exponent);
  return config.grey.led_intensity_cd * cos_incidence * beam / (distance * distance);
}

// Scene radiance as the illuminance an albedo-1 surface would need to look the same [lx]:
// albedo x (LED + ambient); rays that hit nothing see an overcast sky as bright as white paper.
void RgbdCamera::Impl::shade_rows(const CameraPose& cam, int row0, int row1, float weight,
                                  float* radiance) const {
  const int w = grey_k.width;
  thread_local std::vector<RayHit> hits;  // per-thread scratch kept across frames
  hits.resize(std::max(hits.size(), size_t(kShadeChunkRows) * w));
  for (int chunk0 = row0; chunk0 < row1; chunk0 += kShadeChunkRows) {
    const int chunk1 = std::min(row1, chunk0 + kShadeChunkRows);
    scene.cast_pinhole_rows(cam.p_world_cam, cam.R_world_cam, grey_k, chunk0, chunk1, kSkyRayLength,
                            hits.data());
    shade_hits(cam, hits.data(), chunk0, chunk1, weight, radiance);
  }
}

// Adds weight x the radiance of rows [row0, row1) seen along `hits` (row-major from row0).
void RgbdCamera::Impl::shade_hits(const CameraPose& cam, const RayHit* hits, int row0, int row1,
                                  float weight, float* radiance) const {
  const int w = grey_k.width;
  for (int row = row0; row < row1; ++row) {
    for (int col = 0; col < w; ++col) {
      const RayHit& h = hits[size_t(row - row0) * w + col];
      radiance[size_t(row) * w + col] += weight * float(shade(cam, h, col, row));
    }
  }
}

double RgbdCamera::Impl::shade(const CameraPose& cam, const RayHit& h, int col, int row) const {
  if (!h.hit()) return config.grey.ambient_lux;
  const Vec3 d_cam((col - grey_k.cx) / grey_k.fx, (row - grey_k.cy) / grey_k.fy, 1.0);
  const Vec3 d_world = cam.R_world_cam * d_cam;
  const Vec3 p_world = cam.p_world_cam + double(h.t) * d_world;
  const double light =
      led_lux(h, d_world, d_cam.norm()) + appearance.ambient_lux(h.triangle, h.u, h.v);
  return appearance.albedo(h.triangle, h.u, h.v, p_world) * light;
}

// Electrons = radiance x exposure x sensitivity; Gaussian shot noise (sqrt of the signal) plus
// read noise; 8-bit with full well at 255 DN.
void RgbdCamera::Impl::expose_rows(const std::vector<float>& radiance, const PixelNoise& noise,
                                   double exposure, int row0, int row1, uint8_t* pixels,
                                   double* row_sums) const {
  const GreyCameraConfig& c = config.grey;
  const int w = grey_k.width;
  const double dn_per_e = 255.0 / c.full_well_e;
  for (int row = row0; row < row1; ++row) {
    double sum = 0.0;
    for (int col = 0; col < w; ++col) {
      const size_t pixel = size_t(row) * w + col;
      const double electrons = std::min(
          double(radiance[pixel]) * exposure * c.sensitivity_e_per_lux_s, 4.0 * c.full_well_e);
      // Shot (Poisson ~ sqrt(signal)) and read noise are independent Gaussians: one of variance
      // signal + read^2.
      const double sigma = std::sqrt(electrons + c.read_noise_e * c.read_noise_e);
      const double measured = electrons + sigma * noise.approx_normal(pixel);
      const double dn = std::clamp(std::round(measured * dn_per_e), 0.0, 255.0);
      pixels[pixel] = uint8_t(dn);
      sum += dn;
    }
    row_sums[row] = sum;
  }
}

// Motion blur: the mean radiance of sub-frames at stratified times across the exposure interval
// centred on t_s, each rendered from the camera pose at its time.
std::vector<float> RgbdCamera::Impl::integrate_exposure(const PoseAtTime& pose_at, double t_s,
                                                        double exposure) const {
  const int subframes = config.grey.blur_subframes;
  std::vector<float> radiance(size_t(grey_k.width) * grey_k.height, 0.0f);
  for (int k = 0; k < subframes; ++k) {
    const double t_k = t_s + exposure * ((k + 0.5) / subframes - 0.5);
    const CameraPose cam = camera_pose(pose_at(t_k), grey_e);
    const float weight = 1.0f / float(subframes);
    if (depth_pass.valid && 2 * k + 1 == subframes && same_pose(cam, depth_pass.cam)) {
      workers.run(grey_k.height, [&](int row0, int row1) {
        shade_hits(cam, depth_pass.hits.data() + size_t(row0) * grey_k.width, row0, row1, weight,
                   radiance.data());
      });
      continue;
    }
    workers.run(grey_k.height,
                [&](int row0, int row1) { shade_rows(cam, row0, row1, weight, radiance.data()); });
  }
  return radiance;
}

GreyFrame RgbdCamera::Impl::render_grey(const PoseAtTime& pose_at, double t_s) {
  const int w = grey_k.width, h = grey_k.height;
  const double exposure = exposure_s;
  const std::vector<float> radiance = integrate_exposure(pose_at, t_s, exposure);
  depth_pass.valid = false;
  GreyFrame frame;
  frame.t_s = t_s;
  frame.intrinsics = grey_k;
  frame.extrinsics = grey_e;
  frame.exposure_s = exposure;
  frame.pixels.assign(size_t(w) * h, 0);
  std::vector<double> row_sums(size_t(h), 0.0);
  const PixelNoise noise(seed, kGreyStream, grey_frames++);
  workers.run(h, [&](int row0, int row1) {
    expose_rows(radiance, noise, exposure, row0, row1, frame.pixels.data(), row_sums.data());
  });
  // Summed in row order so the mean (and the next exposure) is independent of the thread split.
  update_exposure(std::accumulate(row_sums.begin(), row_sums.end(), 0.0) / (double(w) * h));
  return frame;
}

void RgbdCamera::Impl::update_exposure(double mean_dn) {
  const GreyCameraConfig& c = config.grey;
  if (!c.auto_exposure) return;
  const double ratio = c.ae_target_dn / std::max(mean_dn, 0.5);
  exposure_s =
      std::clamp(exposure_s * std::pow(ratio, c.ae_gain), c.exposure_min_s, c.exposure_max_s);
}

RgbdCamera::RgbdCamera(const World& world, const RgbdCameraConfig& config, uint64_t seed)
    : impl_(std::make_unique<Impl>(world, config, seed)) {}
RgbdCamera::~RgbdCamera() = default;

DepthFrame RgbdCamera::render_depth(const RigidBodyState& truth_body, double t_s) {
  return impl_->render_depth(truth_body, t_s);
}
GreyFrame RgbdCamera::render_grey(const PoseAtTime& body_pose_at, double t_s) {
  return impl_->render_grey(body_pose_at, t_s);
}
GreyFrame RgbdCamera::render_grey(const std::vector<RigidBodyState>& body_poses_over_exposure,
                                  double t_s) {
  return impl_->render_grey(interpolate_states(body_poses_over_exposure), t_s);
}
double RgbdCamera::next_exposure_s() const { return impl_->exposure_s; }
const RgbdCameraConfig& RgbdCamera::config() const { return impl_->config; }
const CameraIntrinsics& RgbdCamera::depth_intrinsics() const { return impl_->depth_k; }
const CameraExtrinsics& RgbdCamera::depth_extrinsics() const { return impl_->depth_e; }
const CameraIntrinsics& RgbdCamera::grey_intrinsics() const { return impl_->grey_k; }
const CameraExtrinsics& RgbdCamera::grey_extrinsics() const { return impl_->grey_e; }
const RayScene& RgbdCamera::scene() const { return impl_->scene; }

}  // namespace tunnelfly::sim
