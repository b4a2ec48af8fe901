// In-process cost of the ground's map path for a whole tunnel: decode a full snapshot, diff the
// voxel set for the browser, encode the binary frame.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>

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

}  // namespace

BENCHMARK_MAIN();
