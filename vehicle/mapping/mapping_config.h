#pragma once
// Configuration of the onboard mapping pipeline: depth lifting, cloud filter, OctoMap, local EDF.
// Every tunable is declared once in declare_params() with its default, range, unit and reasoning.
#include "common/params/param_set.h"

namespace tunnelfly::mapping {

struct DepthToCloudConfig {
  double min_depth_m = 0.25;       // L515 minimum range
  double max_depth_m = 9.0;        // L515 usable maximum range
  int pixel_stride = 2;            // use every n-th pixel in u and v
  double no_return_clear_m = 3.0;  // pixels without a return clear space this far; 0: off
};

// kRadius is pcl::RadiusOutlierRemoval; kRadiusGrid makes the same decision with a cell index
// (tested equal) at a fraction of the cost; kStatistical is pcl::StatisticalOutlierRemoval.
enum class OutlierFilter : int { kNone = 0, kRadius = 1, kStatistical = 2, kRadiusGrid = 3 };

struct CloudFilterConfig {
  double voxel_leaf_m = 0.05;  // VoxelGrid leaf; ~ map resolution
  int outlier_filter = static_cast<int>(OutlierFilter::kRadiusGrid);
  double radius_m = 0.12;        // RadiusOutlierRemoval search radius
  int radius_min_neighbors = 2;  // RadiusOutlierRemoval: fewer neighbours -> outlier
  int statistical_mean_k = 8;    // StatisticalOutlierRemoval: neighbours for the mean distance
  double statistical_stddev = 2.0;
  // > 0: free-space rays go to a VoxelGrid of hits and no-return endpoints at this leaf; every
  // hit still counts as occupied. 0 (default): one free ray per filtered hit.
  double free_ray_leaf_m = 0.0;
  // > 0 (and free_ray_leaf_m 0): only endpoints farther than far_ray_range_m from the sensor go
  // through a grid of this leaf (the far field is carved by fewer rays).
  double far_ray_leaf_m = 0.1;
  double far_ray_range_m = 1.5;
};

struct OccupancyMapConfig {
  double resolution_m = 0.05;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  double occupancy_threshold = 0.5;
  double max_insert_range_m = 3.0;     // rays longer than this only clear space up to it
  double free_ray_radius_m = 0.025;    // > 0: a ray clears only voxels whose centre is this near it
  double bound_half_extent_m = 200.0;  // map limited to |x|,|y|,|z| <= this around the world origin
};

struct LocalEdfConfig {
  double ahead_m = 3.0;     // box reach ahead of the vehicle along its heading
  double behind_m = 0.5;    // box reach behind the vehicle
  double lateral_m = 1.2;   // half-width of the heading box
  double vertical_m = 1.0;  // half-height of the box around the vehicle
  double max_distance_m = 1.0;
  double recentre_threshold_m = 0.1;  // shift the window once its ideal origin moved this far
};

// Which depth frames are worth inserting: a hovering vehicle sees the same scene frame after frame,
// so frames are taken when the estimated pose moved or turned enough, and at least every
// max_interval_s (Mapper::frame_due). Any of the three at 0 takes every rate slot.
struct KeyframeGateConfig {
  double min_travel_m = 0.02;       // ~0.4 voxel: at >= 0.6 m/s every 30 Hz frame passes
  double min_rotation_rad = 0.035;  // 2 deg: a 1 m wall point moves ~0.7 voxel
  double max_interval_s = 0.2;      // keeps refining (and un-sticking) the map while still
};

struct MapperConfig {
  double rate_hz = 20.0;  // frames inserted per second at most (Mapper::frame_due)
  int worker_thread = 1;  // MappingPipeline: 1 inserts on its own thread, 0 inline (same result)
  KeyframeGateConfig keyframe;
  DepthToCloudConfig cloud;
  CloudFilterConfig filter;
  OccupancyMapConfig map;
  LocalEdfConfig edf;
};

void declare_params(ParamSet& params, DepthToCloudConfig& config);
void declare_params(ParamSet& params, CloudFilterConfig& config);
void declare_params(ParamSet& params, OccupancyMapConfig& config);
void declare_params(ParamSet& params, LocalEdfConfig& config);
void declare_params(ParamSet& params, KeyframeGateConfig& config);
void declare_params(ParamSet& params, MapperConfig& config);

// Cross-field checks the ranges cannot express (clamp_min < clamp_max, ...): throws
// std::invalid_argument naming the fields and their values.
void validate(const OccupancyMapConfig& config);
void validate(const LocalEdfConfig& config, double resolution_m);
void validate(const DepthToCloudConfig& config);

}  // namespace tunnelfly::mapping
