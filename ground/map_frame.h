#pragma once
// Binary WebSocket frame carrying occupied voxels to the browser, 'TFM3' (little-endian):
//   offset  0  u32  magic 'TFM3' (0x334D4654)
//           4  u8   kind: 0 full (replace everything), 1 delta (add and remove)
//           5  u8[3] reserved (0)
//           8  u64  map update sequence the frame brings the browser to
//          16  f32  voxel edge [m] (0 only in a frame without voxels)
//          20  i32[3] box_min: grid cell of the box's lowest corner (cell i has its centre at
//                   (i + 0.5) * edge, OctoMap's grid)
//          32  u32[3] box size in cells (0 in a frame without voxels)
//          44  u32  added voxel count N
//          48  u32  removed voxel count M
//          52  u32  body bytes once inflated
//          56  zlib stream (RFC 1950; the browser's DecompressionStream('deflate')) of the body:
//              N then M unsigned LEB128 varints: the first is the voxel's linear index in the box
//              (z fastest: ((x * size_y) + y) * size_z + z), each next one the gap to the previous
//              index minus 1 (indices strictly increasing within each list).
// Why: the map is a sparse set on a grid, so sorted indices in a tight box are small gaps that
// deflate shrinks to a fraction of a byte per voxel (12 bytes per voxel as f32 centres in TFM2).
// Every frame is hostile input to its decoder, which enforces the limits below and names the one
// broken; the encoder refuses to build a frame the decoders would refuse.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tunnelfly::ground {

constexpr uint32_t kMapFrameMagic = 0x334D4654;  // 'TFM3'
constexpr std::size_t kMapFrameHeaderBytes = 56;
// Limits both decoders enforce (web/www/map_frame.js has the same numbers).
constexpr uint32_t kMapFrameMaxVoxels = 1u << 22;     // added + removed; a 400 m tunnel is ~4e5
constexpr uint32_t kMapFrameMaxBoxCells = 1u << 16;   // per axis: OctoMap's 16-bit keys
constexpr uint32_t kMapFrameMaxVarintBytes = 7;       // an index < 2^48 takes at most 7
constexpr std::size_t kMapFrameMaxBytes = 32u << 20;  // whole frame on the wire
constexpr float kMapFrameMinVoxelM = 1e-3f;
constexpr float kMapFrameMaxVoxelM = 10.0f;

enum class MapFrameKind : uint8_t { kFull = 0, kDelta = 1 };

using Cell = std::array<int32_t, 3>;  // grid cell: centre (cell + 0.5) * voxel_size_m

struct MapFrame {
  MapFrameKind kind = MapFrameKind::kFull;
  uint64_t sequence = 0;
  float voxel_size_m = 0.0f;
  std::vector<Cell> added;
  std::vector<Cell> removed;  // delta only
  // Set by decode_map_frame (the encoder derives them from the cells).
  Cell box_min{};
  std::array<uint32_t, 3> box_size{};
};

// The centre of a cell [m, world].
std::array<float, 3> cell_centre(const Cell& cell, float voxel_size_m);

// Throws std::invalid_argument (naming the limit) for a frame beyond the limits above.
std::string encode_map_frame(const MapFrame& frame);
// Returns nullopt and, in *error, what is wrong with the bytes and the limit they broke.
std::optional<MapFrame> decode_map_frame(const std::string& bytes, std::string* error = nullptr);

}  // namespace tunnelfly::ground
