#include "ground/map_frame.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "ground/voxel_map.h"
#include "ground/zlib_codec.h"

namespace tunnelfly::ground {
namespace {

template <class T>
T read(const std::string& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));
  return v;
}

template <class T>
void write(std::string& b, std::size_t offset, T v) {
  std::memcpy(b.data() + offset, &v, sizeof(T));
}

std::set<Cell> as_set(const std::vector<Cell>& v) { return {v.begin(), v.end()}; }

// A 0.6 m ring of 48 voxels every 4 cm along x for `length_m`, as cells of 0.04 m.
std::vector<Cell> tube_cells(double length_m) {
  std::set<Cell> cells;
  for (double x = 0.02; x < length_m; x += 0.04) {
    for (int k = 0; k < 48; ++k) {
      const double a = 2 * M_PI * k / 48;
      cells.insert({static_cast<int32_t>(std::floor(x / 0.04)),
                    static_cast<int32_t>(std::floor(0.3 * std::cos(a) / 0.04)),
                    static_cast<int32_t>(std::floor((1.0 + 0.3 * std::sin(a)) / 0.04))});
    }
  }
  return {cells.begin(), cells.end()};
}

MapFrame delta_frame() {
  MapFrame f;
  f.kind = MapFrameKind::kDelta;
  f.sequence = 0x0102030405060708ull;
  f.voxel_size_m = 0.04f;
  f.added = {{-3, 5, 7}, {10, -2, 0}, {-3, 5, 8}};
  f.removed = {{0, 0, 0}};
  return f;
}

// A frame whose body is `body` (any bytes), with the header of `counts` voxels in a 4x4x4 box.
std::string frame_with_body(const std::string& body, uint32_t added, uint32_t removed = 0) {
  MapFrame f = delta_frame();
  std::string b = encode_map_frame(f).substr(0, kMapFrameHeaderBytes);
  for (int a = 0; a < 3; ++a) write<uint32_t>(b, 32 + 4 * a, 4);
  write<uint32_t>(b, 44, added);
  write<uint32_t>(b, 48, removed);
  write<uint32_t>(b, 52, static_cast<uint32_t>(body.size()));
  return b + zlib_compress(body, 6);
}

std::string refusal(const std::string& bytes) {
  std::string error;
  EXPECT_FALSE(decode_map_frame(bytes, &error)) << "accepted a malformed frame";
  return error;
}

TEST(MapFrame, RoundTripsAndKeepsTheDocumentedLayout) {
  const MapFrame f = delta_frame();
  const std::string bytes = encode_map_frame(f);
  // Offsets the dashboard reads (web/www/map_frame.js).
  EXPECT_EQ(read<uint32_t>(bytes, 0), kMapFrameMagic);
  EXPECT_EQ(std::string(bytes.data(), 4), "TFM3");
  EXPECT_EQ(read<uint8_t>(bytes, 4), 1);
  EXPECT_EQ(read<uint64_t>(bytes, 8), f.sequence);
  EXPECT_FLOAT_EQ(read<float>(bytes, 16), 0.04f);
  EXPECT_EQ(read<int32_t>(bytes, 20), -3);  // box_min over added and removed
  EXPECT_EQ(read<int32_t>(bytes, 24), -2);
  EXPECT_EQ(read<int32_t>(bytes, 28), 0);
  EXPECT_EQ(read<uint32_t>(bytes, 32), 14u);  // -3..10
  EXPECT_EQ(read<uint32_t>(bytes, 36), 8u);   // -2..5
  EXPECT_EQ(read<uint32_t>(bytes, 40), 9u);   // 0..8
  EXPECT_EQ(read<uint32_t>(bytes, 44), 3u);
  EXPECT_EQ(read<uint32_t>(bytes, 48), 1u);
  // Cell (-3, 5, 7) is index ((0 * 8) + 7) * 9 + 7 = 70, (-3, 5, 8) the next one: gap 0.
  const auto body = zlib_inflate_exact(std::string_view(bytes).substr(kMapFrameHeaderBytes),
                                       read<uint32_t>(bytes, 52), nullptr);
  ASSERT_TRUE(body);
  EXPECT_EQ(static_cast<uint8_t>((*body)[0]), 70);
  EXPECT_EQ(static_cast<uint8_t>((*body)[1]), 0);

  std::string error;
  const auto back = decode_map_frame(bytes, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->kind, f.kind);
  EXPECT_EQ(back->sequence, f.sequence);
  EXPECT_FLOAT_EQ(back->voxel_size_m, f.voxel_size_m);
  EXPECT_EQ(back->box_min, (Cell{-3, -2, 0}));
  EXPECT_EQ(as_set(back->added), as_set(f.added));
  EXPECT_EQ(back->removed, f.removed);
}

