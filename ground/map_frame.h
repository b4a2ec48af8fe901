#pragma once
// Binary WebSocket frame carrying occupied voxel centres to the browser (little-endian):
//   offset  0  u32  magic 'TFM2' (0x324D4654)
//           4  u8   kind: 0 full (replace everything), 1 delta (add and remove)
//           5  u8[3] reserved (0)
//           8  u64  map update sequence the frame brings the browser to
//          16  f32  voxel edge [m]
//          20  f32[3] box_min [m]    32  f32[3] box_max [m]  (bounds of the voxels in the frame)
//          44  u32  added voxel count N
//          48  u32  removed voxel count M
//          52  f32[3N] added centres x,y,z [m] (world), then f32[3M] removed centres
// The 52-byte header keeps the float arrays 4-byte aligned so the browser can view them in place
// (new Float32Array(buffer, 52, 3 * N)).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tunnelfly::ground {

constexpr uint32_t kMapFrameMagic = 0x324D4654;
constexpr std::size_t kMapFrameHeaderBytes = 52;

enum class MapFrameKind : uint8_t { kFull = 0, kDelta = 1 };

struct MapFrame {
  MapFrameKind kind = MapFrameKind::kFull;
  uint64_t sequence = 0;
  float voxel_size_m = 0.0f;
  std::array<float, 3> box_min{};
  std::array<float, 3> box_max{};
  std::vector<float> added_xyz;    // 3 floats per voxel
  std::vector<float> removed_xyz;  // delta only
};

std::string encode_map_frame(const MapFrame& frame);
// Returns nullopt (and a reason) for a buffer that is not a well-formed frame.
std::optional<MapFrame> decode_map_frame(const std::string& bytes, std::string* error = nullptr);

}  // namespace tunnelfly::ground
