#include "vehicle/mapping/cloud_filter.h"

#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// Cells of side `radius` holding the points sorted by cell, with an open-addressing index from
// a cell's packed coordinates to its run of points.
class CellIndex {
 public:
  CellIndex(const Cloud& cloud, float radius) : inv_cell_(1.0f / radius) {
    entries_.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      entries_.push_back({key_of(cell_of(cloud[i])), static_cast<std::uint32_t>(i)});
    }
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return a.key != b.key ? a.key < b.key : a.point < b.point;
    });
    std::size_t capacity = 64;
    while (capacity < entries_.size() * 2) capacity *= 2;
    slots_.assign(capacity, Slot{kNone, 0, 0});
    for (std::size_t b = 0; b < entries_.size();) {
      std::size_t e = b;
      while (e < entries_.size() && entries_[e].key == entries_[b].key) ++e;
      std::size_t s = slot_of(entries_[b].key);
      while (slots_[s].key != kNone) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = {entries_[b].key, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
      b = e;
    }
  }

  struct Cell {
    int x, y, z;
  };
  Cell cell_of(const pcl::PointXYZ& p) const {
    return {static_cast<int>(std::floor(p.x * inv_cell_)),
            static_cast<int>(std::floor(p.y * inv_cell_)),
            static_cast<int>(std::floor(p.z * inv_cell_))};
  }
  // Calls f(point index) for every point in cell c; stops early when f returns true.
  template <typename F>
  bool any_in(const Cell& c, F&& f) const {
    const std::uint64_t key = key_of(c);
    for (std::size_t s = slot_of(key); slots_[s].key != kNone; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s].key != key) continue;
      for (std::uint32_t i = slots_[s].begin; i < slots_[s].end; ++i) {
        if (f(entries_[i].point)) return true;
      }
      return false;
    }
    return false;
  }

 private:
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  struct Entry {
    std::uint64_t key;
    std::uint32_t point;
  };
  struct Slot {
    std::uint64_t key;
    std::uint32_t begin, end;
  };
  static std::uint64_t key_of(const Cell& c) {
    constexpr std::int64_t kBias = 1 << 20;  // 21 bits per axis: +-1e6 cells
    return static_cast<std::uint64_t>(c.x + kBias) | static_cast<std::uint64_t>(c.y + kBias) << 21 |
           static_cast<std::uint64_t>(c.z + kBias) << 42;
  }
  std::size_t slot_of(std::uint64_t key) const {
    return static_cast<std::size_t>(key * 0x9E3779B97F4A7C15ull) & (slots_.size() - 1);
  }
  float inv_cell_;
  std::vector<Entry> entries_;
  std::vector<Slot> slots_;
};

// The decision of pcl::RadiusOutlierRemoval on a dense cloud (a point is an inlier when its
// (min_neighbors + 1)-th nearest point, itself included, lies within the radius) computed with
// a cell index instead of one FLANN k-nearest query per point: FLANN opens an OpenMP region
// and allocates per query, which made the radius filter the costliest mapping stage.
Cloud::Ptr grid_radius_outlier_removal(const Cloud& in, double radius_m, int min_neighbors) {
  const float radius = static_cast<float>(radius_m);
  const double radius_sq = radius_m * radius_m;
  const CellIndex index(in, radius * 1.0001f);  // a margin: rounding never skips a cell
  const int needed = min_neighbors + 1;
  Cloud::Ptr out(new Cloud);
  out->points.reserve(in.size());
  for (const pcl::PointXYZ& p : in.points) {
    const CellIndex::Cell c = index.cell_of(p);
    int count = 0;
    const auto near = [&](std::uint32_t j) {
      const float dx = p.x - in[j].x, dy = p.y - in[j].y, dz = p.z - in[j].z;
      const float d_sq = dx * dx + dy * dy + dz * dz;  // FLANN's L2_Simple, in float
      if (static_cast<double>(d_sq) <= radius_sq) ++count;
      return count >= needed;
    };
    bool inlier = false;
    for (int dx = -1; dx <= 1 && !inlier; ++dx)
      for (int dy = -1; dy <= 1 && !inlier; ++dy)
        for (int dz = -1; dz <= 1 && !inlier; ++dz)
          inlier = index.any_in({c.x + dx, c.y + dy, c.z + dz}, near);
    if (inlier) out->points.push_back(p);
  }
  out->width = static_cast<std::uint32_t>(out->points.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

Cloud::Ptr remove_outliers(const Cloud::Ptr& in, const CloudFilterConfig& c) {
  if (c.outlier_filter == static_cast<int>(OutlierFilter::kRadiusGrid)) {
    return grid_radius_outlier_removal(*in, c.radius_m, c.radius_min_neighbors);
  }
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
  if (!(config.free_ray_leaf_m >= 0.0)) {
    throw std::invalid_argument("mapping.filter.free_ray_leaf_m = " +
                                std::to_string(config.free_ray_leaf_m) + " must be >= 0");
  }
  if (!(config.far_ray_leaf_m >= 0.0 && config.far_ray_range_m > 0.0)) {
    throw std::invalid_argument(
        "mapping.filter.far_ray_leaf_m = " + std::to_string(config.far_ray_leaf_m) +
        " must be >= 0 and " + "far_ray_range_m = " + std::to_string(config.far_ray_range_m) +
        " > 0");
  }
  if (config.outlier_filter < 0 || config.outlier_filter > 3) {
    throw std::invalid_argument("mapping.filter.outlier_filter = " +
                                std::to_string(config.outlier_filter) + " must be 0, 1, 2 or 3");
  }
}

std::vector<Vec3> CloudFilter::filter(const std::vector<Vec3>& points_world) const {
  if (points_world.empty()) return {};
  return run(points_world, points_world.front(), config_.voxel_leaf_m,
             config_.outlier_filter != static_cast<int>(OutlierFilter::kNone));
}

std::vector<Vec3> CloudFilter::voxelise(const std::vector<Vec3>& points_world) const {
  if (points_world.empty()) return {};
  return run(points_world, points_world.front(), config_.voxel_leaf_m, false);
}

std::vector<Vec3> CloudFilter::voxelise(const std::vector<Vec3>& points_world, double leaf_m,
                                        const Vec3& grid_offset) const {
  if (!(leaf_m > 0.0)) {
    throw std::invalid_argument("CloudFilter::voxelise leaf_m = " + std::to_string(leaf_m) +
                                " must be > 0");
  }
  if (points_world.empty()) return {};
  // A grid corner near the cloud (precision), on the requested world lattice.
  const Vec3 cell = (points_world.front() / leaf_m).array().floor();
  return run(points_world, (cell + grid_offset) * leaf_m, leaf_m, false);
}

// PCL's VoxelGrid puts leaf corners at multiples of the leaf in the cloud's frame, which is the
// world shifted by `origin`.
std::vector<Vec3> CloudFilter::run(const std::vector<Vec3>& points_world, const Vec3& origin,
                                   double leaf_m, bool remove_outliers_too) const {
  Cloud::Ptr cloud = to_pcl(points_world, origin);

  Cloud::Ptr voxelised(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(leaf_m);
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
