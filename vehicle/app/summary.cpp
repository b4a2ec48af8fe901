#include "vehicle/app/summary.h"

#include <nlohmann/json.hpp>

namespace tunnelfly::app {

std::string summary_json(const std::string& world, const FlightOptions& options,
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
  return j.dump();
}

}  // namespace tunnelfly::app
