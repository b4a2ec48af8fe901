find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)

tunnelfly_module(common
  SOURCES
    math/bspline.cpp
    math/min_jerk.cpp
    math/plane_fit.cpp
    params/param_set.cpp
    yaml/yaml_guard.cpp
    cli/strict_number.cpp
    log/log.cpp
    text/number_format.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp spdlog::spdlog)
add_subdirectory(messages)
add_subdirectory(map_codec)
