// Mapping benchmark: a 0.6 m square tube, 6 m long, flown at 1 m/s with 30 Hz 320x240 depth.
// Prints per-stage p50/p99 per frame, codec sizes and times, and DynamicEDT3D on the same window.
#include <dynamicEDT3D/dynamicEDT3D.h>
#include <octomap/OcTree.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/map_codec/map_decoder.h"
#include "tests/unit/mapping/synthetic_depth.h"
#include "vehicle/mapping/mapper.h"

namespace tfm = tunnelfly::mapping;
namespace mt = tunnelfly::mapping::testing;
using tunnelfly::Quat;
using tunnelfly::Vec3;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Thread CPU time [ms]: the machine is shared, so wall time includes other processes' slices.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

struct Pose {
  Vec3 p;
  Quat q;
};

// 1 m/s down the tube axis for 5 m with a small yaw/pitch wobble, 30 frames a second.
std::vector<Pose> flight() {
  std::vector<Pose> poses;
  for (int i = 0; i < 150; ++i) {
    const double t = i / 30.0;
    poses.push_back({Vec3(0.2 + t, 0.03 * std::sin(2.0 * t), 0.02 * std::cos(1.5 * t)),
                     mt::yaw_pitch(0.05 * std::sin(1.3 * t), 0.03 * std::sin(0.9 * t))});
  }
  return poses;
}

struct Frames {
  std::vector<Pose> poses = flight();
  std::vector<tunnelfly::DepthFrame> depth;
  Frames() {
    const auto tube = mt::square_tube(0.3, -0.5, 6.0);
    for (const Pose& pose : poses) {
      depth.push_back(mt::render_depth(tube, mt::depth_intrinsics_320x240(), mt::forward_camera(),
                                       pose.p, pose.q));
    }
  }
};

std::unique_ptr<tfm::Mapper> run_pipeline(const Frames& frames, const std::string& name,
                                          const tfm::MapperConfig& config) {
  auto mapper = std::make_unique<tfm::Mapper>(config);
  std::vector<double> lift, filter, octo, edf, total, shifted_edf, cpu;
  std::size_t points = 0, changed = 0, clear = 0;
  for (std::size_t i = 0; i < frames.depth.size(); ++i) {
    const double cpu0 = cpu_ms();
    const tfm::MapperTimings t =
        mapper->insert(frames.depth[i], frames.poses[i].p, frames.poses[i].q);
    const double cpu_frame = cpu_ms() - cpu0;
    if (i == 0) {
      std::printf("  first frame (window build): total %.1f ms, edf %.1f ms, %d cells loaded\n",
                  t.total_ms, t.edf_ms, t.edf.cells_loaded);
      continue;
    }
    lift.push_back(t.lift_ms);
    filter.push_back(t.filter_ms);
    octo.push_back(t.octomap_ms);
    edf.push_back(t.edf_ms);
    total.push_back(t.total_ms);
    cpu.push_back(cpu_frame);
    clear += t.clear_rays;
    if (t.edf.shifted) shifted_edf.push_back(t.edf_ms);
    points += t.points_filtered;
    changed += t.voxels_changed;
  }
  const double n = static_cast<double>(total.size());
  std::printf(
      "%-34s p50/p99 [ms]: lift %.2f/%.2f filter %.2f/%.2f octomap %.2f/%.2f "
      "edf %.2f/%.2f total %.2f/%.2f | CPU total %.2f/%.2f | edf on shift frames p50 "
      "%.2f (%zu) | %.0f rays + %.0f clearing rays, %.0f changed voxels per frame\n",
      name.c_str(), pct(lift, 0.5), pct(lift, 0.99), pct(filter, 0.5), pct(filter, 0.99),
      pct(octo, 0.5), pct(octo, 0.99), pct(edf, 0.5), pct(edf, 0.99), pct(total, 0.5),
      pct(total, 0.99), pct(cpu, 0.5), pct(cpu, 0.99), pct(shifted_edf, 0.5), shifted_edf.size(),
      points / n, clear / n, changed / n);
  return mapper;
}

