find_package(octomap REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

tunnelfly_gtest(mapping_cloud_test LABELS unit
  SOURCES depth_to_cloud_test.cpp
  LIBS tunnelfly::mapping)
tunnelfly_gtest(mapping_occupancy_test LABELS unit
  SOURCES occupancy_map_test.cpp
  LIBS tunnelfly::mapping)
tunnelfly_gtest(mapping_edf_test LABELS unit
  SOURCES local_edf_test.cpp
  LIBS tunnelfly::mapping)
tunnelfly_gtest(mapping_codec_test LABELS unit
  SOURCES map_codec_test.cpp
  LIBS tunnelfly::mapping tunnelfly::map_export ${OCTOMAP_LIBRARIES} PkgConfig::ZSTD)
target_include_directories(mapping_codec_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
tunnelfly_gtest(mapping_pipeline_test LABELS unit
  SOURCES mapping_pipeline_test.cpp
  LIBS tunnelfly::mapping)
tunnelfly_gtest(mapping_depth_quality_test LABELS unit
  SOURCES depth_quality_test.cpp
  LIBS tunnelfly::mapping)
