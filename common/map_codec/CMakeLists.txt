# Map transport (vehicle encodes, ground decodes): OctoMap binary streams compressed with zstd.
find_package(octomap REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

tunnelfly_module(map_codec
  SOURCES
    map_encoder.cpp
    map_decoder.cpp
    octree_bytes.cpp
    bt_export.cpp
  PUBLIC_LIBS tunnelfly::common
  PRIVATE_LIBS ${OCTOMAP_LIBRARIES} PkgConfig::ZSTD)
target_include_directories(tunnelfly_map_codec PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# .pcd export in its own target: PCL io pulls VTK at run time, so only tools that write PCD link it.
# find_package(PCL COMPONENTS io) also searches VTK (~11 s per configure here); the io library is
# found directly instead, next to the cheap components.
find_package(PCL 1.13 REQUIRED COMPONENTS common)
find_library(TUNNELFLY_PCL_IO_LIBRARY NAMES pcl_io REQUIRED)
tunnelfly_module(map_export
  SOURCES pcd_export.cpp
  PUBLIC_LIBS tunnelfly::map_codec
  PRIVATE_LIBS ${TUNNELFLY_PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARIES})
target_include_directories(tunnelfly_map_export SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
