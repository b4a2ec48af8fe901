#include "ground/map_frame.h"

#include <gtest/gtest.h>

#include <cstring>

#include "ground/voxel_map.h"

namespace tunnelfly::ground {
namespace {

TEST(MapFrame, RoundTripsAndKeepsTheDocumentedLayout) {
  MapFrame f;
  f.kind = MapFrameKind::kDelta;
  f.sequence = 0x0102030405060708ull;
  f.voxel_size_m = 0.04f;
  f.box_min = {-1, -2, -3};
  f.box_max = {4, 5, 6};
  f.added_xyz = {1, 2, 3, 4, 5, 6};
  f.removed_xyz = {7, 8, 9};
  const std::string bytes = encode_map_frame(f);
  ASSERT_EQ(bytes.size(), kMapFrameHeaderBytes + 3 * 12);

  // Offsets the dashboard reads (web/www/map_frame.js).
  uint32_t magic, added, removed;
  float size, first_added, first_removed;
  uint64_t seq;
  std::memcpy(&magic, bytes.data(), 4);
  std::memcpy(&seq, bytes.data() + 8, 8);
  std::memcpy(&size, bytes.data() + 16, 4);
  std::memcpy(&added, bytes.data() + 44, 4);
  std::memcpy(&removed, bytes.data() + 48, 4);
  std::memcpy(&first_added, bytes.data() + 52, 4);
  std::memcpy(&first_removed, bytes.data() + 52 + 24, 4);
  EXPECT_EQ(magic, kMapFrameMagic);
  EXPECT_EQ(static_cast<uint8_t>(bytes[4]), 1);
  EXPECT_EQ(seq, f.sequence);
  EXPECT_FLOAT_EQ(size, 0.04f);
  EXPECT_EQ(added, 2u);
  EXPECT_EQ(removed, 1u);
  EXPECT_FLOAT_EQ(first_added, 1.0f);
  EXPECT_FLOAT_EQ(first_removed, 7.0f);

  std::string error;
  const auto back = decode_map_frame(bytes, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->kind, f.kind);
  EXPECT_EQ(back->sequence, f.sequence);
  EXPECT_EQ(back->box_min, f.box_min);
  EXPECT_EQ(back->box_max, f.box_max);
  EXPECT_EQ(back->added_xyz, f.added_xyz);
  EXPECT_EQ(back->removed_xyz, f.removed_xyz);
}

TEST(MapFrame, DecodeRefusesTruncatedOrForeignBytes) {
  MapFrame f;
  f.added_xyz = {1, 2, 3};
  std::string bytes = encode_map_frame(f);
  std::string error;
  EXPECT_FALSE(decode_map_frame(bytes.substr(0, bytes.size() - 1), &error));
  EXPECT_NE(error.find("does not match"), std::string::npos) << error;
  EXPECT_FALSE(decode_map_frame(bytes.substr(0, 10), &error));
  bytes[0] = 'X';
  EXPECT_FALSE(decode_map_frame(bytes, &error));
  EXPECT_EQ(error, "bad magic");
}

TEST(VoxelMap, DeltaFramesCarryOnlyTheChange) {
  VoxelMap map;
  const double s = 0.04;
  const MapFrame first = map.update(1, s, {Vec3(0.02, 0.02, 0.02), Vec3(0.06, 0.02, 0.02)});
  EXPECT_EQ(first.kind, MapFrameKind::kFull);  // first voxel size seen
  EXPECT_EQ(first.added_xyz.size(), 6u);
  // One voxel stays, one goes, one comes; a duplicate centre counts once.
  const MapFrame second =
      map.update(2, s, {Vec3(0.02, 0.02, 0.02), Vec3(0.10, 0.02, 0.02), Vec3(0.10, 0.02, 0.02)});
  EXPECT_EQ(second.kind, MapFrameKind::kDelta);
  ASSERT_EQ(second.added_xyz.size(), 3u);
  ASSERT_EQ(second.removed_xyz.size(), 3u);
  EXPECT_FLOAT_EQ(second.added_xyz[0], 0.10f);
  EXPECT_FLOAT_EQ(second.removed_xyz[0], 0.06f);
  EXPECT_EQ(map.voxel_count(), 2u);
  const MapFrame full = map.full_frame();
  EXPECT_EQ(full.kind, MapFrameKind::kFull);
  EXPECT_EQ(full.sequence, 2u);
  EXPECT_EQ(full.added_xyz.size(), 6u);
  EXPECT_FLOAT_EQ(full.box_min[0], 0.02f);
  EXPECT_FLOAT_EQ(full.box_max[0], 0.10f);
}

}  // namespace
}  // namespace tunnelfly::ground
