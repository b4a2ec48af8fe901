#include "vehicle/app/mission_flight.h"

#include <cmath>
#include <cstdio>

#include "common/log/log.h"
#include "common/map_codec/map_export.h"
#include "common/text/number_format.h"

namespace tunnelfly::app {
namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kStuckDistanceM = 0.05;

// The operator installed the markers, so their dictionary and ids are mission knowledge, not ground
// truth; in simulation the world file is the record of that installation, and the localiser looks
// for those markers (check_marker_overrides refuses a contradicting estimation.entrance.* value).
estimation::EntranceLocalizerConfig with_world_markers(estimation::EntranceLocalizerConfig c,
                                                       const sim::World& world) {
  if (!world.spec().markers || world.spec().markers->ids.size() != 4) return c;
  c.detector.dictionary = estimation::dictionary_from_name(world.spec().markers->dictionary);
  for (int i = 0; i < 4; ++i) c.expected_ids[i] = world.spec().markers->ids[i];
  return c;
}

}  // namespace

onboard::OnboardConfig onboard_config(const VehicleConfig& v, const sim::World& world) {
  onboard::OnboardConfig c = v.onboard;
  c.entrance = with_world_markers(c.entrance, world);
  return c;
}

void check_marker_overrides(const ParamSet& params, const sim::WorldSpec& world) {
  if (!world.markers || world.markers->ids.size() != 4) return;
  const sim::MarkerSpec& m = *world.markers;
  const auto refuse_if_set = [&](const std::string& key, int world_value) {
    const std::string full = "estimation.entrance." + key;
    const double set = params.get(full);
    if (!params.was_set(full) || set == world_value) return;
    throw std::invalid_argument(full + " = " + std::to_string(static_cast<int>(set)) +
                                " but world '" + world.name + "' has " +
                                std::to_string(world_value) + " (its markers: " + m.dictionary +
                                "): in simulation the world's markers are the installed ones; "
                                "drop the override or change the world");
  };
  refuse_if_set("dictionary", estimation::dictionary_from_name(m.dictionary));
  for (int i = 0; i < 4; ++i) refuse_if_set("expected_id_" + std::to_string(i), m.ids[i]);
}

namespace {

// What the mission knows before it flies, from the world file (where the vehicle was set down, the
// tunnel it is sent into) and the command line (speed, auto-confirm).
onboard::MissionSetup mission_setup(const sim::World& world, const MissionOptions& options,
                                    sim::FaultInjector& faults) {
  onboard::MissionSetup s;
  s.p_world_start = world.spec().start_position;
  s.yaw_start_rad = world.spec().start_yaw_rad;
  s.tunnel_dimension_m = world.spec().size_m;
  s.speed_mps = options.flight.speed_mps;
  s.auto_confirm = options.auto_confirm;
  s.mapping_stalled = [&faults](double t_s) { return faults.mapping_stalled(t_s); };
  return s;
}

// The IMU-silence timeout must outlast the gap between two samples (one IMU period, plus the
// physics tick a sample waits for the scheduler), or the estimate would flicker unhealthy.
void check_imu_timeout(const VehicleConfig& c) {
  const double gap_s = 1.0 / c.imu.rate_hz + 1.0 / c.run.physics_rate_hz;
  if (!(c.estimator.imu_timeout_s > 2.0 * gap_s)) {
    throw std::invalid_argument(
        "estimator.imu_timeout_s = " + text::format_number("%g", c.estimator.imu_timeout_s) +
        " s must exceed twice the sample gap " + text::format_number("%g", gap_s) +
        " s (imu.rate_hz = " + text::format_number("%g", c.imu.rate_hz) +
        ", run.physics_rate_hz = " + text::format_number("%g", c.run.physics_rate_hz) + ")");
  }
}

const sim::World& tunnel_world(const sim::World& world) {
  if (world.spec().cross_section == sim::CrossSection::kNone) {
    throw std::invalid_argument(
        "world '" + world.spec().name +
        "' has no tunnel: the autonomous mission needs one (use --reference "
        "for open-area flights)");
  }
  return world;
}

}  // namespace

