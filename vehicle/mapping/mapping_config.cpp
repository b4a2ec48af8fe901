#include "vehicle/mapping/mapping_config.h"

#include <stdexcept>
#include <string>

#include "common/text/number_format.h"
namespace tunnelfly::mapping {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string num(double v) { return text::format_number("%f", v); }  // as std::to_string

void declare_far_rays(ParamSet& params, CloudFilterConfig& config) {
  params.add(
      &config.far_ray_leaf_m,
      {"mapping.filter.far_ray_leaf_m", 0.0, 0.5, "m",
       "> 0: free-space rays to endpoints farther than far_ray_range_m go to a VoxelGrid of "
       "them at this leaf (moving anchor); nearer ones are all cast. Far endpoints are dense "
       "in angle (rays out of a tunnel exit or down its axis cast ~500k voxel steps a "
       "frame); 0.1 m casts ~40% fewer steps and keeps every near-wall miss."});
  params.add(&config.far_ray_range_m,
             {"mapping.filter.far_ray_range_m", 0.1, 20.0, "m",
              "Range from the sensor beyond which far_ray_leaf_m applies: 1.5 m is past the walls "
              "of a 0.6-0.9 m tunnel in the camera's 70 deg field of view (0.45 m off-axis at the "
              "image edge 0.6 m ahead)."});
}

}  // namespace

void declare_params(ParamSet& params, DepthToCloudConfig& config) {
  params.add(&config.min_depth_m,
             {"mapping.cloud.min_depth_m", 0.0, 5.0, "m",
              "Depth below this is invalid; 0.25 m is the L515 minimum range (paper)."});
  params.add(&config.max_depth_m,
             {"mapping.cloud.max_depth_m", 0.5, 20.0, "m",
              "Depth above this is invalid; ~9 m is the L515 usable range indoors."});
  params.add_int(&config.pixel_stride,
                 {"mapping.cloud.pixel_stride", 1, 16, "px",
                  "Use every n-th pixel in u and v; 2 keeps ~1 point per 0.05 m voxel at 1 m on a "
                  "320x240 image and quarters the lifting and filter cost."});
  params.add(&config.no_return_clear_m,
             {"mapping.cloud.no_return_clear_m", 0.0, 20.0, "m",
              "Pixels with no return (0, NaN, inf, beyond max depth) clear space this far along "
              "their ray: down a straight tunnel the rays near the axis hit nothing within range, "
              "and without this the centre line ahead stays unknown. 0 disables. Risk: a surface "
              "that returns nothing is carved as free; 3 m covers the EDF box ahead."});
}

void declare_params(ParamSet& params, CloudFilterConfig& config) {
  params.add(
      &config.voxel_leaf_m,
      {"mapping.filter.voxel_leaf_m", 0.005, 0.5, "m",
       "PCL VoxelGrid leaf; equal to the map resolution so each ray ends in its own voxel."});
  params.add_int(&config.outlier_filter,
                 {"mapping.filter.outlier_filter", 0, 3, "1",
                  "0 none, 1 PCL RadiusOutlierRemoval, 2 PCL StatisticalOutlierRemoval, 3 the "
                  "radius filter's decision computed on a cell index (equal to 1, tested); 3 is "
                  "the default: PCL's per-point FLANN query cost ~4 ms a frame (bench_mapping)."});
  params.add(
      &config.radius_m,
      {"mapping.filter.radius_m", 0.01, 1.0, "m",
       "Radius filter search radius: ~2.4 voxels, so a wall voxel sees its wall neighbours."});
  params.add_int(
      &config.radius_min_neighbors,
      {"mapping.filter.radius_min_neighbors", 1, 50, "1",
       "Radius filter: points with fewer neighbours are dropped (isolated flying pixels)."});
  params.add_int(&config.statistical_mean_k,
                 {"mapping.filter.statistical_mean_k", 2, 100, "1",
                  "Statistical filter: neighbours used for each point's mean distance."});
  params.add(&config.statistical_stddev,
             {"mapping.filter.statistical_stddev", 0.1, 10.0, "1",
              "Statistical filter: points beyond mean + this many std devs are dropped."});
  params.add(&config.free_ray_leaf_m,
             {"mapping.filter.free_ray_leaf_m", 0.0, 0.5, "m",
              "> 0: free-space rays are cast to a VoxelGrid of hits and no-return endpoints at "
              "this leaf (every hit still updates as occupied; the grid anchor moves every "
              "frame). 0.1 m cuts ray steps ~3x, but near-wall misses become rarer and the "
              "straight-tunnel closed loop flew with 2.7x the lateral RMSE (0.043 vs 0.016 m), "
              "so the default 0 casts one ray per filtered hit."});
  declare_far_rays(params, config);
}

