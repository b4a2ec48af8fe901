// In-process cost and size of the ground's map path for a whole tunnel: decode a full snapshot,
// diff the voxel set for the browser, encode the binary frame. Before the timings it prints, for
// each map, the browser's full frame in the old format (TFM2: f32 centres, 12 bytes a voxel; its
// encoder is kept here only as this baseline) and in the product's TFM3, beside the zstd octree
// the vehicle sends on DDS, with the ratios.
//   bench_map_frames [benchmark flags] [map.bt ...]   (e.g. a flight's --log-dir map.bt)
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "common/map_codec/map_decoder.h"
#include "common/map_codec/map_encoder.h"
#include "ground/map_frame.h"
#include "ground/voxel_map.h"

namespace {

using namespace tunnelfly;

// A 0.6 m tube of the given length at 0.04 m.
octomap::OcTree tube(double length_m) {
  octomap::OcTree tree(0.04);
  for (double x = 0.02; x < length_m; x += 0.04) {
    for (int k = 0; k < 48; ++k) {
      const double a = 2 * M_PI * k / 48;
      tree.updateNode(octomap::point3d(x, 0.3 * std::cos(a), 1.0 + 0.3 * std::sin(a)), true);
    }
  }
  return tree;
}

// The old browser frame, TFM2: 52-byte header, then f32 x, y, z of every voxel centre.
std::size_t tfm2_bytes(const ground::MapFrame& f) {
  std::string out(52 + 12 * (f.added.size() + f.removed.size()), '\0');
  std::size_t at = 52;
  for (const auto* list : {&f.added, &f.removed}) {
    for (const ground::Cell& c : *list) {
      const std::array<float, 3> p = ground::cell_centre(c, f.voxel_size_m);
      std::memcpy(out.data() + at, p.data(), 12);
      at += 12;
    }
  }
  benchmark::DoNotOptimize(out.data());
  return out.size();
}

void report(const std::string& name, const octomap::OcTree& tree) {
  map_codec::MapEncoder encoder;
  const map_codec::MapUpdate full = encoder.encode_full(tree);
  map_codec::MapDecoder decoder;
  decoder.apply(full);
  const map_codec::VoxelCloud cloud = decoder.occupied_voxels();
  ground::VoxelMap map;
  map.update(1, cloud.size_m, cloud.centers);
  const ground::MapFrame frame = map.full_frame();
  const double dds = static_cast<double>(full.zstd_bytes.size());
  const double old_bytes = static_cast<double>(tfm2_bytes(frame));
  const double new_bytes = static_cast<double>(ground::encode_map_frame(frame).size());
  std::printf(
      "%-28s %8zu voxels  DDS zstd %8.0f B | TFM2 %8.0f B (%5.2fx DDS) -> TFM3 %7.0f B (%5.2fx "
      "DDS), %.3f B/voxel, TFM3/TFM2 = %.3f\n",
      name.c_str(), frame.added.size(), dds, old_bytes, old_bytes / dds, new_bytes, new_bytes / dds,
      new_bytes / static_cast<double>(frame.added.size()), new_bytes / old_bytes);
}

void BM_DecodeFullSnapshot(benchmark::State& state) {
  const octomap::OcTree tree = tube(static_cast<double>(state.range(0)));
  map_codec::MapEncoder encoder;
  const map_codec::MapUpdate full = encoder.encode_full(tree);
  std::size_t voxels = 0;
  for (auto _ : state) {
    map_codec::MapDecoder decoder;
    decoder.apply(full);
    voxels = decoder.occupied_voxels().centers.size();
  }
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["zstd_bytes"] = static_cast<double>(full.zstd_bytes.size());
}
BENCHMARK(BM_DecodeFullSnapshot)->Arg(6)->Arg(40)->Unit(benchmark::kMillisecond);

// The ground's work per map push (diff) and per newcomer (full frame), in the product format.
void BM_VoxelDiffAndFrame(benchmark::State& state) {
  const octomap::OcTree tree = tube(static_cast<double>(state.range(0)));
  map_codec::MapDecoder decoder;
  map_codec::MapEncoder encoder;
  decoder.apply(encoder.encode_full(tree));
  const map_codec::VoxelCloud cloud = decoder.occupied_voxels();
  ground::VoxelMap map;
  map.update(1, cloud.size_m, cloud.centers);
  uint64_t seq = 2;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const ground::MapFrame frame = map.update(seq++, cloud.size_m, cloud.centers);  // no change
    bytes = ground::encode_map_frame(map.full_frame()).size();
    benchmark::DoNotOptimize(frame);
  }
  state.counters["voxels"] = static_cast<double>(cloud.centers.size());
  state.counters["full_frame_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_VoxelDiffAndFrame)->Arg(6)->Arg(40)->Unit(benchmark::kMillisecond);

// What a browser pays to decode it (the C++ decoder; the dashboard's does the same steps).
void BM_DecodeFrame(benchmark::State& state) {
  const octomap::OcTree tree = tube(static_cast<double>(state.range(0)));
  map_codec::MapDecoder decoder;
  map_codec::MapEncoder encoder;
  decoder.apply(encoder.encode_full(tree));
  const map_codec::VoxelCloud cloud = decoder.occupied_voxels();
  ground::VoxelMap map;
  map.update(1, cloud.size_m, cloud.centers);
  const std::string bytes = ground::encode_map_frame(map.full_frame());
  for (auto _ : state) benchmark::DoNotOptimize(ground::decode_map_frame(bytes));
}
BENCHMARK(BM_DecodeFrame)->Arg(6)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::printf("browser full map frame, old TFM2 vs TFM3, against the DDS bytes of the same map:\n");
  report("synthetic tube 6 m", tube(6.0));
  report("synthetic tube 40 m", tube(40.0));
  for (int i = 1; i < argc; ++i) {  // what benchmark::Initialize left: map files
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(argv[i])) {
      std::fprintf(stderr, "bench_map_frames: cannot read OctoMap '%s'\n", argv[i]);
      return 2;
    }
    report(argv[i], tree);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