MissionFlight::MissionFlight(const sim::World& world, const VehicleConfig& config,
                             const MissionOptions& options)
    : world_(tunnel_world(world)),
      config_(config),
      options_(options),
      vehicle_(world, config, options.flight.seed, options.flight.realtime),
      faults_(config.faults, options.flight.seed * 15485863 + 3),
      camera_(world, config.camera, options.flight.seed * 104729 + 2, vehicle_.true_state(),
              faults_),
      truth_estimator_(config.estimator, options.flight.seed * 7919 + 1, vehicle_.true_state()),
      vio_(config.estimator.stand_in
               ? nullptr
               : std::make_unique<estimation::VisualInertialOdometry>(
                     config.onboard.vio, world.spec().start_position, world.spec().start_yaw_rad)),
      stack_(onboard_config(config, world), mission_setup(world, options, faults_), vehicle_,
             camera_, vio_ ? static_cast<PoseEstimator&>(*vio_) : truth_estimator_) {
  check_imu_timeout(config);
  steps_per_log_ =
      std::max<int64_t>(1, std::llround(config.run.physics_rate_hz / config.run.log_rate_hz));
  if (!options.flight.log_dir.empty()) {
    csv_.emplace(options.flight.log_dir + "/flight.csv");
    estimate_tum_.emplace(options.flight.log_dir + "/estimate.tum");
    truth_tum_.emplace(options.flight.log_dir + "/truth.tum");
  }
  progress_anchor_ = world.spec().start_position;
  wall_start_ = std::chrono::steady_clock::now();
}

CommandAck MissionFlight::handle_command(const OperatorCommand& command) {
  return stack_.handle_command(command);
}

bool MissionFlight::step() {
  if (over_) return false;
  stack_.tick();
  const ReferenceState& ref = stack_.reference();
  if (stack_.controlled_last_tick()) {
    errors_.add(truth().p_world_body - ref.p_world, tunnel_frame_at(world_, ref.p_world));
    judge_estimate();
    if (estimate_tum_) {
      estimate_tum_->write(stack_.estimate().state);
      truth_tum_->write(truth());
    }
  }
  vehicle_.advance();
  judge_step();
  over_ = finished();
  return !over_;
}

// The estimate against the truth, once the estimator first says it is healthy (before that it is
// initialising and does not claim a pose).
void MissionFlight::judge_estimate() {
  const PoseEstimate& e = stack_.estimate();
  if (!estimate_last_truth_ && !e.healthy) return;
  const Vec3& p = truth().p_world_body;
  if (estimate_last_truth_) result_.estimate_path_m += (p - *estimate_last_truth_).norm();
  estimate_last_truth_ = p;
  estimate_last_error_ = e.state.p_world_body - p;
  estimate_sq_sum_ += estimate_last_error_.squaredNorm();
  ++estimate_samples_;
}

// The truth beside the seams, after the physics step: the CSV row, clearance, tunnel speed.
void MissionFlight::judge_step() {
  if (csv_ && step_ % steps_per_log_ == 0) {
    const ReferenceState& ref = stack_.reference();
    double s = 0.0;
    const TunnelFrame frame = tunnel_frame_at(world_, ref.p_world, &s);
    csv_->write(truth(), ref, vehicle_.clearance_m(), frame, s);
  }
  ++step_;
  if (mission().state() == MissionState::kInTunnel) {
    const double v = truth().v_world.norm();
    if (!(result_.min_tunnel_speed_mps <= v)) result_.min_tunnel_speed_mps = v;
  }
  result_.flight.min_clearance_m =
      step_ == 1 ? vehicle_.clearance_m()
                 : std::min(result_.flight.min_clearance_m, vehicle_.clearance_m());
}

bool MissionFlight::finished() {
  const double t = now_s();
  const MissionState s = mission().state();
  // The state the first contact came in (found at the end of its step), for the failure reason:
  // the state the flight ends in is often HOVER or ABORT, long after.
  if (first_contact_state_.empty() && !vehicle_.physics().contacts().empty())
    first_contact_state_ = to_string(s);
  if (vehicle_.crashed()) {
    result_.flight.outcome = "crash";
    return true;
  }
  if (s == MissionState::kStuck) {  // the mission gave up recovering: it hovers for the operator
    result_.flight.outcome = "stuck";
    result_.failure_reason = mission().stats().stuck_reason;
    return true;
  }
  const bool resting =
      (s == MissionState::kHover || s == MissionState::kAbort) && stack_.trajectory_finished();
  if (resting) {
    if (t_done_candidate_ < 0.0) t_done_candidate_ = t;
    if (t - t_done_candidate_ >= config_.run.settle_time_s) {
      if (s == MissionState::kAbort) {
        result_.flight.outcome = "aborted";
      } else {
        result_.flight.outcome = vehicle_.physics().contacts().empty() ? "success" : "contact";
      }
      return true;
    }
  } else {
    t_done_candidate_ = -1.0;
  }
  const bool moving_phase = s == MissionState::kApproach || s == MissionState::kInTunnel;
  if (!moving_phase || (truth().p_world_body - progress_anchor_).norm() > kStuckDistanceM) {
    progress_anchor_ = truth().p_world_body;
    progress_anchor_t_ = t;
  } else if (t - progress_anchor_t_ > config_.run.stuck_window_s) {
    result_.flight.outcome = "stuck";
    result_.failure_reason = "no progress for " + text::significant3(config_.run.stuck_window_s) +
                             " s in " + std::string(to_string(s));
    return true;
  }
  if (t >= config_.run.mission_time_limit_s) {
    result_.flight.outcome = "timeout";
    return true;
  }
  return false;
}

