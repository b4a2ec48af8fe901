// Mapping benchmark: a 0.6 m square tube, 6 m long, flown at 1 m/s with 30 Hz 320x240 depth.
// Prints per-stage p50/p99 per frame, codec sizes and times, and DynamicEDT3D on the same window.
#include <dynamicEDT3D/dynamicEDT3D.h>
#include <octomap/OcTree.h>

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

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// Wall and CPU samples of one stage over a flight.
struct StageSamples {
  std::vector<double> wall, cpu;
  void add(const tfm::StageTime& t) {
    wall.push_back(t.wall_ms);
    cpu.push_back(t.cpu_ms);
  }
  void print(const char* name) const {
    std::printf("    %-8s CPU p50 %6.2f p99 %6.2f mean %6.2f | wall p50 %6.2f p99 %6.2f\n", name,
                pct(cpu, 0.5), pct(cpu, 0.99), mean(cpu), pct(wall, 0.5), pct(wall, 0.99));
  }
};

std::unique_ptr<tfm::Mapper> run_pipeline(const Frames& frames, const std::string& name,
                                          const tfm::MapperConfig& config) {
  auto mapper = std::make_unique<tfm::Mapper>(config);
  StageSamples lift, filter, octo, edf, total, shifted_edf;
  std::size_t points = 0, changed = 0, clear = 0, lowered = 0, raised = 0, rays = 0, steps = 0,
              free = 0;
  std::printf("%s\n", name.c_str());
  for (std::size_t i = 0; i < frames.depth.size(); ++i) {
    const tfm::MapperTimings t =
        mapper->insert(frames.depth[i], frames.poses[i].p, frames.poses[i].q);
    if (i == 0) {
      std::printf(
          "    first frame (window build): total CPU %.1f ms (wall %.1f), edf CPU %.1f ms, %d "
          "cells loaded\n",
          t.total_time.cpu_ms, t.total_time.wall_ms, t.edf_time.cpu_ms, t.edf.cells_loaded);
      continue;
    }
    lift.add(t.lift_time);
    filter.add(t.filter_time);
    octo.add(t.octomap_time);
    edf.add(t.edf_time);
    total.add(t.total_time);
    if (t.edf.shifted) shifted_edf.add(t.edf_time);
    clear += t.clear_rays;
    points += t.points_filtered;
    changed += t.voxels_changed;
    rays += t.rays;
    steps += t.ray_voxels;
    free += t.free_voxels;
    lowered += static_cast<std::size_t>(t.edf.cells_lowered);
    raised += static_cast<std::size_t>(t.edf.cells_raised);
  }
  lift.print("lift");
  filter.print("filter");
  octo.print("octomap");
  edf.print("edf");
  shifted_edf.print("edf@shift");
  total.print("total");
  const double n = static_cast<double>(total.cpu.size());
  std::printf(
      "    %zu shift frames; per frame %.0f hits + %.0f no-return endpoints -> %.0f free rays "
      "stepping %.0f voxels (%.0f distinct free), %.0f changed voxels, %.0f lowered, %.0f raised "
      "cells\n",
      shifted_edf.cpu.size(), points / n, clear / n, rays / n, steps / n, free / n, changed / n,
      lowered / n, raised / n);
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

int main(int argc, char** argv) {
  // Optional argument: run only the cases whose name contains it ("default" for profiling).
  const std::string only = argc > 1 ? argv[1] : "";
  const auto wanted = [&](const std::string& name) {
    return only.empty() || name.find(only) != std::string::npos;
  };
  const auto t0 = Clock::now();
  const Frames frames;
  std::printf("rendered %zu frames of 320x240 in %.0f ms (not part of any figure)\n",
              frames.depth.size(), ms_since(t0));
  std::vector<std::pair<std::string, tfm::MapperConfig>> cases;
  tfm::MapperConfig c;
  cases.emplace_back("default", c);
  c = {};
  c.filter.free_ray_leaf_m = 0.1;
  cases.emplace_back("free rays thinned to 0.1 m", c);
  c = {};
  c.filter.outlier_filter = 1;
  cases.emplace_back("PCL radius filter", c);
  c = {};
  c.filter.outlier_filter = 0;
  cases.emplace_back("no outlier filter", c);
  c = {};
  c.filter.outlier_filter = 2;
  cases.emplace_back("statistical filter", c);
  c = {};
  c.cloud.pixel_stride = 1;
  cases.emplace_back("pixel stride 1", c);
  for (double range : {3.0, 3.5, 4.0}) {
    c = {};
    c.map.max_insert_range_m = range;
    cases.emplace_back("max insert range " + std::to_string(range).substr(0, 3) + " m", c);
  }
  c = {};
  c.map.resolution_m = 0.04;
  c.filter.voxel_leaf_m = 0.04;
  cases.emplace_back("resolution 0.04 m", c);
  c = {};
  c.edf.recentre_threshold_m = 0.0;
  cases.emplace_back("re-centre every voxel", c);
  std::unique_ptr<tfm::Mapper> kept;
  for (const auto& [name, config] : cases) {
    if (!wanted(name)) continue;
    auto mapper = run_pipeline(frames, name, config);
    if (!kept) kept = std::move(mapper);
  }
  if (kept && wanted("codec")) bench_codec(*kept, frames);
  if (kept && wanted("dynamicedt")) bench_dynamic_edt(*kept);
  return 0;
}
