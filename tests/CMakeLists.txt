# unit/<module> holds GoogleTest suites labelled "unit"; integration/ multi-process and closed-loop
# suites labelled "integration"; bench/ benchmarks, built but never run by ctest; fuzz/ libFuzzer
# targets (TUNNELFLY_FUZZ, added by the top-level CMakeLists.txt); lint/ source checks (include rules).
set(TUNNELFLY_TEST_DIRS
  support lint unit/common unit/sim_world unit/sim_worldgen unit/sim_physics unit/sim_sensors unit/sim_faults
  unit/control
  unit/estimation unit/mapping unit/planning unit/mission unit/onboard unit/transport unit/ground unit/app unit/app_sweep
  integration integration/flight integration/entrance integration/features
  integration/perception integration/mission e2e)
foreach(dir IN LISTS TUNNELFLY_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(TUNNELFLY_BUILD_BENCH)
  find_package(benchmark QUIET)
  foreach(dir common sim_world sim_physics sim_sensors control mapping planning estimation mission
              perception app ground)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/${dir}/CMakeLists.txt)
      add_subdirectory(bench/${dir})
    endif()
  endforeach()
endif()
