cmake_minimum_required(VERSION 3.25)
project(tunnelfly VERSION 0.1.0 LANGUAGES C CXX)

# One target per module; sources listed in each module's CMakeLists.txt (no globbing).
# Every include is by full path from the repository root: #include "vehicle/planning/center_line.h".

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(TUNNELFLY_BUILD_TESTS "Build unit, integration and e2e tests" ON)
option(TUNNELFLY_BUILD_BENCH "Build benchmarks (never part of ctest)" ON)
option(TUNNELFLY_WERROR "Treat warnings as errors" OFF)
option(TUNNELFLY_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(TUNNELFLY_WERROR)
  add_compile_options(-Werror)
endif()

include(cmake/TunnelflyTargets.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(common)
add_subdirectory(vehicle)
add_subdirectory(ground)
add_subdirectory(web)

if(TUNNELFLY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
