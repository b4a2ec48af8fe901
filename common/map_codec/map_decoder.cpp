#include "common/map_codec/map_decoder.h"

#include <octomap/OcTree.h>

#include <cmath>

#include "common/map_codec/octree_bytes.h"
#include "common/map_codec/voxels.h"

namespace tunnelfly::map_codec {
namespace {

constexpr int kKeyOffset = 32768;

std::string seq(std::uint64_t s) { return std::to_string(s); }

bool same_resolution(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

ApplyResult corrupt(const MapUpdate& u, const std::string& why) {
  return {ApplyStatus::kCorrupt, "map update " + seq(u.sequence) + ": " + why};
}

// Every leaf block of the region tree must lie in the update's box (half a voxel of slack).
bool leaves_inside_box(const octomap::OcTree& region, const MapUpdate& u) {
  const double r = u.resolution_m;
  const unsigned max_depth = region.getTreeDepth();
  for (auto it = region.begin_leafs(), end = region.end_leafs(); it != end; ++it) {
    const int span = 1 << (max_depth - it.getDepth());
    const octomap::OcTreeKey first = it.getIndexKey();
    for (int a = 0; a < 3; ++a) {
      const double lo = (first[a] - kKeyOffset) * r, hi = lo + span * r;
      if (lo < u.box_min[a] - 0.5 * r || hi > u.box_max[a] + 0.5 * r) return false;
    }
  }
  return true;
}

// Writes each region leaf (expanded to full-resolution voxels) into the target at the target's
// clamping values, which is what a full snapshot of the same state would decode to.
void overwrite_from(const octomap::OcTree& region, octomap::OcTree* target) {
  const unsigned max_depth = region.getTreeDepth();
  const float occupied = target->getClampingThresMaxLog();
  const float free = target->getClampingThresMinLog();
  for (auto it = region.begin_leafs(), end = region.end_leafs(); it != end; ++it) {
    const float value = region.isNodeOccupied(*it) ? occupied : free;
    const int span = 1 << (max_depth - it.getDepth());
    const octomap::OcTreeKey first = it.getIndexKey();
    for (int dx = 0; dx < span; ++dx)
      for (int dy = 0; dy < span; ++dy)
        for (int dz = 0; dz < span; ++dz) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(first[0] + dx),
                                       static_cast<octomap::key_type>(first[1] + dy),
                                       static_cast<octomap::key_type>(first[2] + dz));
          target->setNodeValue(key, value, /*lazy_eval=*/true);
        }
  }
  target->updateInnerOccupancy();
}

}  // namespace

MapDecoder::MapDecoder() = default;
MapDecoder::~MapDecoder() = default;
MapDecoder::MapDecoder(MapDecoder&&) noexcept = default;
MapDecoder& MapDecoder::operator=(MapDecoder&&) noexcept = default;

bool MapDecoder::has_map() const { return tree_ != nullptr; }

ApplyResult MapDecoder::apply(const MapUpdate& update) {
  if (!(update.resolution_m > 0.0) || !std::isfinite(update.resolution_m)) {
    return corrupt(update, "resolution_m = " + std::to_string(update.resolution_m) + " <= 0");
  }
  return update.full ? apply_full(update) : apply_region(update);
}

ApplyResult MapDecoder::apply_full(const MapUpdate& update) {
  if (has_map() && update.sequence <= last_sequence_) {
    return {ApplyStatus::kStale, "full snapshot " + seq(update.sequence) +
                                     " is not newer than applied " + seq(last_sequence_)};
  }
  std::string error;
  std::unique_ptr<octomap::OcTree> tree = decompress_tree(update.zstd_bytes, &error);
  if (!tree) return corrupt(update, error);
  if (!same_resolution(tree->getResolution(), update.resolution_m)) {
    return corrupt(update, "tree resolution " + std::to_string(tree->getResolution()) +
                               " != resolution_m " + std::to_string(update.resolution_m));
  }
  const std::uint64_t occupied = expanded_voxel_count(*tree, true);
  if (occupied > kMaxOccupiedVoxels) {
    return corrupt(update, std::to_string(occupied) + " occupied voxels, limit " +
                               std::to_string(kMaxOccupiedVoxels));
  }
  tree_ = std::move(tree);
  last_sequence_ = update.sequence;
  need_full_ = false;
  occupied_bound_ = occupied;
  return {ApplyStatus::kApplied, "full snapshot " + seq(update.sequence)};
}

ApplyResult MapDecoder::apply_region(const MapUpdate& update) {
  if (!has_map() || need_full_) {
    return {ApplyStatus::kNeedFullSnapshot,
            "region update " + seq(update.sequence) + " ignored: waiting for a full snapshot"};
  }
  if (update.sequence <= last_sequence_) {
    return {ApplyStatus::kStale, "region update " + seq(update.sequence) +
                                     " is not newer than applied " + seq(last_sequence_)};
  }
  if (update.sequence != last_sequence_ + 1) {
    need_full_ = true;
    return {ApplyStatus::kNeedFullSnapshot, "region update " + seq(update.sequence) + " after " +
                                                seq(last_sequence_) +
                                                ": updates were lost, need a full snapshot"};
  }
  if (!same_resolution(tree_->getResolution(), update.resolution_m)) {
    need_full_ = true;
    return corrupt(update, "resolution_m " + std::to_string(update.resolution_m) +
                               " != map resolution " + std::to_string(tree_->getResolution()));
  }
  std::string error;
  std::unique_ptr<octomap::OcTree> region = decompress_tree(update.zstd_bytes, &error);
  if (!region || !leaves_inside_box(*region, update)) {
    need_full_ = true;  // this update's changes are lost
    return corrupt(update, region ? "region leaves lie outside box_min/box_max" : error);
  }
  std::uint64_t occupied = 0;
  if (auto refused = check_limits(*region, update, &occupied)) {
    need_full_ = true;  // this update's changes are lost
    return *refused;
  }
  overwrite_from(*region, tree_.get());
  occupied_bound_ += occupied;
  last_sequence_ = update.sequence;
  return {ApplyStatus::kApplied, "region update " + seq(update.sequence)};
}

// Refuses a region that would take the expansion past the limits (nullopt: fine, *occupied set).
// A region too large is corrupt; a map grown past the bound by many regions waits for the
// vehicle's next full snapshot, whose count is exact.
std::optional<ApplyResult> MapDecoder::check_limits(const octomap::OcTree& region,
                                                    const MapUpdate& update,
                                                    std::uint64_t* occupied) const {
  const std::uint64_t all = expanded_voxel_count(region, false);
  if (all > kMaxRegionVoxels) {
    return corrupt(update, "region covers " + std::to_string(all) + " voxels, limit " +
                               std::to_string(kMaxRegionVoxels));
  }
  *occupied = expanded_voxel_count(region, true);
  if (occupied_bound_ + *occupied <= kMaxOccupiedVoxels) return std::nullopt;
  return ApplyResult{ApplyStatus::kNeedFullSnapshot,
                     "region update " + seq(update.sequence) + " could take the map past " +
                         std::to_string(kMaxOccupiedVoxels) + " occupied voxels"};
}

VoxelCloud MapDecoder::occupied_voxels() const {
  if (!tree_) return {};
  return map_codec::occupied_voxels(*tree_);
}

}  // namespace tunnelfly::map_codec
