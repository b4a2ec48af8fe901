# Fakes at the tests' own edges, shared by several suites: analytic distance fields of tunnels.
tunnelfly_module(test_fields
  SOURCES analytic_tube.cpp
  PUBLIC_LIBS tunnelfly::common)
