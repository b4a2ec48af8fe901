#include "ground/map_frame.h"

#include <bit>
#include <cstring>

namespace tunnelfly::ground {
namespace {

static_assert(std::endian::native == std::endian::little, "map frames are written little-endian");

template <class T>
void put(std::string& out, std::size_t offset, T value) {
  std::memcpy(out.data() + offset, &value, sizeof(T));
}

template <class T>
T get(const std::string& in, std::size_t offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  return value;
}

}  // namespace

std::string encode_map_frame(const MapFrame& frame) {
  const uint32_t added = static_cast<uint32_t>(frame.added_xyz.size() / 3);
  const uint32_t removed = static_cast<uint32_t>(frame.removed_xyz.size() / 3);
  std::string out(kMapFrameHeaderBytes + (std::size_t{added} + removed) * 12, '\0');
  put<uint32_t>(out, 0, kMapFrameMagic);
  put<uint8_t>(out, 4, static_cast<uint8_t>(frame.kind));
  put<uint64_t>(out, 8, frame.sequence);
  put<float>(out, 16, frame.voxel_size_m);
  for (int i = 0; i < 3; ++i) {
    put<float>(out, 20 + 4 * i, frame.box_min[i]);
    put<float>(out, 32 + 4 * i, frame.box_max[i]);
  }
  put<uint32_t>(out, 44, added);
  put<uint32_t>(out, 48, removed);
  char* p = out.data() + kMapFrameHeaderBytes;
  if (added > 0) std::memcpy(p, frame.added_xyz.data(), std::size_t{added} * 12);
  if (removed > 0) std::memcpy(p + std::size_t{added} * 12, frame.removed_xyz.data(), removed * 12);
  return out;
}

std::optional<MapFrame> decode_map_frame(const std::string& bytes, std::string* error) {
  auto bad = [&](const std::string& why) -> std::optional<MapFrame> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (bytes.size() < kMapFrameHeaderBytes) return bad("frame shorter than its 52-byte header");
  if (get<uint32_t>(bytes, 0) != kMapFrameMagic) return bad("bad magic");
  const uint8_t kind = get<uint8_t>(bytes, 4);
  if (kind > 1) return bad("unknown frame kind " + std::to_string(kind));
  const uint64_t added = get<uint32_t>(bytes, 44);
  const uint64_t removed = get<uint32_t>(bytes, 48);
  if (bytes.size() != kMapFrameHeaderBytes + (added + removed) * 12) {
    return bad("frame of " + std::to_string(bytes.size()) + " bytes does not match its counts " +
               std::to_string(added) + " added + " + std::to_string(removed) + " removed");
  }
  if (kind == 0 && removed != 0) return bad("full frame with removed voxels");
  MapFrame f;
  f.kind = static_cast<MapFrameKind>(kind);
  f.sequence = get<uint64_t>(bytes, 8);
  f.voxel_size_m = get<float>(bytes, 16);
  for (int i = 0; i < 3; ++i) {
    f.box_min[i] = get<float>(bytes, 20 + 4 * i);
    f.box_max[i] = get<float>(bytes, 32 + 4 * i);
  }
  const char* p = bytes.data() + kMapFrameHeaderBytes;
  f.added_xyz.resize(added * 3);
  f.removed_xyz.resize(removed * 3);
  if (added > 0) std::memcpy(f.added_xyz.data(), p, added * 12);
  if (removed > 0) std::memcpy(f.removed_xyz.data(), p + added * 12, removed * 12);
  return f;
}

}  // namespace tunnelfly::ground
