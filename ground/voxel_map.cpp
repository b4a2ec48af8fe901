#include "ground/voxel_map.h"

#include <cmath>

namespace tunnelfly::ground {
namespace {

// OctoMap's centres sit at (cell + 0.5) * edge, so floor finds the cell without rounding doubt.
Cell cell_of(const Vec3& centre, double voxel_size_m) {
  const auto at = [&](int a) { return static_cast<int32_t>(std::floor(centre[a] / voxel_size_m)); };
  return {at(0), at(1), at(2)};
}

// 21 bits per axis: +-2^20 cells, more than OctoMap's 16-bit keys reach.
int64_t key_of(const Cell& c) {
  const auto bits = [](int32_t i) { return static_cast<int64_t>(i) & ((int64_t{1} << 21) - 1); };
  return (bits(c[0]) << 42) | (bits(c[1]) << 21) | bits(c[2]);
}

}  // namespace

MapFrame VoxelMap::update(uint64_t sequence, double voxel_size_m,
                          const std::vector<Vec3>& centres) {
  MapFrame frame;
  frame.sequence = sequence;
  frame.voxel_size_m = static_cast<float>(voxel_size_m);
  const bool resized = voxel_size_m != voxel_size_m_;
  frame.kind = resized ? MapFrameKind::kFull : MapFrameKind::kDelta;
  if (resized) cells_.clear();
  voxel_size_m_ = voxel_size_m;
  sequence_ = sequence;

  std::unordered_map<int64_t, Cell> next;
  next.reserve(centres.size());
  for (const Vec3& p : centres) {
    const Cell c = cell_of(p, voxel_size_m);
    const int64_t key = key_of(c);
    if (!next.emplace(key, c).second) continue;
    if (!cells_.count(key)) frame.added.push_back(c);
  }
  for (const auto& [key, c] : cells_) {
    if (!next.count(key)) frame.removed.push_back(c);
  }
  cells_ = std::move(next);
  return frame;
}

MapFrame VoxelMap::full_frame() const {
  MapFrame frame;
  frame.kind = MapFrameKind::kFull;
  frame.sequence = sequence_;
  frame.voxel_size_m = static_cast<float>(voxel_size_m_);
  frame.added.reserve(cells_.size());
  for (const auto& [key, c] : cells_) frame.added.push_back(c);
  return frame;
}

void VoxelMap::clear() { *this = VoxelMap(); }

}  // namespace tunnelfly::ground
