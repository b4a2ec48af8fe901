#include "vehicle/mapping/cloud_filter.h"

#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>

namespace tunnelfly::mapping {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// VoxelGrid bins in floats relative to the cloud's own bounding box; points are shifted to a
// local origin first so world coordinates far from zero keep their precision.
Cloud::Ptr to_pcl(const std::vector<Vec3>& points, const Vec3& origin) {
  Cloud::Ptr cloud(new Cloud);
  cloud->points.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 d = p - origin;
    cloud->points.emplace_back(static_cast<float>(d.x()), static_cast<float>(d.y()),
                               static_cast<float>(d.z()));
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

Cloud::Ptr remove_outliers(const Cloud::Ptr& in, const CloudFilterConfig& c) {
  Cloud::Ptr out(new Cloud);
  if (c.outlier_filter == static_cast<int>(OutlierFilter::kRadius)) {
    pcl::RadiusOutlierRemoval<pcl::PointXYZ> radius;
    radius.setInputCloud(in);
    radius.setRadiusSearch(c.radius_m);
    radius.setMinNeighborsInRadius(c.radius_min_neighbors);
    radius.filter(*out);
  } else {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> statistical;
    statistical.setInputCloud(in);
    statistical.setMeanK(c.statistical_mean_k);
    statistical.setStddevMulThresh(c.statistical_stddev);
    statistical.filter(*out);
  }
  return out;
}

}  // namespace

CloudFilter::CloudFilter(const CloudFilterConfig& config) : config_(config) {
  if (!(config.voxel_leaf_m > 0.0)) {
    throw std::invalid_argument(
        "mapping.filter.voxel_leaf_m = " + std::to_string(config.voxel_leaf_m) + " must be > 0");
  }
  if (config.outlier_filter < 0 || config.outlier_filter > 2) {
    throw std::invalid_argument("mapping.filter.outlier_filter = " +
                                std::to_string(config.outlier_filter) + " must be 0, 1 or 2");
  }
}

std::vector<Vec3> CloudFilter::filter(const std::vector<Vec3>& points_world) const {
  return run(points_world, config_.outlier_filter != static_cast<int>(OutlierFilter::kNone));
}

std::vector<Vec3> CloudFilter::voxelise(const std::vector<Vec3>& points_world) const {
  return run(points_world, false);
}

std::vector<Vec3> CloudFilter::run(const std::vector<Vec3>& points_world,
                                   bool remove_outliers_too) const {
  if (points_world.empty()) return {};
  const Vec3 origin = points_world.front();
  Cloud::Ptr cloud = to_pcl(points_world, origin);

  Cloud::Ptr voxelised(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(config_.voxel_leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cloud);
  grid.filter(*voxelised);

  if (remove_outliers_too && !voxelised->empty()) voxelised = remove_outliers(voxelised, config_);
  std::vector<Vec3> out;
  out.reserve(voxelised->size());
  for (const pcl::PointXYZ& p : voxelised->points) {
    out.push_back(origin + Vec3(p.x, p.y, p.z));
  }
  return out;
}

}  // namespace tunnelfly::mapping
