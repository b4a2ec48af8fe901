#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>

#include "common/map_codec/map_export.h"

namespace tunnelfly::map_codec {

void write_pcd(const VoxelCloud& voxels, const std::string& path, PcdEncoding encoding) {
  if (voxels.centers.empty()) {
    // PCL refuses to write a cloud without points.
    throw std::invalid_argument("write_pcd: no voxels to write to '" + path + "'");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.points.reserve(voxels.centers.size());
  for (const Vec3& c : voxels.centers) {
    cloud.points.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()),
                              static_cast<float>(c.z()));
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  pcl::PCDWriter writer;
  if (writer.write(path, cloud, encoding == PcdEncoding::kBinary) != 0) {
    throw std::runtime_error("write_pcd: cannot write '" + path + "'");
  }
}

VoxelCloud read_pcd(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile(path, cloud) != 0) {
    throw std::runtime_error("read_pcd: cannot read '" + path + "'");
  }
  VoxelCloud out;
  out.centers.reserve(cloud.size());
  for (const pcl::PointXYZ& p : cloud.points) out.centers.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace tunnelfly::map_codec
