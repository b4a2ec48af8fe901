# Onboard mapping: depth -> world cloud (PCL filters) -> OctoMap -> local EDF. PCL and OctoMap stay
# in the .cpp files; the public headers speak Eigen and the standard library.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters kdtree)
find_package(octomap REQUIRED CONFIG)
find_package(Threads REQUIRED)

tunnelfly_module(mapping
  SOURCES
    mapping_config.cpp
    depth_quality.cpp
    depth_to_cloud.cpp
    cloud_filter.cpp
    occupancy_map.cpp
    local_edf.cpp
    mapper.cpp
    mapping_pipeline.cpp
  PUBLIC_LIBS tunnelfly::common tunnelfly::map_codec
  PRIVATE_LIBS Threads::Threads ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
    ${OCTOMAP_LIBRARIES})
target_include_directories(tunnelfly_mapping SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
