#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <zstd.h>

#include <filesystem>
#include <set>
#include <tuple>

#include "common/map_codec/map_decoder.h"
#include "common/map_codec/map_encoder.h"
#include "common/map_codec/map_export.h"
#include "common/map_codec/voxels.h"
#include "tests/unit/mapping/synthetic_depth.h"
#include "vehicle/mapping/mapper.h"

namespace tunnelfly::mapping {
namespace {

using map_codec::ApplyStatus;
using map_codec::MapDecoder;
using map_codec::MapUpdate;
using testing::depth_intrinsics_320x240;
using testing::forward_camera;
using testing::render_depth;
using testing::square_tube;
using testing::yaw_pitch;

using VoxelSet = std::set<std::tuple<long, long, long>>;

VoxelSet as_set(const std::vector<Vec3>& centers, double resolution) {
  VoxelSet s;
  for (const Vec3& c : centers) {
    const Vec3 i = (c / resolution).array().floor();
    s.emplace(static_cast<long>(i.x()), static_cast<long>(i.y()), static_cast<long>(i.z()));
  }
  return s;
}

// Flies down a tube, collecting one map update per frame (the first is a full snapshot).
struct Flight {
  Mapper mapper{MapperConfig{}};
  std::vector<MapUpdate> updates;
  void step(int frames, double x0) {
    const auto tube = square_tube(0.37, -1.0, 9.0);
    for (int i = 0; i < frames; ++i) {
      const Vec3 p(x0 + 0.1 * i, 0.0, 0.0);
      const Quat q = yaw_pitch(0.06 * std::sin(0.7 * i), 0.04 * std::cos(0.5 * i));
      mapper.insert(render_depth(tube, depth_intrinsics_320x240(), forward_camera(), p, q), p, q);
      updates.push_back(mapper.next_map_update(false));
    }
  }
  VoxelSet truth() const { return as_set(mapper.occupied_centers(), 0.05); }
};

VoxelSet decoded(const MapDecoder& d) { return as_set(d.occupied_voxels().centers, 0.05); }

TEST(MapCodec, FullPlusRegionUpdatesReproduceTheOccupiedSet) {
  Flight flight;
  flight.step(12, 0.0);
  ASSERT_TRUE(flight.updates.front().full);
  MapDecoder decoder;
  for (const MapUpdate& u : flight.updates) {
    EXPECT_FALSE(u.full && &u != &flight.updates.front());
    const auto result = decoder.apply(u);
    ASSERT_TRUE(result.applied()) << result.message;
  }
  EXPECT_GT(flight.truth().size(), 1000u);
  EXPECT_EQ(decoded(decoder), flight.truth());
  EXPECT_EQ(decoder.last_sequence(), 12u);
  // A region update's voxels lie in its box.
  const MapUpdate& last = flight.updates.back();
  EXPECT_TRUE((last.box_min.array() < last.box_max.array()).all());
}

TEST(MapCodec, FullSnapshotAloneReproducesTheOccupiedSet) {
  Flight flight;
  flight.step(6, 0.0);
  MapDecoder decoder;
  ASSERT_TRUE(decoder.apply(flight.mapper.next_map_update(true)).applied());
  EXPECT_EQ(decoded(decoder), flight.truth());
  EXPECT_NEAR(decoder.tree()->getResolution(), 0.05, 1e-12);
}

TEST(MapCodec, SkippedSequenceRequiresAFullSnapshot) {
  Flight flight;
  flight.step(6, 0.0);
  MapDecoder decoder;
  ASSERT_TRUE(decoder.apply(flight.updates[0]).applied());
  ASSERT_TRUE(decoder.apply(flight.updates[1]).applied());
  // updates[2] is lost
  EXPECT_EQ(decoder.apply(flight.updates[3]).status, ApplyStatus::kNeedFullSnapshot);
  EXPECT_TRUE(decoder.needs_full_snapshot());
  EXPECT_EQ(decoder.apply(flight.updates[4]).status, ApplyStatus::kNeedFullSnapshot);
  // While waiting for a snapshot, even an already-applied update is refused.
  EXPECT_EQ(decoder.apply(flight.updates[1]).status, ApplyStatus::kNeedFullSnapshot);
  const MapUpdate full = flight.mapper.next_map_update(true);
  ASSERT_TRUE(decoder.apply(full).applied());
  EXPECT_FALSE(decoder.needs_full_snapshot());
  EXPECT_EQ(decoded(decoder), flight.truth());
  flight.step(3, 0.6);  // the stream goes on from the snapshot
  for (std::size_t i = flight.updates.size() - 3; i < flight.updates.size(); ++i) {
    ASSERT_TRUE(decoder.apply(flight.updates[i]).applied());
  }
  EXPECT_EQ(decoded(decoder), flight.truth());
  EXPECT_EQ(decoder.apply(flight.updates.back()).status, ApplyStatus::kStale);
}

TEST(MapCodec, RegionBeforeAnySnapshotIsRefused) {
  Flight flight;
  flight.step(2, 0.0);
  MapDecoder decoder;
  EXPECT_EQ(decoder.apply(flight.updates[1]).status, ApplyStatus::kNeedFullSnapshot);
  EXPECT_FALSE(decoder.has_map());
}

std::vector<std::uint8_t> zstd_of(const std::string& text) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(text.size()));
  out.resize(ZSTD_compress(out.data(), out.size(), text.data(), text.size(), 3));
  return out;
}

