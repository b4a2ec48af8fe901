# Source checks that the compiler cannot make: the include rules of ARCHITECTURE.md (every target
# exports the repository root, so only this test keeps the onboard libraries free of the
# simulator, the transport, the ground and heavy headers in public headers); and that every
# declared parameter is read.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_rules
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(include_rules PROPERTIES LABELS unit TIMEOUT 60)

# Every declared parameter's field is read somewhere (a key that does nothing is refused).
add_test(NAME params_read
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_params.py ${PROJECT_SOURCE_DIR})
set_tests_properties(params_read PROPERTIES LABELS unit TIMEOUT 60)
