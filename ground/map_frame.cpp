#include "ground/map_frame.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ground/zlib_codec.h"

namespace tunnelfly::ground {
namespace {

static_assert(std::endian::native == std::endian::little, "map frames are written little-endian");

// Level 6 (zlib's default): level 9 saved 1-2 % on the tunnel maps at twice the CPU.
constexpr int kZlibLevel = 6;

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

struct Box {
  Cell min{};
  std::array<uint32_t, 3> size{};
  uint64_t cells() const { return uint64_t{size[0]} * size[1] * size[2]; }
  uint64_t index(const Cell& c) const {
    const auto at = [&](int a) { return static_cast<uint64_t>(int64_t{c[a]} - min[a]); };
    return (at(0) * size[1] + at(1)) * size[2] + at(2);
  }
  Cell cell(uint64_t index) const {
    const int64_t z = static_cast<int64_t>(index % size[2]);
    const uint64_t xy = index / size[2];
    const int64_t y = static_cast<int64_t>(xy % size[1]);
    const int64_t x = static_cast<int64_t>(xy / size[1]);
    return {static_cast<int32_t>(min[0] + x), static_cast<int32_t>(min[1] + y),
            static_cast<int32_t>(min[2] + z)};
  }
};

// The cells' bounding box; throws when it is wider than the frame allows.
Box bounding_box(const MapFrame& f) {
  Box box;
  std::array<int64_t, 3> lo{INT64_MAX, INT64_MAX, INT64_MAX}, hi{INT64_MIN, INT64_MIN, INT64_MIN};
  for (const std::vector<Cell>* list : {&f.added, &f.removed}) {
    for (const Cell& c : *list) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min<int64_t>(lo[a], c[a]);
        hi[a] = std::max<int64_t>(hi[a], c[a]);
      }
    }
  }
  if (f.added.empty() && f.removed.empty()) return box;
  for (int a = 0; a < 3; ++a) {
    const int64_t span = hi[a] - lo[a] + 1;
    if (span > kMapFrameMaxBoxCells) {
      throw std::invalid_argument("map frame box spans " + std::to_string(span) +
                                  " cells on axis " + std::to_string(a) + ", limit " +
                                  std::to_string(kMapFrameMaxBoxCells));
    }
    box.min[a] = static_cast<int32_t>(lo[a]);
    box.size[a] = static_cast<uint32_t>(span);
  }
  return box;
}

void put_varint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

// Sorted linear indices as gaps (first: the index itself; then next - previous - 1).
void put_cells(const std::vector<Cell>& cells, const Box& box, std::string* body) {
  std::vector<uint64_t> indices;
  indices.reserve(cells.size());
  for (const Cell& c : cells) indices.push_back(box.index(c));
  std::sort(indices.begin(), indices.end());
  if (std::adjacent_find(indices.begin(), indices.end()) != indices.end()) {
    throw std::invalid_argument("map frame lists a cell twice");
  }
  uint64_t next = 0;  // smallest index the next voxel may have
  for (uint64_t i : indices) {
    put_varint(i - next, body);
    next = i + 1;
  }
}

void check_encodable(const MapFrame& f) {
  const uint64_t voxels = uint64_t{f.added.size()} + f.removed.size();
  if (voxels > kMapFrameMaxVoxels) {
    throw std::invalid_argument("map frame of " + std::to_string(voxels) + " voxels, limit " +
                                std::to_string(kMapFrameMaxVoxels));
  }
  if (f.kind == MapFrameKind::kFull && !f.removed.empty()) {
    throw std::invalid_argument("full map frame with removed voxels");
  }
  const bool size_ok = std::isfinite(f.voxel_size_m) && f.voxel_size_m >= kMapFrameMinVoxelM &&
                       f.voxel_size_m <= kMapFrameMaxVoxelM;
  if (voxels > 0 && !size_ok) {
    throw std::invalid_argument("map frame voxel edge " + std::to_string(f.voxel_size_m) +
                                " m outside [0.001, 10] m");
  }
}

}  // namespace

std::array<float, 3> cell_centre(const Cell& cell, float voxel_size_m) {
  const auto at = [&](int a) { return static_cast<float>((cell[a] + 0.5) * voxel_size_m); };
  return {at(0), at(1), at(2)};
}

std::string encode_map_frame(const MapFrame& frame) {
  check_encodable(frame);
  const Box box = bounding_box(frame);
  std::string body;
  body.reserve(2 * (frame.added.size() + frame.removed.size()));
  put_cells(frame.added, box, &body);
  put_cells(frame.removed, box, &body);
  const std::string packed = zlib_compress(body, kZlibLevel);

  std::string out(kMapFrameHeaderBytes, '\0');
  put<uint32_t>(out, 0, kMapFrameMagic);
  put<uint8_t>(out, 4, static_cast<uint8_t>(frame.kind));
  put<uint64_t>(out, 8, frame.sequence);
  put<float>(out, 16, frame.voxel_size_m);
  for (int a = 0; a < 3; ++a) {
    put<int32_t>(out, 20 + 4 * a, box.min[a]);
    put<uint32_t>(out, 32 + 4 * a, box.size[a]);
  }
  put<uint32_t>(out, 44, static_cast<uint32_t>(frame.added.size()));
  put<uint32_t>(out, 48, static_cast<uint32_t>(frame.removed.size()));
  put<uint32_t>(out, 52, static_cast<uint32_t>(body.size()));
  out += packed;
  return out;
}