TEST(MapCodec, CorruptBytesGiveAClearErrorAndLeaveTheMap) {
  Flight flight;
  flight.step(3, 0.0);
  const MapUpdate good = flight.updates[0];
  const auto expect_corrupt = [&](MapUpdate bad, const std::string& what) {
    MapDecoder decoder;
    const auto result = decoder.apply(bad);
    EXPECT_EQ(result.status, ApplyStatus::kCorrupt) << what << ": " << result.message;
    EXPECT_FALSE(result.message.empty());
    EXPECT_FALSE(decoder.has_map()) << what;
  };
  MapUpdate bad = good;
  bad.zstd_bytes.clear();
  expect_corrupt(bad, "empty");
  bad = good;
  bad.zstd_bytes.resize(bad.zstd_bytes.size() / 2);
  expect_corrupt(bad, "truncated");
  bad = good;
  for (std::size_t i = 20; i < bad.zstd_bytes.size(); i += 97) bad.zstd_bytes[i] ^= 0x5a;
  expect_corrupt(bad, "bit flips");
  bad = good;
  bad.zstd_bytes.assign(5000, 0xab);
  expect_corrupt(bad, "garbage");
  bad = good;
  bad.zstd_bytes = zstd_of("hello");
  expect_corrupt(bad, "not an octree");
  // A well-formed header over a node stream that nests forever (OctoMap's own reader would
  // recurse past the tree depth and read past the end).
  bad.zstd_bytes = zstd_of("# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.05\ndata\n" +
                           std::string(4000, '\xff'));
  expect_corrupt(bad, "endless nesting");
  bad = good;
  bad.resolution_m = 0.1;
  expect_corrupt(bad, "resolution mismatch");
  bad.resolution_m = -1.0;
  expect_corrupt(bad, "negative resolution");

  // A corrupt region update breaks the chain: the next one needs a snapshot.
  MapDecoder decoder;
  ASSERT_TRUE(decoder.apply(good).applied());
  MapUpdate region = flight.updates[1];
  region.zstd_bytes.resize(3);
  EXPECT_EQ(decoder.apply(region).status, ApplyStatus::kCorrupt);
  EXPECT_EQ(decoder.apply(flight.updates[2]).status, ApplyStatus::kNeedFullSnapshot);
  // Region leaves outside the declared box are rejected.
  MapDecoder other;
  ASSERT_TRUE(other.apply(good).applied());
  region = flight.updates[1];
  region.box_max = region.box_min + Vec3::Constant(0.05);
  EXPECT_EQ(other.apply(region).status, ApplyStatus::kCorrupt);
}