std::string MissionFlight::failure_reason(const MissionResult& r) const {
  if (r.flight.outcome == "aborted") return r.abort_reason;
  if (r.flight.outcome == "contact" || r.flight.outcome == "crash") {
    const auto& contacts = vehicle_.physics().contacts();
    std::string why = std::to_string(contacts.size()) + " wall contact(s)";
    if (!contacts.empty()) {
      const sim::ContactEvent& c = contacts.front();
      why += ", the first in " + first_contact_state_ + " at t = " + text::significant3(c.t_s) +
             " s, s = " + text::significant3(world_.section(c.p_world).s) + " m along the axis, " +
             text::significant3(c.normal_speed_mps) + " m/s into the wall (part " +
             std::to_string(c.part) + ")";
    }
    return why + "; the flight ended in " + r.state_reached;
  }
  if (r.flight.outcome == "timeout") {
    return "mission time limit " + text::significant3(config_.run.mission_time_limit_s) + " s in " +
           r.state_reached;
  }
  return r.abort_reason;
}

MissionResult MissionFlight::result() const {
  MissionResult r = result_;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  const mission::MissionStats st = mission().stats();
  const onboard::OnboardStats& onboard = stack_.stats();
  r.module_wall_s = onboard.module_wall_s;
  r.module_wall_s["physics"] = vehicle_.physics_wall_s();
  r.mapping_ms = onboard.mapping_ms;
  r.mapping_stage_ms = onboard.mapping_stage_ms;
  r.min_tracked_features = onboard.min_tracked_features;
  if (estimate_samples_ > 0) {
    r.estimate_rmse_m = std::sqrt(estimate_sq_sum_ / static_cast<double>(estimate_samples_));
    r.estimate_end_error_m = estimate_last_error_.norm();
  }
  r.depth_frames_rejected = onboard.depth_frames_rejected;
  r.flight.wall_contacts = static_cast<int>(vehicle_.physics().contacts().size());
  r.flight.duration_s = now_s();
  r.flight.rmse = errors_.summary();
  r.flight.max_lateral_error_m = errors_.max_abs_lateral();
  r.flight.wall_time_s = wall;
  r.flight.realtime_factor = wall > 0.0 ? r.flight.duration_s / wall : 0.0;
  if (r.flight.outcome.empty()) r.flight.outcome = "timeout";
  r.state_reached = std::string(to_string(mission().state()));
  if (const auto& e = mission().entrance(); e && e->valid) {
    r.entrance_error_m = (e->center_world - world_.entrance_center()).norm();
    const double c =
        std::clamp(e->normal_world.normalized().dot(world_.entrance_normal()), -1.0, 1.0);
    r.entrance_normal_error_deg = std::acos(c) * kRadToDeg;
  }
  r.replans = st.replans;
  r.replan_ms_p50 = st.replan_time_p50_s * 1e3;
  r.replan_ms_p99 = st.replan_time_p99_s * 1e3;
  r.replan_ms_max = st.replan_time_max_s * 1e3;
  if (std::isfinite(st.t_tunnel_entered_s)) {
    const double t_end = std::isfinite(st.t_exit_s) ? st.t_exit_s : now_s();
    r.tunnel_time_s = t_end - st.t_tunnel_entered_s;
  }
  r.abort_reason = st.abort_reason;
  r.governor_slowdowns = st.governor_slowdowns;
  r.recoveries = st.recoveries;
  r.recovery_stops = st.recovery_stops;
  r.map_stale_warnings = st.map_stale_warnings;
  r.faults = faults_.counts();
  r.faults.imu_samples_spiked = vehicle_.fault_counts().imu_samples_spiked;
  r.faults.imu_samples_dropped = vehicle_.fault_counts().imu_samples_dropped;
  if (r.failure_reason.empty() && r.flight.outcome != "success") {
    r.failure_reason = failure_reason(r);
  }
  return r;
}

void MissionFlight::write_map_file() {
  if (options_.flight.log_dir.empty()) return;
  const std::string path = options_.flight.log_dir + "/map.bt";
  map_codec::write_bt(stack_.mapping().settled_mapper().occupancy().octree(), path);
  log::info("map written to " + path);
}

MissionResult fly_mission(const sim::World& world, const VehicleConfig& config,
                          const MissionOptions& options) {
  MissionFlight flight(world, config, options);
  while (flight.step()) {
  }
  flight.write_map_file();
  return flight.result();
}

}  // namespace tunnelfly::app
