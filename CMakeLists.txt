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
option(TUNNELFLY_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; instruments everything)" OFF)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(TUNNELFLY_WERROR)
  add_compile_options(-Werror)
endif()

include(cmake/TunnelflyTargets.cmake)

# Fuzzing (deploy/run-fuzz.sh): every target gets coverage instrumentation and ASan + UBSan (UB
# aborts, so libFuzzer records it as a crash); only tests/fuzz executables link libFuzzer's main.
if(TUNNELFLY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TUNNELFLY_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # ASan and static Ceres: see below
endif()

# Sanitizer builds (deploy/run-sanitizers.sh): e.g. -DTUNNELFLY_SANITIZE=address,undefined or =thread.
# Every target is instrumented; UBSan findings abort (no recover) so a finding fails its test.
set(TUNNELFLY_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: off)")
if(TUNNELFLY_SANITIZE)
  if(TUNNELFLY_FUZZ)
    message(FATAL_ERROR "TUNNELFLY_SANITIZE and TUNNELFLY_FUZZ both set: the fuzz build has its own")
  endif()
  set(san_flags -fsanitize=${TUNNELFLY_SANITIZE} -fno-omit-frame-pointer)
  if(TUNNELFLY_SANITIZE MATCHES "undefined")
    list(APPEND san_flags -fno-sanitize-recover=undefined)
  endif()
  if(TUNNELFLY_SANITIZE MATCHES "address")
    # Under ASan Eigen drops its "glibc malloc is 16-byte aligned" assumption and switches to its
    # own aligned allocator, but the uninstrumented static libceres.a carries Eigen instantiations
    # built with the assumption (e.g. minimum_degree_ordering); the linker keeps one copy of each,
    # so memory realloc'ed by Ceres' copy was freed by ours: a heap-buffer-overflow that is the
    # build's, not the code's. ASan's malloc is 16-byte aligned on x86-64 like glibc's (checked).
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  add_compile_options(${san_flags})
  add_link_options(${san_flags})
  message(STATUS "tunnelfly: sanitizers ${TUNNELFLY_SANITIZE}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(common)
add_subdirectory(vehicle)
add_subdirectory(ground)
add_subdirectory(web)
if(TUNNELFLY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TUNNELFLY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
