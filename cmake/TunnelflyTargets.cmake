# Small helpers so every module and test is declared the same way.

# tunnelfly_module(<name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Creates static library tunnelfly_<name> with alias tunnelfly::<name>; include root is the repo root.
function(tunnelfly_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(tunnelfly_${name} STATIC ${ARG_SOURCES})
  add_library(tunnelfly::${name} ALIAS tunnelfly_${name})
  target_include_directories(tunnelfly_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_features(tunnelfly_${name} PUBLIC cxx_std_20)
  target_link_libraries(tunnelfly_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
endfunction()

# tunnelfly_gtest(<name> LABELS unit|integration SOURCES ... LIBS ... [TIMEOUT s] [ENV k=v ...])
# One GoogleTest executable registered as one ctest entry (so labels and timeouts stay simple).
# SHARDS suffix1 filter1 suffix2 filter2 ...: instead of one ctest entry, one per gtest filter
# (named <name>_<suffix>), so `ctest -j` runs the slow parts of one binary side by side.
function(tunnelfly_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;SOURCES;LIBS;ENV;SHARDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(tests "")
  set(all_filters "")
  if(ARG_SHARDS)
    list(LENGTH ARG_SHARDS n)
    math(EXPR last "${n} - 1")
    foreach(i RANGE 0 ${last} 2)
      math(EXPR j "${i} + 1")
      list(GET ARG_SHARDS ${i} suffix)
      list(GET ARG_SHARDS ${j} filter)
      add_test(NAME ${name}_${suffix} COMMAND ${name} --gtest_color=no --gtest_filter=${filter})
      list(APPEND tests ${name}_${suffix})
      list(APPEND all_filters ${filter})
    endforeach()
    # Every test of the binary must be in some shard: with all shard filters negated, none runs.
    list(JOIN all_filters ":" joined)
    add_test(NAME ${name}_coverage COMMAND ${name} --gtest_color=no --gtest_filter=-${joined})
    set_tests_properties(${name}_coverage PROPERTIES
      PASS_REGULAR_EXPRESSION "Running 0 tests from 0 test suites")
    list(APPEND tests ${name}_coverage)
  else()
    add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
    set(tests ${name})
  endif()
  set_tests_properties(${tests} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "TUNNELFLY_SOURCE_DIR=${PROJECT_SOURCE_DIR};TUNNELFLY_BINARY_DIR=${PROJECT_BINARY_DIR};${ARG_ENV}")
endfunction()
