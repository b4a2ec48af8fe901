#include "vehicle/mapping/occupancy_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "vehicle/mapping/flat_key_set.h"

namespace tunnelfly::mapping {
namespace {

// A 1 m x 1 m wall patch at x = 2.0 m sampled every 2 cm, seen from the origin.
std::vector<Vec3> wall_points(double x) {
  std::vector<Vec3> points;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j) points.emplace_back(x, 0.02 * i, 0.02 * j);
  return points;
}

TEST(OccupancyMap, RayCastingMarksEndpointsOccupiedAndRaysFree) {
  OccupancyMap map(OccupancyMapConfig{});
  const std::vector<VoxelChange> changes = map.insert(Vec3::Zero(), wall_points(2.02));
  EXPECT_FALSE(changes.empty());
  EXPECT_EQ(map.state_at(Vec3(2.02, 0.01, 0.01)), VoxelState::kOccupied);
  EXPECT_EQ(map.state_at(Vec3(1.0, 0.01, 0.01)), VoxelState::kFree);
  EXPECT_EQ(map.state_at(Vec3(0.3, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_EQ(map.state_at(Vec3(2.5, 0.0, 0.0)), VoxelState::kUnknown);  // behind the wall
  EXPECT_EQ(map.state_at(Vec3(0.0, 3.0, 0.0)), VoxelState::kUnknown);  // never observed
  EXPECT_TRUE(map.is_occupied(Vec3(2.02, 0.1, -0.1)));
  EXPECT_FALSE(map.is_known(Vec3(-1.0, 0.0, 0.0)));
  // Every reported change agrees with the map.
  for (const VoxelChange& c : changes) EXPECT_EQ(map.state(c.index), c.state);
}

TEST(OccupancyMap, RaysBeyondMaxRangeOnlyClearSpace) {
  OccupancyMapConfig config;
  config.max_insert_range_m = 1.5;
  OccupancyMap map(config);
  map.insert(Vec3::Zero(), wall_points(2.02));
  EXPECT_EQ(map.state_at(Vec3(2.02, 0.01, 0.01)), VoxelState::kUnknown);
  EXPECT_EQ(map.state_at(Vec3(1.2, 0.01, 0.01)), VoxelState::kFree);
  EXPECT_EQ(map.state_at(Vec3(1.7, 0.01, 0.01)), VoxelState::kUnknown);
  EXPECT_TRUE(map.occupied_centers().empty());
}

TEST(OccupancyMap, RepeatedInsertReportsNoNewChangesAndEmptyInsertNothing) {
  OccupancyMap map(OccupancyMapConfig{});
  EXPECT_TRUE(map.insert(Vec3::Zero(), {}).empty());
  map.insert(Vec3::Zero(), wall_points(2.02));
  EXPECT_TRUE(map.insert(Vec3::Zero(), wall_points(2.02)).empty());
}

TEST(OccupancyMap, RemovedWallFlipsToFreeAfterEnoughMisses) {
  OccupancyMap map(OccupancyMapConfig{});
  map.insert(Vec3::Zero(), wall_points(2.02));
  ASSERT_TRUE(map.is_occupied(Vec3(2.02, 0.01, 0.01)));
  bool flipped = false;
  for (int i = 0; i < 6 && !flipped; ++i) {
    for (const VoxelChange& c : map.insert(Vec3::Zero(), wall_points(3.02))) {
      if (c.index == map.index_of(Vec3(2.02, 0.01, 0.01)) && c.state == VoxelState::kFree)
        flipped = true;
    }
  }
  EXPECT_TRUE(flipped);
  EXPECT_EQ(map.state_at(Vec3(2.02, 0.01, 0.01)), VoxelState::kFree);
}

TEST(OccupancyMap, OccupiedCentersAreVoxelCentresOfTheWall) {
  OccupancyMap map(OccupancyMapConfig{});
  map.insert(Vec3::Zero(), wall_points(2.02));
  const std::vector<Vec3> centers = map.occupied_centers();
  ASSERT_FALSE(centers.empty());
  for (const Vec3& c : centers) {
    EXPECT_NEAR(c.x(), 2.025, 1e-9);
    EXPECT_TRUE(map.is_occupied(c));
  }
}

TEST(OccupancyMap, TransportChangesAccumulateUntilTaken) {
  OccupancyMap map(OccupancyMapConfig{});
  const auto first = map.insert(Vec3::Zero(), wall_points(2.02));
  const auto taken = map.take_changes_since_last_take();
  EXPECT_EQ(taken.size(), first.size());
  EXPECT_TRUE(map.take_changes_since_last_take().empty());
}

TEST(OccupancyMap, ForEachKnownVisitsExactlyTheKnownVoxelsOfTheBox) {
  OccupancyMap map(OccupancyMapConfig{});
  // Repeated scans clamp the free space, so OctoMap prunes it into larger blocks.
  for (int i = 0; i < 8; ++i) map.insert(Vec3::Zero(), wall_points(2.02));
  ASSERT_LT(map.num_leaves(), 20000u);
  const VoxelIndex lo(-5, -13, -9), hi(45, 11, 7);  // cuts through pruned blocks
  std::map<std::tuple<int, int, int>, VoxelState> visited;
  map.for_each_known(lo, hi, [&](const VoxelIndex& i, VoxelState s) {
    EXPECT_TRUE(visited.emplace(std::make_tuple(i.x(), i.y(), i.z()), s).second) << "twice";
  });
  std::size_t known = 0;
  VoxelIndex i;
  for (i.x() = lo.x(); i.x() <= hi.x(); ++i.x())
    for (i.y() = lo.y(); i.y() <= hi.y(); ++i.y())
      for (i.z() = lo.z(); i.z() <= hi.z(); ++i.z()) {
        const VoxelState s = map.state(i);
        if (s == VoxelState::kUnknown) continue;
        ++known;
        const auto it = visited.find(std::make_tuple(i.x(), i.y(), i.z()));
        ASSERT_NE(it, visited.end()) << i.transpose();
        EXPECT_EQ(it->second, s) << i.transpose();
      }
  EXPECT_GT(known, 1000u);
  EXPECT_EQ(visited.size(), known);  // nothing outside the box or unknown
}

TEST(OccupancyMap, InsertScanMarksHitsWithoutTheirOwnRays) {
  OccupancyMapConfig supercover;
  supercover.free_ray_radius_m = 0.0;  // every voxel the ray touches, to count them exactly
  OccupancyMap map(supercover);
  // One free ray along the axis, hits on the whole wall patch.
  map.insert_scan(Vec3::Zero(), wall_points(2.02), {Vec3(2.02, 0.01, 0.01)});
  EXPECT_TRUE(map.is_occupied(Vec3(2.02, 0.3, 0.3)));
  EXPECT_EQ(map.state_at(Vec3(1.0, 0.01, 0.01)), VoxelState::kFree);
  EXPECT_EQ(map.state_at(Vec3(1.0, 0.15, 0.15)), VoxelState::kUnknown);  // no ray went there
  EXPECT_EQ(map.last_insert_stats().rays, 1u);
  EXPECT_EQ(map.last_insert_stats().free_voxels, 40u);  // 2.0 m of 0.05 m voxels
}

// GIVEN a wall whose surface voxels were hit (surface at y = 0.29 m in the voxel row y 0.25-0.30)
// WHEN a ray grazes that row through its free corner, far from the voxel centres, frame after
// frame (as rays past the inner corner of a bend graze the inner wall) THEN the thin ray (default)
// leaves the wall alone, the supercover ray (free_ray_radius_m = 0) erodes it; a ray through the
// voxel centres clears it with either.
TEST(OccupancyMap, ThinRaysDoNotErodeAWallTheyGraze) {
  const auto wall_after_grazing = [](double radius_m, const Vec3& ray_origin) {
    OccupancyMapConfig config;
    config.free_ray_radius_m = radius_m;
    OccupancyMap map(config);
    std::vector<Vec3> hits;
    for (double x = 0.5; x <= 2.0; x += 0.02) hits.emplace_back(x, 0.29, 0.01);
    for (int i = 0; i < 3; ++i) map.insert_scan(Vec3(0.0, 0.0, 0.01), hits, {});
    const Vec3 end = ray_origin + Vec3(2.5, 0.0, 0.0);
    for (int i = 0; i < 12; ++i) map.insert_scan(ray_origin, {}, {end});
    int occupied = 0;
    for (double x = 0.525; x < 2.0; x += 0.05) occupied += map.is_occupied(Vec3(x, 0.275, 0.025));
    return occupied;
  };
  const Vec3 grazing(0.0, 0.251, 0.001);  // 3.4 cm from the voxel centres (y 0.275, z 0.025)
  const Vec3 centred(0.0, 0.275, 0.025);
  EXPECT_EQ(wall_after_grazing(0.025, grazing), 30);
  EXPECT_EQ(wall_after_grazing(0.0, grazing), 0);
  EXPECT_EQ(wall_after_grazing(0.025, centred), 0);
}

// Misses on voxels at the lower clamping bound are skipped through a cache; a hit must take the
// voxel out of it so that later misses count again. Log-odds (OctoMap defaults): clamp -1.99,
// hit +0.85, miss -0.41.
TEST(OccupancyMap, ClampedVoxelsFollowTheLogOddsAfterHits) {
  OccupancyMap map(OccupancyMapConfig{});
  const Vec3 v(2.02, 0.01, 0.01);
  for (int i = 0; i < 10; ++i) map.insert(Vec3::Zero(), wall_points(3.02));  // clamped free
  ASSERT_EQ(map.state_at(v), VoxelState::kFree);
  map.insert(Vec3::Zero(), wall_points(2.02));  // -1.14
  map.insert(Vec3::Zero(), wall_points(2.02));  // -0.30
  EXPECT_EQ(map.state_at(v), VoxelState::kFree);
  map.insert(Vec3::Zero(), wall_points(2.02));  // +0.55
  EXPECT_EQ(map.state_at(v), VoxelState::kOccupied);
  map.insert(Vec3::Zero(), wall_points(3.02));  // +0.14
  EXPECT_EQ(map.state_at(v), VoxelState::kOccupied);
  map.insert(Vec3::Zero(), wall_points(3.02));  // -0.26
  EXPECT_EQ(map.state_at(v), VoxelState::kFree);
}

TEST(FlatKeySet, InsertsOnceKeepsOrderAndClearsForReuse) {
  FlatKeySet set(4);
  for (std::uint64_t k = 0; k < 5000; ++k) EXPECT_TRUE(set.insert(k * 7919));
  EXPECT_FALSE(set.insert(7919));
  EXPECT_EQ(set.size(), 5000u);
  EXPECT_EQ(set.keys()[3], 3u * 7919);
  EXPECT_TRUE(set.contains(4999u * 7919));
  EXPECT_FALSE(set.contains(1));
  set.clear();
  EXPECT_TRUE(set.empty());
  EXPECT_FALSE(set.contains(7919));
  for (int pass = 0; pass < 3; ++pass) {  // a few keys after a large set: per-key clearing
    EXPECT_TRUE(set.insert(42));
    EXPECT_TRUE(set.contains(42));
    set.clear();
    EXPECT_FALSE(set.contains(42));
  }
}

TEST(OccupancyMap, RejectsInconsistentConfig) {
  OccupancyMapConfig config;
  config.clamp_min = 0.9;
  config.clamp_max = 0.8;
  try {
    OccupancyMap map(config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("clamp_min"), std::string::npos);
  }
  config = {};
  config.bound_half_extent_m = 5000.0;  // beyond the 16-bit key range at 0.05 m
  EXPECT_THROW(OccupancyMap{config}, std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::mapping