void bench_codec(tfm::Mapper& mapper, const Frames& frames) {
  // Region updates per frame over a fresh flight, then one full snapshot of the whole tube.
  tfm::Mapper fresh{tfm::MapperConfig{}};
  tunnelfly::map_codec::MapDecoder decoder;
  std::vector<double> region_bytes, region_ms, decode_ms;
  for (std::size_t i = 0; i < frames.depth.size(); ++i) {
    fresh.insert(frames.depth[i], frames.poses[i].p, frames.poses[i].q);
    const auto t0 = Clock::now();
    const auto update = fresh.next_map_update(false);
    const double enc = ms_since(t0);
    const auto t1 = Clock::now();
    if (!decoder.apply(update).applied()) std::printf("decode failed at %zu\n", i);
    if (i > 0) {
      region_ms.push_back(enc);
      decode_ms.push_back(ms_since(t1));
      region_bytes.push_back(static_cast<double>(update.zstd_bytes.size()));
    }
  }
  std::printf(
      "region update per frame: p50 %.0f B (p99 %.0f B), encode p50 %.2f ms, decode p50 "
      "%.2f ms\n",
      pct(region_bytes, 0.5), pct(region_bytes, 0.99), pct(region_ms, 0.5), pct(decode_ms, 0.5));
  for (int level : {1, 3, 9}) {
    tunnelfly::map_codec::MapEncoder encoder(level);
    const auto t0 = Clock::now();
    const auto full = encoder.encode_full(mapper.occupancy().octree());
    const double enc = ms_since(t0);
    tunnelfly::map_codec::MapDecoder d;
    const auto t1 = Clock::now();
    d.apply(full);
    const double dec = ms_since(t1);
    std::printf(
        "full snapshot of the 6 m tube, zstd %d: %zu B compressed (%zu leaves, %zu "
        "occupied voxels), encode %.2f ms, decode %.2f ms\n",
        level, full.zstd_bytes.size(), mapper.occupancy().num_leaves(),
        d.occupied_voxels().centers.size(), enc, dec);
  }
}

// DynamicEDT3D over the same window as LocalEdf (it has no shift: a re-centre is a rebuild).
void bench_dynamic_edt(tfm::Mapper& mapper) {
  const tfm::LocalEdf& edf = mapper.local_edf();
  const Eigen::Vector3i n = edf.dims();
  const Eigen::Vector3i origin =
      mapper.occupancy().index_of(edf.box_min_world() + Vec3::Constant(0.025));
  bool*** grid = new bool**[n.x()];
  for (int x = 0; x < n.x(); ++x) {
    grid[x] = new bool*[n.y()];
    for (int y = 0; y < n.y(); ++y) {
      grid[x][y] = new bool[n.z()];
      for (int z = 0; z < n.z(); ++z) {
        grid[x][y][z] = mapper.occupancy().state(origin + Eigen::Vector3i(x, y, z)) ==
                        tfm::VoxelState::kOccupied;
      }
    }
  }
  const int max_vox = 20;
  DynamicEDT3D dyn(max_vox * max_vox);
  auto t0 = Clock::now();
  dyn.initializeMap(n.x(), n.y(), n.z(), grid);
  dyn.update(true);
  const double build = ms_since(t0);
  // One frame's worth of change: a 2-voxel slab of wall appears at the window front.
  t0 = Clock::now();
  for (int x = n.x() - 3; x < n.x() - 1; ++x)
    for (int y = 0; y < n.y(); ++y) dyn.occupyCell(x, y, n.z() / 2);
  dyn.update(true);
  const double incremental = ms_since(t0);
  std::printf(
      "DynamicEDT3D %dx%dx%d window: initialise + full update %.1f ms (paid on every "
      "re-centre), incremental update for a %d-cell slab %.2f ms\n",
      n.x(), n.y(), n.z(), build, 2 * n.y(), incremental);
  // initializeMap() takes ownership of grid: ~DynamicEDT3D frees it.
}

}  // namespace

int main() {
  const auto t0 = Clock::now();
  const Frames frames;
  std::printf("rendered %zu frames of 320x240 in %.0f ms (not part of any figure)\n",
              frames.depth.size(), ms_since(t0));
  tfm::MapperConfig config;
  const std::unique_ptr<tfm::Mapper> kept =
      run_pipeline(frames, "default (stride 2, radius filter)", config);
  config.filter.outlier_filter = 0;
  run_pipeline(frames, "stride 2, no outlier filter", config);
  config.filter.outlier_filter = 2;
  run_pipeline(frames, "stride 2, statistical filter", config);
  config = {};
  config.cloud.pixel_stride = 1;
  run_pipeline(frames, "stride 1, radius filter", config);
  config = {};
  config.filter.radius_m = 0.08;
  config.filter.radius_min_neighbors = 1;
  run_pipeline(frames, "stride 2, radius 0.08 m, 1 neighbour", config);
  config = {};
  config.map.max_insert_range_m = 3.0;
  run_pipeline(frames, "default, max insert range 3 m", config);
  config = {};
  config.edf.recentre_threshold_m = 0.0;
  run_pipeline(frames, "default, re-centre every voxel", config);
  bench_codec(*kept, frames);
  bench_dynamic_edt(*kept);
  return 0;
}