void declare_params(ParamSet& params, OccupancyMapConfig& config) {
  params.add(&config.resolution_m,
             {"mapping.map.resolution_m", 0.01, 0.5, "m",
              "OctoMap leaf size; the follow-up system uses 0.04 m, 0.05 m keeps the EDF box "
              "within the per-frame budget."});
  params.add(&config.prob_hit, {"mapping.map.prob_hit", 0.5, 0.99, "1",
                                "Occupancy probability of a ray endpoint (OctoMap default)."});
  params.add(&config.prob_miss, {"mapping.map.prob_miss", 0.01, 0.5, "1",
                                 "Occupancy probability of a traversed voxel (OctoMap default)."});
  params.add(&config.clamp_min, {"mapping.map.clamp_min", 0.001, 0.5, "1",
                                 "Lower clamping probability (OctoMap default 0.1192)."});
  params.add(&config.clamp_max, {"mapping.map.clamp_max", 0.5, 0.999, "1",
                                 "Upper clamping probability (OctoMap default 0.971)."});
  params.add(&config.occupancy_threshold, {"mapping.map.occupancy_threshold", 0.1, 0.9, "1",
                                           "A voxel above this probability is occupied."});
  params.add(&config.max_insert_range_m,
             {"mapping.map.max_insert_range_m", 0.5, 20.0, "m",
              "Rays are cast at most this far: the EDF box reaches 3 m ahead and the planner "
              "~2 m; ray cost grows with length (open air: ~15% fewer distinct voxels than 4 m); "
              "longer returns only clear space up to this range."});
  params.add(&config.free_ray_radius_m,
             {"mapping.map.free_ray_radius_m", 0.0, 1.0, "m",
              "> 0: a free-space ray clears only the voxels it traverses whose centre lies within "
              "this distance of the ray (a thin ray); 0: every voxel it touches (OctoMap). See "
              "docs/perception.md: rays grazing a convex wall (the inner wall of a bend, seen "
              "past the corner) touch its surface voxels every frame and erode it."});
  params.add(&config.bound_half_extent_m,
             {"mapping.map.bound_half_extent_m", 1.0, 1000.0, "m",
              "The map only grows within this half-extent around the world origin."});
}

void declare_params(ParamSet& params, LocalEdfConfig& config) {
  params.add(&config.ahead_m, {"mapping.edf.ahead_m", 0.5, 10.0, "m",
                               "Heading box reach ahead; ~3.0 m in the follow-up system."});
  params.add(&config.behind_m, {"mapping.edf.behind_m", 0.0, 5.0, "m",
                                "Heading box reach behind; 0.5 m in the follow-up system."});
  params.add(&config.lateral_m, {"mapping.edf.lateral_m", 0.2, 5.0, "m",
                                 "Heading box half-width; 1.2 m in the follow-up system."});
  params.add(&config.vertical_m,
             {"mapping.edf.vertical_m", 0.2, 5.0, "m", "Box half-height around the vehicle."});
  params.add(&config.max_distance_m,
             {"mapping.edf.max_distance_m", 0.1, 4.0, "m",
              "Distances saturate here; twice the widest tunnel half-width of interest (0.5 m)."});
  params.add(&config.recentre_threshold_m,
             {"mapping.edf.recentre_threshold_m", 0.0, 1.0, "m",
              "The window shifts once its ideal origin moved this far, batching slab loads."});
}

void declare_params(ParamSet& params, KeyframeGateConfig& config) {
  params.add(&config.min_travel_m,
             {"mapping.keyframe.min_travel_m", 0.0, 1.0, "m",
              "A frame is inserted once the estimated body moved this far since the last one "
              "(~0.4 voxel). At 30 Hz every frame passes from 0.6 m/s up; hovering frames that "
              "only repeat the scene are skipped (they cost ~13 ms of CPU each). 0: no gate."});
  params.add(&config.min_rotation_rad,
             {"mapping.keyframe.min_rotation_rad", 0.0, 1.0, "rad",
              "... or turned this far (2 deg: a wall point 1 m away moves ~0.7 voxel in the "
              "image)."});
  params.add(&config.max_interval_s,
             {"mapping.keyframe.max_interval_s", 0.0, 5.0, "s",
              "... or this long passed: a still vehicle keeps refining the occupancy odds at 5 Hz "
              "(a wall voxel saturates after ~4 hits). 0: every rate slot."});
}