// One occupied leaf just below the root stands for 2^45 voxels: expanding it (for the browser, or
// into the map) would never finish (root byte 0x02: child 0 is an occupied leaf). Found by
// tests/fuzz/fuzz_map_decoder; refused, not expanded.
TEST(MapCodec, PrunedLeafNearTheRootIsRefusedNotExpanded) {
  const std::string huge_leaf =
      "# Octomap OcTree binary file\nid OcTree\nsize 2\nres 0.05\ndata\n" +
      std::string("\x02\x00", 2);
  MapUpdate full;
  full.sequence = 1;
  full.full = true;
  full.resolution_m = 0.05;
  full.zstd_bytes = zstd_of(huge_leaf);
  MapDecoder decoder;
  const auto r = decoder.apply(full);
  EXPECT_EQ(r.status, ApplyStatus::kCorrupt) << r.message;
  EXPECT_NE(r.message.find("occupied voxels, limit"), std::string::npos) << r.message;
  EXPECT_TRUE(decoder.occupied_voxels().centers.empty());

  Flight flight;
  flight.step(1, 0.0);
  ASSERT_TRUE(decoder.apply(flight.updates[0]).applied());
  MapUpdate region = full;
  region.sequence = decoder.last_sequence() + 1;
  region.full = false;
  region.box_min = Vec3::Constant(-1e9);
  region.box_max = Vec3::Constant(1e9);
  const auto rr = decoder.apply(region);
  EXPECT_EQ(rr.status, ApplyStatus::kCorrupt) << rr.message;
  EXPECT_NE(rr.message.find("region covers"), std::string::npos) << rr.message;
  EXPECT_TRUE(decoder.needs_full_snapshot());
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tunnelfly_mapping_" + name)).string();
}

TEST(MapExport, BtFileIsReadableAndTheLiveTreeUntouched) {
  Flight flight;
  flight.step(4, 0.0);
  const std::size_t leaves_before = flight.mapper.occupancy().num_leaves();
  const std::string path = temp_path("map.bt");
  map_codec::write_bt(flight.mapper.occupancy().octree(), path);
  EXPECT_EQ(flight.mapper.occupancy().num_leaves(), leaves_before);
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(path));
  EXPECT_NEAR(read.getResolution(), 0.05, 1e-12);
  EXPECT_EQ(as_set(map_codec::occupied_voxels(read).centers, 0.05), flight.truth());
  std::filesystem::remove(path);
  EXPECT_THROW(map_codec::write_bt(read, "/nonexistent-dir/x.bt"), std::runtime_error);
}

TEST(MapExport, PcdFileRoundTripsAsciiAndBinary) {
  Flight flight;
  flight.step(3, 0.0);
  map_codec::VoxelCloud voxels{0.05, flight.mapper.occupied_centers()};
  for (auto encoding : {map_codec::PcdEncoding::kAscii, map_codec::PcdEncoding::kBinary}) {
    const std::string path = temp_path("map.pcd");
    map_codec::write_pcd(voxels, path, encoding);
    const map_codec::VoxelCloud read = map_codec::read_pcd(path);
    ASSERT_EQ(read.centers.size(), voxels.centers.size());
    for (std::size_t i = 0; i < read.centers.size(); ++i) {
      EXPECT_LT((read.centers[i] - voxels.centers[i]).norm(), 1e-5);
    }
    std::filesystem::remove(path);
  }
  EXPECT_THROW(
      map_codec::write_pcd({0.05, {}}, temp_path("empty.pcd"), map_codec::PcdEncoding::kAscii),
      std::invalid_argument);
  EXPECT_THROW(map_codec::read_pcd("/nonexistent-dir/x.pcd"), std::runtime_error);
}

}  // namespace
}  // namespace tunnelfly::mapping
