#include "ground/voxel_map.h"

#include <algorithm>
#include <cmath>

namespace tunnelfly::ground {
namespace {

using Centre = std::array<float, 3>;

void grow(const Centre& c, Centre* lo, Centre* hi) {
  for (int i = 0; i < 3; ++i) {
    (*lo)[i] = std::min((*lo)[i], c[i]);
    (*hi)[i] = std::max((*hi)[i], c[i]);
  }
}

void append(const Centre& c, std::vector<float>* out) {
  out->insert(out->end(), c.begin(), c.end());
}

// Bounds of the voxels in a frame (zero box when it carries none).
void set_bounds(MapFrame* frame) {
  Centre lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const std::vector<float>* v : {&frame->added_xyz, &frame->removed_xyz}) {
    for (std::size_t i = 0; i + 2 < v->size(); i += 3)
      grow({(*v)[i], (*v)[i + 1], (*v)[i + 2]}, &lo, &hi);
  }
  if (lo[0] <= hi[0]) {
    frame->box_min = lo;
    frame->box_max = hi;
  }
}

}  // namespace

int64_t VoxelMap::key_of(const Centre& c) const {
  // 21 bits of voxel index per axis: +-2^20 voxels, +-42 km at 0.04 m.
  auto index = [&](float x) {
    return static_cast<int64_t>(std::floor(x / voxel_size_m_)) & ((int64_t{1} << 21) - 1);
  };
  return (index(c[0]) << 42) | (index(c[1]) << 21) | index(c[2]);
}

MapFrame VoxelMap::update(uint64_t sequence, double voxel_size_m,
                          const std::vector<Vec3>& centres) {
  MapFrame frame;
  frame.sequence = sequence;
  frame.voxel_size_m = static_cast<float>(voxel_size_m);
  const bool resized = voxel_size_m != voxel_size_m_;
  frame.kind = resized ? MapFrameKind::kFull : MapFrameKind::kDelta;
  if (resized) voxels_.clear();
  voxel_size_m_ = voxel_size_m;
  sequence_ = sequence;

  std::unordered_map<int64_t, Centre> next;
  next.reserve(centres.size());
  for (const Vec3& p : centres) {
    const Centre c{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    const int64_t key = key_of(c);
    if (!next.emplace(key, c).second) continue;
    if (!voxels_.count(key)) append(c, &frame.added_xyz);
  }
  for (const auto& [key, c] : voxels_) {
    if (!next.count(key)) append(c, &frame.removed_xyz);
  }
  voxels_ = std::move(next);
  set_bounds(&frame);
  return frame;
}

MapFrame VoxelMap::full_frame() const {
  MapFrame frame;
  frame.kind = MapFrameKind::kFull;
  frame.sequence = sequence_;
  frame.voxel_size_m = static_cast<float>(voxel_size_m_);
  frame.added_xyz.reserve(voxels_.size() * 3);
  for (const auto& [key, c] : voxels_) append(c, &frame.added_xyz);
  set_bounds(&frame);
  return frame;
}

void VoxelMap::clear() { *this = VoxelMap(); }

}  // namespace tunnelfly::ground