void declare_params(ParamSet& params, MapperConfig& config) {
  params.add(&config.rate_hz,
             {"mapping.rate_hz", 1.0, 120.0, "Hz",
              "Depth frames inserted per second at most (Mapper::frame_due), on a grid over the "
              "30 Hz camera: 20 Hz is one 5 cm voxel of travel per frame at 1 m/s and two thirds "
              "of the mapping cost of 30 Hz. The 6 x 5-seed campaign at 1 m/s passed at both (see "
              "docs/planning.md); an earlier planner touched a wall in vent_2 at 15 Hz."});
  params.add_int(&config.worker_thread,
                 {"mapping.worker_thread", 0, 1, "1",
                  "1: the mapping pipeline inserts frames on its own thread beside the control "
                  "and planning loop (as onboard, where mapping is its own process); 0: inline. "
                  "Planning sees each frame one camera period later in both, so both fly the "
                  "same flight; 1 roughly halves the simulation's wall time on two cores."});
  declare_params(params, config.keyframe);
  declare_params(params, config.cloud);
  declare_params(params, config.filter);
  declare_params(params, config.map);
  declare_params(params, config.edf);
}

void validate(const OccupancyMapConfig& c) {
  if (!(c.resolution_m > 0.0)) fail("mapping.map.resolution_m = " + num(c.resolution_m) + " <= 0");
  if (!(c.clamp_min < c.clamp_max)) {
    fail("mapping.map.clamp_min = " + num(c.clamp_min) +
         " must be < mapping.map.clamp_max = " + num(c.clamp_max));
  }
  if (!(c.prob_miss < c.occupancy_threshold && c.occupancy_threshold < c.prob_hit)) {
    fail("mapping.map.occupancy_threshold = " + num(c.occupancy_threshold) +
         " must lie between prob_miss = " + num(c.prob_miss) +
         " and prob_hit = " + num(c.prob_hit));
  }
  if (!(c.max_insert_range_m > 0.0)) {
    fail("mapping.map.max_insert_range_m = " + num(c.max_insert_range_m) + " <= 0");
  }
  // OctoMap keys are 16 bit: the tree spans 2^15 voxels each side of the origin.
  const double tree_half_extent_m = 32767.0 * c.resolution_m;
  if (!(c.bound_half_extent_m > 0.0 && c.bound_half_extent_m < tree_half_extent_m)) {
    fail("mapping.map.bound_half_extent_m = " + num(c.bound_half_extent_m) + " must be in (0, " +
         num(tree_half_extent_m) + ") for resolution " + num(c.resolution_m));
  }
}

void validate(const LocalEdfConfig& c, double resolution_m) {
  // Obstacle offsets are stored as int8 voxel counts.
  const double max_voxels = c.max_distance_m / resolution_m;
  if (!(max_voxels >= 1.0 && max_voxels <= 100.0)) {
    fail("mapping.edf.max_distance_m = " + num(c.max_distance_m) + " is " + num(max_voxels) +
         " voxels at resolution " + num(resolution_m) + "; limit is [1, 100] voxels");
  }
  if (!(c.ahead_m > -c.behind_m)) {
    fail("mapping.edf.ahead_m = " + num(c.ahead_m) +
         " must exceed -behind_m = " + num(-c.behind_m));
  }
  if (!(c.lateral_m > 0.0 && c.vertical_m > 0.0)) {
    fail("mapping.edf.lateral_m = " + num(c.lateral_m) + " and vertical_m = " + num(c.vertical_m) +
         " must be > 0");
  }
}

void validate(const DepthToCloudConfig& c) {
  if (!(c.min_depth_m < c.max_depth_m)) {
    fail("mapping.cloud.min_depth_m = " + num(c.min_depth_m) +
         " must be < mapping.cloud.max_depth_m = " + num(c.max_depth_m));
  }
  if (c.pixel_stride < 1) {
    fail("mapping.cloud.pixel_stride = " + std::to_string(c.pixel_stride) + " < 1");
  }
}

}  // namespace tunnelfly::mapping
