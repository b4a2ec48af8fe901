#pragma once
// What the browsers hold of the vehicle map: the set of occupied grid cells last sent. Given the
// decoder's current voxels, produces the delta frame (added, removed) that brings a browser from
// the previous set to the new one, and the full frame a newly connected browser starts from.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "common/math/types.h"
#include "ground/map_frame.h"

namespace tunnelfly::ground {

class VoxelMap {
 public:
  // Replaces the set with the cells of `centres` (voxels of edge voxel_size_m) and returns the
  // change as a delta frame (a full frame when the voxel size changed: "replace all").
  MapFrame update(uint64_t sequence, double voxel_size_m, const std::vector<Vec3>& centres);
  MapFrame full_frame() const;
  void clear();

  std::size_t voxel_count() const { return cells_.size(); }
  uint64_t sequence() const { return sequence_; }
  double voxel_size_m() const { return voxel_size_m_; }

 private:
  std::unordered_map<int64_t, Cell> cells_;  // by packed key
  double voxel_size_m_ = 0.0;
  uint64_t sequence_ = 0;
};

}  // namespace tunnelfly::ground
