tunnelfly_gtest(common_math_test LABELS unit
  SOURCES bspline_test.cpp min_jerk_test.cpp plane_fit_test.cpp
  LIBS tunnelfly::common)
tunnelfly_gtest(common_params_test LABELS unit
  SOURCES param_set_test.cpp
  LIBS tunnelfly::common)
