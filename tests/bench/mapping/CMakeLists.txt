# Mapping figures: per-frame insert + EDF cost, codec size and time, DynamicEDT3D comparison.
# A plain binary printing figures (p50/p99 need the whole distribution); never run by ctest.
find_package(octomap REQUIRED CONFIG)
find_package(dynamicEDT3D CONFIG REQUIRED)
add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE tunnelfly::mapping tunnelfly::map_codec
  ${OCTOMAP_LIBRARIES} ${DYNAMICEDT3D_LIBRARIES})
target_include_directories(bench_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS}
  ${DYNAMICEDT3D_INCLUDE_DIRS})
