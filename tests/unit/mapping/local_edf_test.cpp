#include "vehicle/mapping/local_edf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/mapping/synthetic_depth.h"
#include "vehicle/mapping/mapper.h"

namespace tunnelfly::mapping {
namespace {

using testing::depth_intrinsics_320x240;
using testing::forward_camera;
using testing::render_depth;
using testing::square_tube;
using testing::yaw_pitch;

constexpr double kHalfWidth = 0.37;  // tube half-width [m]
constexpr double kVoxel = 0.05;

void fly(Mapper* mapper, const std::vector<testing::PlanePatch>& scene, const Vec3& p_world_body,
         const Quat& q_world_body) {
  mapper->insert(
      render_depth(scene, depth_intrinsics_320x240(), forward_camera(), p_world_body, q_world_body),
      p_world_body, q_world_body);
}

// A few frames looking down a square tube from its entrance, with small yaw and pitch.
Mapper observed_tube() {
  Mapper mapper{MapperConfig{}};
  const auto tube = square_tube(kHalfWidth, -1.0, 7.0);
  for (double x : {0.0, 0.3, 0.6}) {
    for (double yaw : {-0.08, 0.0, 0.08})
      fly(&mapper, tube, Vec3(x, 0.0, 0.0), yaw_pitch(yaw, yaw));
  }
  return mapper;
}

// Nearest occupied voxel centre inside the EDF window, saturated like the field.
double brute_force_distance(const Mapper& mapper, const Vec3& p) {
  const LocalEdf& edf = mapper.local_edf();
  double best = edf.max_distance();
  for (const Vec3& c : mapper.occupied_centers()) {
    if ((c.array() < edf.box_min_world().array()).any() ||
        (c.array() > edf.box_max_world().array()).any())
      continue;
    best = std::min(best, (c - p).norm());
  }
  return best;
}

TEST(LocalEdf, TubeCentreIsHalfWidthFromTheWallsWithinAVoxel) {
  const Mapper mapper = observed_tube();
  const DistanceField& field = mapper.distance_field();
  for (double x : {1.5, 2.0, 2.5, 3.0}) {
    EXPECT_NEAR(field.distance(Vec3(x, 0.0, 0.0)), kHalfWidth, kVoxel) << "x = " << x;
    EXPECT_TRUE(field.is_known(Vec3(x, 0.0, 0.0)));
  }
  // Next to a wall the distance is small.
  EXPECT_LT(field.distance(Vec3(2.0, kHalfWidth - 0.05, 0.0)), 0.06);
}

TEST(LocalEdf, GradientPointsToTheTubeCentre) {
  const Mapper mapper = observed_tube();
  const DistanceField& field = mapper.distance_field();
  const struct {
    Vec3 p, towards_centre;
  } cases[] = {{{2.0, 0.17, 0.0}, -Vec3::UnitY()},
               {{2.0, -0.17, 0.0}, Vec3::UnitY()},
               {{2.2, 0.0, 0.17}, -Vec3::UnitZ()},
               {{2.2, 0.02, -0.17}, Vec3::UnitZ()}};
  for (const auto& c : cases) {
    const Vec3 g = field.gradient(c.p);
    EXPECT_GT(g.normalized().dot(c.towards_centre), 0.9)
        << c.p.transpose() << " g " << g.transpose();
    EXPECT_NEAR(g.norm(), 1.0, 0.3);  // a distance field has unit slope
  }
}

TEST(LocalEdf, GradientIsTheDerivativeOfTheInterpolant) {
  const Mapper mapper = observed_tube();
  const DistanceField& field = mapper.distance_field();
  const double h = 1e-5;
  for (const Vec3& p :
       {Vec3(2.013, 0.161, -0.072), Vec3(1.71, -0.233, 0.118), Vec3(2.9, 0.3, 0.31)}) {
    Vec3 numeric;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = Vec3::Unit(a) * h;
      numeric[a] = (field.distance(p + e) - field.distance(p - e)) / (2 * h);
    }
    EXPECT_LT((field.gradient(p) - numeric).norm(), 1e-6) << p.transpose();
  }
}

TEST(LocalEdf, MatchesBruteForceNearestOccupiedVoxel) {
  const Mapper mapper = observed_tube();
  const LocalEdf& edf = mapper.local_edf();
  double worst = 0.0;
  int checked = 0;
  for (double x = 1.0; x < 3.5; x += 0.15)
    for (double y = -0.6; y <= 0.6; y += 0.1)
      for (double z = -0.6; z <= 0.6; z += 0.1) {
        // Snap to a voxel centre, where the interpolant equals the cell value.
        const Vec3 c =
            (mapper.occupancy().index_of(Vec3(x, y, z)).cast<double>() + Vec3::Constant(0.5)) *
            kVoxel;
        worst = std::max(worst, std::abs(edf.distance(c) - brute_force_distance(mapper, c)));
        ++checked;
      }
  EXPECT_GT(checked, 1000);
  // Brushfire propagation of nearest-obstacle pointers is quasi-Euclidean; its error stays well
  // under one voxel at these distances.
  EXPECT_LT(worst, 0.5 * kVoxel);
}

TEST(LocalEdf, UnobservedSpaceAndOutsideTheBoxAreUnknown) {
  const Mapper mapper = observed_tube();
  const DistanceField& field = mapper.distance_field();
  EXPECT_FALSE(field.is_known(Vec3(2.0, 1.0, 0.0)));   // behind the wall
  EXPECT_FALSE(field.is_known(Vec3(2.0, 0.0, -0.8)));  // below the floor
  EXPECT_FALSE(field.is_known(Vec3(9.0, 0.0, 0.0)));   // beyond the box
  EXPECT_FALSE(field.is_known(Vec3(-3.0, 0.0, 0.0)));
  // Unknown counts as free for distances: saturated far from any observed wall.
  EXPECT_NEAR(field.distance(Vec3(2.0, 1.7, 0.0)), field.max_distance(), 1e-9);
}

TEST(LocalEdf, EmptyWindowBeforeTheFirstUpdate) {
  const LocalEdf edf(LocalEdfConfig{}, kVoxel);
  EXPECT_FALSE(edf.is_known(Vec3::Zero()));
  EXPECT_DOUBLE_EQ(edf.distance(Vec3::Zero()), edf.max_distance());
  EXPECT_EQ(edf.dims(), Eigen::Vector3i(86, 86, 41));
}

TEST(LocalEdf, WindowContainsTheHeadingBoxAtAnyYaw) {
  const OccupancyMap map(OccupancyMapConfig{});
  LocalEdf edf(LocalEdfConfig{}, kVoxel);
  for (double yaw = -M_PI; yaw < M_PI; yaw += 0.3) {
    const Vec3 p(1.0, -2.0, 0.5);
    edf.update(map, {}, p, yaw_pitch(yaw));
    const Vec3 ahead(std::cos(yaw), std::sin(yaw), 0.0), left(-std::sin(yaw), std::cos(yaw), 0.0);
    for (double a : {-0.5, 3.0})
      for (double l : {-1.2, 1.2})
        for (double v : {-1.0, 1.0}) {
          const Vec3 corner = p + a * ahead + l * left + v * Vec3::UnitZ();
          EXPECT_TRUE((corner.array() >= edf.box_min_world().array() - 1e-9).all() &&
                      (corner.array() <= edf.box_max_world().array() + 1e-9).all())
              << "yaw " << yaw << " corner " << corner.transpose();
        }
  }
}

TEST(LocalEdf, ShiftedWindowEqualsAFreshlyBuiltOne) {
  // GIVEN a vehicle flying 3 m down the tube, the window re-centring on the way
  MapperConfig config;
  config.edf.recentre_threshold_m = 0.0;  // follow every voxel, so the last origins match
  Mapper mapper{config};
  const auto tube = square_tube(kHalfWidth, -1.0, 9.0);
  int shifts = 0;
  Vec3 p = Vec3::Zero();
  for (int i = 0; i <= 60; ++i) {
    p = Vec3(0.05 * i, 0.02 * std::sin(0.3 * i), 0.0);
    const Quat q = yaw_pitch(0.05 * std::sin(0.2 * i));
    shifts +=
        mapper.insert(render_depth(tube, depth_intrinsics_320x240(), forward_camera(), p, q), p, q)
            .edf.shifted;
  }
  EXPECT_GT(shifts, 10);
  // WHEN a new field is built at the last pose from the same map
  LocalEdf fresh(config.edf, kVoxel);
  const LocalEdf& incremental = mapper.local_edf();
  fresh.update(mapper.occupancy(), {}, p, yaw_pitch(0.05 * std::sin(0.2 * 60)));
  ASSERT_EQ(fresh.box_min_world(), incremental.box_min_world());
  // THEN both agree everywhere in the window (to brushfire tie-breaking)
  double worst = 0.0;
  const Vec3 lo = fresh.box_min_world(), hi = fresh.box_max_world();
  for (double x = lo.x() + 0.025; x < hi.x(); x += 0.05)
    for (double y = lo.y() + 0.025; y < hi.y(); y += 0.1)
      for (double z = lo.z() + 0.025; z < hi.z(); z += 0.1) {
        const Vec3 c(x, y, z);
        worst = std::max(worst, std::abs(fresh.distance(c) - incremental.distance(c)));
        ASSERT_EQ(fresh.is_known(c), incremental.is_known(c)) << c.transpose();
      }
  EXPECT_LT(worst, 0.25 * kVoxel);
}

TEST(LocalEdf, RemovedObstacleRaisesTheDistance) {
  MapperConfig config;
  config.filter.free_ray_leaf_m = 0.0;  // one ray per hit: the wall clears in a few frames
  config.filter.far_ray_leaf_m = 0.0;   // (the far ones too: the new wall is 3 m away)
  // Every voxel a ray touches is cleared: from one fixed pose the thin rays (the default) miss
  // the centres of a few voxels at the old wall's rim for ever, which is the ray model's business
  // (occupancy_map_test), not the EDF's.
  config.map.free_ray_radius_m = 0.0;
  Mapper mapper{config};
  const auto wall_at = [](double x) {
    return std::vector<testing::PlanePatch>{
        {Vec3::UnitX(), x, Vec3(-10, -1.0, -1.0), Vec3(10, 1.0, 1.0)}};
  };
  fly(&mapper, wall_at(2.02), Vec3::Zero(), Quat::Identity());
  const Vec3 probe(1.925, 0.025, 0.025);
  EXPECT_NEAR(mapper.distance_field().distance(probe), 0.1, 1e-9);
  for (int i = 0; i < 6; ++i) fly(&mapper, wall_at(3.02), Vec3::Zero(), Quat::Identity());
  ASSERT_FALSE(mapper.occupancy().is_occupied(Vec3(2.02, 0.0, 0.0)));
  // The nearest wall is now 1.1 m away: saturated at max_distance (1.0 m).
  EXPECT_NEAR(mapper.distance_field().distance(probe), mapper.distance_field().max_distance(),
              1e-9);
}

// With thinned free-space rays a hovering vehicle still clears a removed wall: the coarse ray
// grid changes anchor every frame, so every voxel is crossed within a few frames.
TEST(LocalEdf, ThinnedFreeRaysClearARemovedWallWhileHovering) {
  MapperConfig config;
  config.filter.free_ray_leaf_m = 0.1;
  Mapper mapper{config};
  const auto wall_at = [](double x) {
    return std::vector<testing::PlanePatch>{
        {Vec3::UnitX(), x, Vec3(-10, -1.0, -1.0), Vec3(10, 1.0, 1.0)}};
  };
  fly(&mapper, wall_at(2.02), Vec3::Zero(), Quat::Identity());
  const Vec3 probe(1.925, 0.025, 0.025);
  ASSERT_NEAR(mapper.distance_field().distance(probe), 0.1, 1e-9);
  // The old wall's voxels in a 0.6 m patch in front of the camera.
  std::vector<Vec3> old_wall;
  for (double y = -0.275; y < 0.3; y += 0.05)
    for (double z = -0.275; z < 0.3; z += 0.05) old_wall.emplace_back(2.025, y, z);
  for (const Vec3& v : old_wall) ASSERT_TRUE(mapper.occupancy().is_occupied(v)) << v.transpose();
  int frames = 0;
  const auto any_occupied = [&] {
    for (const Vec3& v : old_wall)
      if (mapper.occupancy().is_occupied(v)) return true;
    return false;
  };
  while (any_occupied() && frames < 24) {
    fly(&mapper, wall_at(3.02), Vec3::Zero(), Quat::Identity());
    ++frames;
  }
  EXPECT_FALSE(any_occupied()) << "after " << frames << " frames";
  EXPECT_GT(mapper.distance_field().distance(probe), 0.25);
}

// GIVEN a wall facing the camera WHEN it is 1 m away THEN every free ray is cast with or without
// the far-ray grid; WHEN it is 3 m away THEN the 0.1 m grid casts far fewer (but still many) rays.
TEST(Mapper, FarRayGridThinsOnlyTheRaysBeyondItsRange) {
  const auto rays_to_wall = [](double x_wall, double far_leaf_m) {
    MapperConfig config;
    config.filter.far_ray_leaf_m = far_leaf_m;
    Mapper mapper{config};
    const std::vector<testing::PlanePatch> wall{
        {Vec3::UnitX(), x_wall, Vec3(-10, -3.0, -3.0), Vec3(10, 3.0, 3.0)}};
    const DepthFrame frame = render_depth(wall, depth_intrinsics_320x240(), forward_camera(),
                                          Vec3::Zero(), Quat::Identity());
    return mapper.insert(frame, Vec3::Zero(), Quat::Identity()).rays;
  };
  EXPECT_EQ(rays_to_wall(1.0, 0.1), rays_to_wall(1.0, 0.0));
  const std::size_t all = rays_to_wall(2.9, 0.0), thinned = rays_to_wall(2.9, 0.1);
  EXPECT_LT(thinned, all / 2);
  EXPECT_GT(thinned, all / 8);
}

// A body moving at 1 m/s along x: the keyframe gate passes every slot.
bool due_moving(Mapper& mapper, double t_s) {
  return mapper.frame_due(t_s, Vec3(t_s, 0.0, 0.0), Quat::Identity());
}

TEST(Mapper, FrameDueKeepsTheConfiguredRateOnAFixedGrid) {
  MapperConfig config;
  config.rate_hz = 15.0;
  Mapper mapper{config};
  int due = 0;
  for (int i = 0; i < 300; ++i) due += due_moving(mapper, i / 30.0);  // 10 s of 30 Hz frames
  EXPECT_EQ(due, 150);
  MapperConfig every_frame;
  every_frame.rate_hz = 30.0;  // the camera's own rate: every frame
  Mapper every{every_frame};
  for (int i = 0; i < 30; ++i) EXPECT_TRUE(due_moving(every, i / 30.0)) << i;
  config.rate_hz = 0.0;
  EXPECT_THROW(Mapper{config}, std::invalid_argument);
  MapperConfig negative;
  negative.keyframe.min_travel_m = -0.1;
  EXPECT_THROW(Mapper{negative}, std::invalid_argument);
}

// GIVEN the default gate (2 cm, 2 deg, 0.2 s) WHEN the body hovers, creeps, turns or moves THEN
// only the frames that see something new pass, and a still body still gets a frame every 0.2 s.
TEST(Mapper, KeyframeGateSkipsFramesThatRepeatTheScene) {
  MapperConfig every_slot;
  every_slot.rate_hz = 30.0;  // the camera's rate, so only the gate drops frames
  Mapper hover{every_slot};
  int due = 0;
  for (int i = 0; i < 30; ++i) due += hover.frame_due(i / 30.0, Vec3::Zero(), Quat::Identity());
  EXPECT_EQ(due, 5) << "1 s of hover at 30 Hz: the first frame, then one per 0.2 s";

  Mapper creep{every_slot};
  due = 0;  // 0.32 m/s: 1.05 cm per frame, so every other frame reaches the 2 cm travel
  for (int i = 0; i < 30; ++i) {
    due += creep.frame_due(i / 30.0, Vec3(0.0105 * i, 0, 0), Quat::Identity());
  }
  EXPECT_EQ(due, 15);

  Mapper turn{every_slot};
  due = 0;  // 75 deg/s yaw in place: 2.5 deg per frame passes every frame
  for (int i = 0; i < 30; ++i) {
    const Quat q(Eigen::AngleAxisd(i * 2.5 * M_PI / 180.0, Vec3::UnitZ()));
    due += turn.frame_due(i / 30.0, Vec3::Zero(), q);
  }
  EXPECT_EQ(due, 30);

  MapperConfig off = every_slot;
  off.keyframe.min_travel_m = 0.0;  // gate off: every rate slot
  Mapper ungated{off};
  due = 0;
  for (int i = 0; i < 30; ++i) due += ungated.frame_due(i / 30.0, Vec3::Zero(), Quat::Identity());
  EXPECT_EQ(due, 30);
}

TEST(LocalEdf, RejectsMaxDistanceBeyondTheOffsetRange) {
  LocalEdfConfig config;
  config.max_distance_m = 6.0;  // 120 voxels at 0.05 m
  EXPECT_THROW(LocalEdf(config, kVoxel), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::mapping
