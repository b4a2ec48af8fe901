# Closed-loop reference flights (physics + aero + control, true state) and the vehicle CLI contract.
tunnelfly_gtest(reference_flight_test LABELS integration TIMEOUT 900
  SOURCES reference_flight_test.cpp
  LIBS tunnelfly::app)
tunnelfly_gtest(vehicle_cli_test LABELS integration TIMEOUT 300
  SOURCES vehicle_cli_test.cpp
  LIBS tunnelfly::common
  ENV "TUNNELFLY_VEHICLE_BIN=$<TARGET_FILE:tunnelfly-vehicle>"
      "TUNNELFLY_SWEEP_BIN=$<TARGET_FILE:tunnelfly-sweep>"
      "TUNNELFLY_WORLDGEN_BIN=$<TARGET_FILE:tunnelfly-worldgen>"
      "TUNNELFLY_GROUND_BIN=$<TARGET_FILE:tunnelfly-ground>")
add_dependencies(vehicle_cli_test tunnelfly-vehicle tunnelfly-sweep tunnelfly-worldgen
  tunnelfly-ground)
# Static initialisation of the VIO on the simulated IMU of a hovering vehicle (against its truth).
tunnelfly_gtest(static_init_hover_test LABELS integration TIMEOUT 300
  SOURCES static_init_hover_test.cpp
  LIBS tunnelfly::app)
# Sweeps split with --shard and put together with --merge equal a single run (real processes).
tunnelfly_gtest(sweep_shards_test LABELS integration TIMEOUT 600
  SOURCES sweep_shards_test.cpp
  LIBS tunnelfly::app_sweep
  ENV "TUNNELFLY_SWEEP_BIN=$<TARGET_FILE:tunnelfly-sweep>")
add_dependencies(sweep_shards_test tunnelfly-sweep)