TEST(MapFrame, AnEmptyFullFrameMeansClearAll) {
  MapFrame f;  // a freshly started ground: no voxels, no voxel size yet
  std::string error;
  const auto back = decode_map_frame(encode_map_frame(f), &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->kind, MapFrameKind::kFull);
  EXPECT_TRUE(back->added.empty());
}

TEST(MapFrame, ATunnelTakesUnderOneByteAVoxel) {
  MapFrame f;
  f.voxel_size_m = 0.04f;
  f.added = tube_cells(40.0);
  ASSERT_GT(f.added.size(), 40000u);
  std::reverse(f.added.begin(), f.added.end());  // the encoder sorts
  const std::string bytes = encode_map_frame(f);
  EXPECT_LT(bytes.size(), f.added.size()) << "TFM2 took 12 bytes a voxel";
  const auto back = decode_map_frame(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(as_set(back->added), as_set(f.added));
}

TEST(MapFrame, DecodeRefusesMalformedHeadersNamingTheLimit) {
  const std::string good = encode_map_frame(delta_frame());
  EXPECT_EQ(refusal(good.substr(0, 55)), "map frame: shorter than its 56-byte header");
  std::string b = good;
  write<uint32_t>(b, 0, 0x324D4654);  // the old TFM2
  EXPECT_EQ(refusal(b), "map frame: bad magic 0x324d4654, expected 'TFM3' 0x334d4654");
  b = good;
  b[4] = 2;
  EXPECT_EQ(refusal(b), "map frame: unknown kind 2");
  b = good;
  b[6] = 1;
  EXPECT_EQ(refusal(b), "map frame: reserved header bytes 5-7 are not 0");
  b = good;
  write<uint32_t>(b, 44, kMapFrameMaxVoxels);  // plus the 1 removed
  EXPECT_EQ(refusal(b), "map frame: 4194305 voxels, limit 4194304");
  b = good;
  b[4] = 0;
  EXPECT_EQ(refusal(b), "map frame: full frame with removed voxels");
  b = good;
  write<float>(b, 16, std::numeric_limits<float>::quiet_NaN());
  EXPECT_NE(refusal(b).find("outside [0.001, 10] m"), std::string::npos);
  b = good;
  write<uint32_t>(b, 36, kMapFrameMaxBoxCells + 1);
  EXPECT_EQ(refusal(b), "map frame: box size 65537 cells on axis 1 outside [1, 65536]");
  b = good;
  write<int32_t>(b, 28, std::numeric_limits<int32_t>::max());
  EXPECT_EQ(refusal(b), "map frame: box on axis 2 runs past cell 2^31 - 1");
  b = good;
  write<uint32_t>(b, 52, 4 * 7 + 1);
  EXPECT_EQ(refusal(b), "map frame: declared body of 29 bytes for 4 voxels (1 to 7 bytes each)");
  EXPECT_NE(refusal(std::string(kMapFrameMaxBytes + 1, '\0')).find("limit 33554432"),
            std::string::npos);
}

TEST(MapFrame, DecodeRefusesHostileBodies) {
  // A bomb: 1 MB of zeros declared as 4 bytes never inflates past 5 bytes of buffer.
  std::string b = frame_with_body(std::string(1 << 20, '\0'), 4);
  write<uint32_t>(b, 52, 4);
  EXPECT_EQ(refusal(b), "map frame: body inflates to more than its declared 4 bytes");
  b = frame_with_body(std::string(3, '\0'), 3);
  EXPECT_EQ(refusal(b.substr(0, b.size() - 3)).substr(0, 34), "map frame: truncated zlib stream (");
  b[kMapFrameHeaderBytes + 2] ^= 0x55;
  EXPECT_NE(refusal(b).find("corrupt zlib stream"), std::string::npos);
  EXPECT_EQ(refusal(frame_with_body(std::string(3, '\0'), 3) + "x"),
            "map frame: 1 bytes after the zlib stream");
  // The box is 4x4x4 = 64 cells: index 64 is outside; 63 then gap 0 walks out too.
  EXPECT_EQ(refusal(frame_with_body("\x40", 1)),
            "map frame: added: voxel 0 at index 64 outside the box of 64 cells");
  EXPECT_EQ(refusal(frame_with_body(std::string("\x3f\x00", 2), 2)),
            "map frame: added: voxel 1 at index 64 outside the box of 64 cells");
  EXPECT_EQ(refusal(frame_with_body(std::string("\x01\x02\x03", 3), 2)),
            "map frame: 1 body bytes unread");
  EXPECT_EQ(refusal(frame_with_body(std::string("\x01\x82", 2), 1, 1)),
            "map frame: removed: body ends inside voxel 0");
  EXPECT_EQ(refusal(frame_with_body(std::string(8, '\x80'), 2)),
            "map frame: added: varint over 7 bytes");
}

TEST(MapFrame, EncoderRefusesWhatTheDecodersWould) {
  MapFrame f = delta_frame();
  f.added.push_back({70000, 0, 0});
  EXPECT_THROW(encode_map_frame(f), std::invalid_argument);
  f = delta_frame();
  f.voxel_size_m = 0.0f;
  EXPECT_THROW(encode_map_frame(f), std::invalid_argument);
  f = delta_frame();
  f.added.push_back(f.added.front());
  EXPECT_THROW(encode_map_frame(f), std::invalid_argument);
  f = delta_frame();
  f.kind = MapFrameKind::kFull;
  EXPECT_THROW(encode_map_frame(f), std::invalid_argument);
}

TEST(VoxelMap, DeltaFramesCarryOnlyTheChange) {
  VoxelMap map;
  const double s = 0.04;
  const MapFrame first = map.update(1, s, {Vec3(0.02, 0.02, 0.02), Vec3(0.06, 0.02, 0.02)});
  EXPECT_EQ(first.kind, MapFrameKind::kFull);  // first voxel size seen
  EXPECT_EQ(first.added.size(), 2u);
  // One voxel stays, one goes, one comes; a duplicate centre counts once.
  const MapFrame second =
      map.update(2, s, {Vec3(0.02, 0.02, 0.02), Vec3(0.10, 0.02, 0.02), Vec3(0.10, 0.02, 0.02)});
  EXPECT_EQ(second.kind, MapFrameKind::kDelta);
  EXPECT_EQ(second.added, (std::vector<Cell>{{2, 0, 0}}));
  EXPECT_EQ(second.removed, (std::vector<Cell>{{1, 0, 0}}));
  EXPECT_EQ(map.voxel_count(), 2u);
  const MapFrame full = map.full_frame();
  EXPECT_EQ(full.kind, MapFrameKind::kFull);
  EXPECT_EQ(full.sequence, 2u);
  EXPECT_EQ(as_set(full.added), (std::set<Cell>{{0, 0, 0}, {2, 0, 0}}));
  EXPECT_FLOAT_EQ(cell_centre({2, 0, -1}, 0.04f)[0], 0.10f);
  EXPECT_FLOAT_EQ(cell_centre({2, 0, -1}, 0.04f)[2], -0.02f);
}

}  // namespace
}  // namespace tunnelfly::ground
