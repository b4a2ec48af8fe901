#include "vehicle/sim/sensors/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

// Rays per rtcIntersect1M stream: big enough to amortise the call, small enough to stay in cache.
constexpr int kStreamRays = 1024;

void throw_on_embree_error(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree error ") + std::to_string(int(err)) + " in " +
                             what);
  }
}

void init_ray(const Vec3& origin, const Vec3& dir, double t_max, RTCRayHit* rh) {
  rh->ray.org_x = float(origin.x());
  rh->ray.org_y = float(origin.y());
  rh->ray.org_z = float(origin.z());
  rh->ray.dir_x = float(dir.x());
  rh->ray.dir_y = float(dir.y());
  rh->ray.dir_z = float(dir.z());
  rh->ray.tnear = 0.0f;
  rh->ray.tfar = float(t_max);
  rh->ray.time = 0.0f;
  rh->ray.mask = 0xFFFFFFFFu;
  rh->ray.id = 0;
  rh->ray.flags = 0;
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Embree's device configuration. TUNNELFLY_EMBREE_ISA caps the instruction set Embree's kernels
// use (its own "isa=" option): the ray hits then differ in their last bits, which is how the
// robustness matrix checks that no flight's outcome hinges on float rounding
// (docs/robustness.md, "Float-level"). Unset: Embree picks the best the CPU has.
std::string device_config() {
  std::string config = "threads=1";
  const char* isa = std::getenv("TUNNELFLY_EMBREE_ISA");
  if (isa == nullptr || *isa == '\0') return config;
  static const char* const kAllowed[] = {"sse2", "sse4.2", "avx", "avx2", "avx512"};
  for (const char* allowed : kAllowed) {
    if (std::string(isa) == allowed) return config + ",isa=" + isa;
  }
  throw std::invalid_argument(std::string("TUNNELFLY_EMBREE_ISA='") + isa +
                              "' is not one of sse2, sse4.2, avx, avx2, avx512");
}

RayHit to_depth_hit(const RTCRayHit& rh) {
  RayHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = rh.ray.tfar;
  h.triangle = int(rh.hit.primID);
  return h;
}

RayHit to_hit(const RTCRayHit& rh) {
  RayHit h = to_depth_hit(rh);
  if (!h.hit()) return h;
  h.u = rh.hit.u;
  h.v = rh.hit.v;
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const Eigen::Vector3f d(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  const float norm = n.norm();
  if (norm > 0.0f) n /= norm;
  if (n.dot(d) > 0.0f) n = -n;
  h.normal = n;
  return h;
}

}  // namespace

struct RayScene::Impl {
  std::vector<Triangle> triangles;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void build() {
    device = rtcNewDevice(device_config().c_str());
    if (!device) throw std::runtime_error("Embree: rtcNewDevice failed");
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    const size_t n = triangles.size();
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    throw_on_embree_error(device, "buffer allocation");
    for (size_t i = 0; i < n; ++i) {
      const Vec3* corners[3] = {&triangles[i].a, &triangles[i].b, &triangles[i].c};
      for (int k = 0; k < 3; ++k) {
        for (int d = 0; d < 3; ++d) v[9 * i + 3 * k + d] = float((*corners[k])[d]);
        idx[3 * i + k] = unsigned(3 * i + k);
      }
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    throw_on_embree_error(device, "scene build");
  }
};

RayScene::RayScene(std::vector<Triangle> triangles) : impl_(std::make_unique<Impl>()) {
  if (triangles.empty()) throw std::invalid_argument("RayScene: triangles is empty (need >= 1)");
  impl_->triangles = std::move(triangles);
  impl_->build();
}

RayScene::~RayScene() = default;

const std::vector<Triangle>& RayScene::triangles() const { return impl_->triangles; }

RayHit RayScene::cast(const Vec3& origin_world, const Vec3& direction_world, double t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  init_ray(origin_world, direction_world, t_max, &rh);
  rtcIntersect1(impl_->scene, &context, &rh);
  return to_hit(rh);
}

void RayScene::cast_pinhole_rows(const Vec3& p_world_cam, const Mat3& R_world_cam,
                                 const CameraIntrinsics& k, int row_begin, int row_end,
                                 double t_max, RayHit* hits, Fill fill) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  // One stream buffer per thread, reused across calls (sub-frames cast ~60 row chunks each).
  thread_local std::vector<RTCRayHit> stream(kStreamRays);
  const long total = long(row_end - row_begin) * k.width;
  for (long first = 0; first < total; first += kStreamRays) {
    const int count = int(std::min<long>(kStreamRays, total - first));
    for (int i = 0; i < count; ++i) {
      const long pixel = first + i;
      const int row = row_begin + int(pixel / k.width);
      const int col = int(pixel % k.width);
      const Vec3 d_cam((col - k.cx) / k.fx, (row - k.cy) / k.fy, 1.0);
      init_ray(p_world_cam, R_world_cam * d_cam, t_max, &stream[i]);
    }
    rtcIntersect1M(impl_->scene, &context, stream.data(), unsigned(count), sizeof(RTCRayHit));
    if (fill == Fill::kDepthOnly) {
      for (int i = 0; i < count; ++i) hits[first + i] = to_depth_hit(stream[i]);
    } else {
      for (int i = 0; i < count; ++i) hits[first + i] = to_hit(stream[i]);
    }
  }
}

}  // namespace tunnelfly::sim
