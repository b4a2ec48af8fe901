#include "vehicle/app/summary.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace tunnelfly::app {

namespace {

nlohmann::ordered_json flight_json(const std::string& world, const FlightOptions& options,
                                   const FlightResult& r) {
  nlohmann::ordered_json j;
  j["world"] = world;
  j["seed"] = options.seed;
  j["speed_mps"] = options.speed_mps;
  j["outcome"] = r.outcome;
  j["wall_contacts"] = r.wall_contacts;
  j["min_clearance_m"] = r.min_clearance_m;
  j["duration_s"] = r.duration_s;
  j["rmse_m"] = {{"longitudinal", r.rmse.longitudinal},
                 {"lateral", r.rmse.lateral},
                 {"vertical", r.rmse.vertical}};
  j["rmse_samples"] = r.rmse.samples;
  j["max_lateral_error_m"] = r.max_lateral_error_m;
  j["realtime_factor"] = r.realtime_factor;
  return j;
}

}  // namespace

std::string summary_json(const std::string& world, const FlightOptions& options,
                         const FlightResult& r) {
  return flight_json(world, options, r).dump();
}

std::string mission_summary_json(const std::string& world, const MissionOptions& options,
                                 const MissionResult& r) {
  nlohmann::ordered_json j = flight_json(world, options.flight, r.flight);
  j["state"] = r.state_reached;
  j["entrance_error_m"] = r.entrance_error_m;
  j["entrance_normal_error_deg"] = r.entrance_normal_error_deg;
  j["replans"] = r.replans;
  j["replan_ms"] = {{"p50", r.replan_ms_p50}, {"p99", r.replan_ms_p99}, {"max", r.replan_ms_max}};
  j["mapping_ms"] = {{"p50", r.mapping_ms.percentile(0.5)}, {"p99", r.mapping_ms.percentile(0.99)}};
  for (const auto& [stage, cost] : r.mapping_stage_ms) {
    j["mapping_ms"]["stages"][stage] = {{"p50", cost.percentile(0.5)},
                                        {"p99", cost.percentile(0.99)}};
  }
  j["tunnel_time_s"] = r.tunnel_time_s;
  j["min_tracked_features"] = r.min_tracked_features;
  if (std::isfinite(r.estimate_rmse_m)) {
    j["estimate"] = {{"rmse_m", r.estimate_rmse_m},
                     {"end_error_m", r.estimate_end_error_m},
                     {"path_m", r.estimate_path_m}};
  }
  if (!r.abort_reason.empty()) j["abort_reason"] = r.abort_reason;
  if (!r.failure_reason.empty()) j["failure_reason"] = r.failure_reason;
  j["min_tunnel_speed_mps"] = std::isfinite(r.min_tunnel_speed_mps)
                                  ? nlohmann::ordered_json(r.min_tunnel_speed_mps)
                                  : nlohmann::ordered_json(nullptr);
  j["governor_slowdowns"] = r.governor_slowdowns;
  j["recoveries"] = r.recoveries;
  j["recovery_stops"] = r.recovery_stops;
  j["map_stale_warnings"] = r.map_stale_warnings;
  j["depth_frames_rejected"] = r.depth_frames_rejected;
  j["faults"] = {{"camera_frames_dropped", r.faults.camera_frames_dropped},
                 {"depth_frames_noised", r.faults.depth_frames_noised},
                 {"imu_samples_spiked", r.faults.imu_samples_spiked},
                 {"mapping_ticks_stalled", r.faults.mapping_ticks_stalled},
                 {"imu_samples_dropped", r.faults.imu_samples_dropped}};
  nlohmann::ordered_json modules;
  for (const auto& [name, seconds] : r.module_wall_s) modules[name] = seconds;
  j["module_wall_s"] = modules;
  return j.dump();
}

}  // namespace tunnelfly::app
