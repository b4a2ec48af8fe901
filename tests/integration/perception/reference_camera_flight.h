#pragma once
// Test-side helpers for the perception acceptance runs: camera poses sampled from the reference
// mini-jerk (true pose, level body, yaw along the velocity) and the EDF-versus-world comparison.
// Shared by the integration test and the perception bench.
#include <cstddef>
#include <vector>

#include "common/math/min_jerk.h"
#include "common/types/state.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/mapping/mapper.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::perception_testing {

// Every parameter at the vehicle's declared default (declare_all_params).
app::VehicleConfig default_vehicle_config();

// Body states along the reference plan at rate_hz from t = 0 to its end: p and v from the
// trajectory, level attitude with yaw along the horizontal velocity (the start yaw while slower
// than 5 cm/s, then the last heading), w_body = yaw rate from the finite difference of yaw.
std::vector<RigidBodyState> reference_body_states(const sim::World& world, double speed_mps,
                                                  const app::ReferencePlanConfig& plan_config,
                                                  double rate_hz);

// EDF - exact distance statistics over one set of voxels.
struct EdfError {
  std::size_t samples = 0;
  double rms_m = 0.0;
  double max_abs_m = 0.0;
  double mean_m = 0.0;  // signed mean of EDF - exact (bias)
};

// EDF against World::signed_distance at the centres of the EDF window's voxels that the map holds
// as known and free and whose exact distance lies in (0, max_distance), in three sets:
//   all:          every such voxel (the acceptance set as written);
//   seen_surface: those whose nearest solid surface point lies inside the EDF window and was
//                 itself observed (an occupied map voxel within half a voxel of it along the
//                 surface normal). A free voxel whose nearest wall was never seen (the back of the
//                 entrance face, the outside of the tube, walls beyond the sensor's range) or lies
//                 outside the local window cannot get its distance from the local EDF: a property
//                 of the observations and of the window, not an error of the distance transform;
//   in_tunnel:    those inside the tube's inner cross-section (where the planner flies).
struct EdfComparison {
  EdfError all, seen_surface, in_tunnel;
};
EdfComparison compare_edf_to_world(const mapping::Mapper& mapper, const sim::World& world);

}  // namespace tunnelfly::perception_testing
