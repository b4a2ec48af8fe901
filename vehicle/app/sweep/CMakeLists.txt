# tunnelfly-sweep: the speed-selection experiment of the paper (Sec. III-C.2). Flies the reference
# line (or, --mode mission, the whole autonomous mission) at every speed x seed in a tunnel world
# and in the open world, writes one CSV row per flight
# and prints fail rate and median RMSE per axis per speed. In mission mode it also flies folders of
# worlds or generated ones and writes the robustness report (docs/robustness.md).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

tunnelfly_module(app_sweep
  SOURCES
    speed_list.cpp
    sweep_worlds.cpp
    sweep_runner.cpp
    sweep_report.cpp
    robustness_report.cpp
    estimation_report.cpp
    flight_artefacts.cpp
    csv_rows.cpp
    sweep_records.cpp
    sweep_shards.cpp
    speed_range.cpp
    sweep_plots.cpp
  PUBLIC_LIBS tunnelfly::app tunnelfly::sim_worldgen
  PRIVATE_LIBS nlohmann_json::nlohmann_json)

add_executable(tunnelfly-sweep main.cpp)
target_link_libraries(tunnelfly-sweep PRIVATE tunnelfly::app_sweep CLI11::CLI11)
