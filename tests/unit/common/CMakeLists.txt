tunnelfly_gtest(common_math_test LABELS unit
  SOURCES bspline_test.cpp min_jerk_test.cpp plane_fit_test.cpp
  LIBS tunnelfly::common)
tunnelfly_gtest(common_params_test LABELS unit
  SOURCES param_set_test.cpp param_input_limits_test.cpp
  LIBS tunnelfly::common)
target_compile_definitions(common_params_test PRIVATE
  TUNNELFLY_COMMON_TEST_ATTACKS="${CMAKE_CURRENT_SOURCE_DIR}/attacks")
tunnelfly_gtest(common_cli_test LABELS unit
  SOURCES strict_number_test.cpp
  LIBS tunnelfly::common)
tunnelfly_gtest(common_text_test LABELS unit
  SOURCES number_format_test.cpp
  LIBS tunnelfly::common)