namespace {

using Bad = std::optional<std::string>;  // what is wrong, or nothing

Bad check_header(const std::string& bytes, const MapFrame& f, uint64_t voxels) {
  if (get<uint8_t>(bytes, 5) != 0 || get<uint8_t>(bytes, 6) != 0 || get<uint8_t>(bytes, 7) != 0) {
    return "reserved header bytes 5-7 are not 0";
  }
  if (voxels > kMapFrameMaxVoxels) {
    return std::to_string(voxels) + " voxels, limit " + std::to_string(kMapFrameMaxVoxels);
  }
  if (voxels == 0) return std::nullopt;
  if (!(f.voxel_size_m >= kMapFrameMinVoxelM && f.voxel_size_m <= kMapFrameMaxVoxelM)) {
    return "voxel edge " + std::to_string(f.voxel_size_m) + " m outside [0.001, 10] m";
  }
  for (int a = 0; a < 3; ++a) {
    if (f.box_size[a] < 1 || f.box_size[a] > kMapFrameMaxBoxCells) {
      return "box size " + std::to_string(f.box_size[a]) + " cells on axis " + std::to_string(a) +
             " outside [1, " + std::to_string(kMapFrameMaxBoxCells) + "]";
    }
    if (int64_t{f.box_min[a]} + f.box_size[a] - 1 > INT32_MAX) {
      return "box on axis " + std::to_string(a) + " runs past cell 2^31 - 1";
    }
  }
  return std::nullopt;
}

// Reads `count` gap-coded indices into cells; the body position advances.
Bad read_cells(const std::string& body, std::size_t* pos, uint32_t count, const Box& box,
               std::vector<Cell>* out) {
  out->reserve(count);
  uint64_t next = 0;
  for (uint32_t k = 0; k < count; ++k) {
    uint64_t gap = 0;
    for (uint32_t shift = 0;; shift += 7) {
      if (*pos >= body.size()) return "body ends inside voxel " + std::to_string(k);
      if (shift >= 7 * kMapFrameMaxVarintBytes) return "varint over 7 bytes";
      const auto byte = static_cast<uint8_t>(body[(*pos)++]);
      gap |= uint64_t{byte & 0x7fu} << shift;
      if (!(byte & 0x80)) break;
    }
    const uint64_t index = next + gap;
    if (index >= box.cells()) {
      return "voxel " + std::to_string(k) + " at index " + std::to_string(index) +
             " outside the box of " + std::to_string(box.cells()) + " cells";
    }
    out->push_back(box.cell(index));
    next = index + 1;
  }
  return std::nullopt;
}

}  // namespace

std::optional<MapFrame> decode_map_frame(const std::string& bytes, std::string* error) {
  auto bad = [&](const std::string& why) -> std::optional<MapFrame> {
    if (error) *error = "map frame: " + why;
    return std::nullopt;
  };
  if (bytes.size() < kMapFrameHeaderBytes) return bad("shorter than its 56-byte header");
  if (bytes.size() > kMapFrameMaxBytes) {
    return bad(std::to_string(bytes.size()) + " bytes, limit " + std::to_string(kMapFrameMaxBytes));
  }
  if (const uint32_t magic = get<uint32_t>(bytes, 0); magic != kMapFrameMagic) {
    char hex[64];
    std::snprintf(hex, sizeof(hex), "bad magic 0x%08x, expected 'TFM3' 0x%08x", magic,
                  kMapFrameMagic);
    return bad(hex);
  }
  const uint8_t kind = get<uint8_t>(bytes, 4);
  if (kind > 1) return bad("unknown kind " + std::to_string(kind));
  MapFrame f;
  f.kind = static_cast<MapFrameKind>(kind);
  f.sequence = get<uint64_t>(bytes, 8);
  f.voxel_size_m = get<float>(bytes, 16);
  Box box;
  for (int a = 0; a < 3; ++a) {
    box.min[a] = f.box_min[a] = get<int32_t>(bytes, 20 + 4 * a);
    box.size[a] = f.box_size[a] = get<uint32_t>(bytes, 32 + 4 * a);
  }
  const uint32_t added = get<uint32_t>(bytes, 44), removed = get<uint32_t>(bytes, 48);
  const uint64_t voxels = uint64_t{added} + removed;
  if (f.kind == MapFrameKind::kFull && removed != 0) return bad("full frame with removed voxels");
  if (Bad why = check_header(bytes, f, voxels)) return bad(*why);
  const uint32_t body_bytes = get<uint32_t>(bytes, 52);
  if (body_bytes < voxels || body_bytes > kMapFrameMaxVarintBytes * voxels) {
    return bad("declared body of " + std::to_string(body_bytes) + " bytes for " +
               std::to_string(voxels) + " voxels (1 to 7 bytes each)");
  }
  std::string why;
  const auto body =
      zlib_inflate_exact(std::string_view(bytes).substr(kMapFrameHeaderBytes), body_bytes, &why);
  if (!body) return bad(why);
  std::size_t pos = 0;
  if (Bad e = read_cells(*body, &pos, added, box, &f.added)) return bad("added: " + *e);
  if (Bad e = read_cells(*body, &pos, removed, box, &f.removed)) return bad("removed: " + *e);
  if (pos != body->size()) return bad(std::to_string(body->size() - pos) + " body bytes unread");
  return f;
}

}  // namespace tunnelfly::ground
