#include "vehicle/app/mission_flight.h"

#include <cmath>
#include <cstdio>
#include <thread>

#include "common/log/log.h"
#include "common/map_codec/map_export.h"

namespace tunnelfly::app {
namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kStuckDistanceM = 0.05;

std::string text_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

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

// --speed is the desired speed the mission starts with (the operator may change it later).
mission::MissionConfig with_speed(mission::MissionConfig c, double speed_mps) {
  c.speed_default_mps = speed_mps;
  return c;
}

TunnelFrame frame_at(const sim::World& world, const Vec3& p_cmd) {
  const sim::SectionQuery q = world.section(p_cmd);
  TunnelFrame f;
  f.tangent = q.tangent;
  f.left = q.left;
  f.up = q.up;
  f.inside = q.along == 0.0 && q.s > 0.0 && q.s < world.length();
  return f;
}

}  // namespace

planning::PlannerConfig planner_on_map(planning::PlannerConfig c,
                                       const mapping::MapperConfig& mapping) {
  c.center_line.voxel_size_m = mapping.map.resolution_m;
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

MissionFlight::MissionFlight(const sim::World& world, const VehicleConfig& config,
                             const MissionOptions& options)
    : world_(world),
      config_(config),
      options_(options),
      vehicle_(world, config, options.flight.seed),
      estimator_(config.estimator, options.flight.seed * 7919 + 1),
      camera_(world, config.camera, options.flight.seed * 104729 + 2),
      mapping_(config.mapping),
      localizer_(with_world_markers(config.entrance, world)),
      tracker_(config.features),
      controller_(config.se3),
      server_(config.trajectory),
      planner_(planner_on_map(config.planner, config.mapping)),
      mission_(with_speed(config.mission, options.flight.speed_mps), planner_, server_),
      faults_(config.faults, options.flight.seed * 15485863 + 3) {
  if (world.spec().cross_section == sim::CrossSection::kNone) {
    throw std::invalid_argument(
        "world '" + world.spec().name +
        "' has no tunnel: the autonomous mission needs one (use --reference "
        "for open-area flights)");
  }
  mission_.set_auto_confirm(options.auto_confirm);
  steps_per_control_ =
      std::max<int64_t>(1, std::llround(config.run.physics_rate_hz / config.run.control_rate_hz));
  frame_period_ns_ = std::llround(1e9 / config.camera.rate_hz);
  if (config.run.feature_rate_hz > 0.0) {
    feature_period_ns_ = std::llround(1e9 / config.run.feature_rate_hz);
  }
  steps_per_log_ =
      std::max<int64_t>(1, std::llround(config.run.physics_rate_hz / config.run.log_rate_hz));
  if (!options.flight.log_dir.empty()) csv_.emplace(options.flight.log_dir + "/flight.csv");
  server_.hold(world.spec().start_position, world.spec().start_yaw_rad);
  progress_anchor_ = world.spec().start_position;
  wall_start_ = std::chrono::steady_clock::now();
}

void MissionFlight::account(const char* module, std::chrono::steady_clock::time_point since) {
  result_.module_wall_s[module] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double MissionFlight::edf_clearance() const {
  const mapping::DistanceField& field = mapping_.distance_field();
  const Vec3& p = estimate_.state.p_world_body;
  return field.is_known(p) ? field.distance(p) : std::numeric_limits<double>::quiet_NaN();
}

void MissionFlight::control_tick() {
  auto t0 = std::chrono::steady_clock::now();
  const RigidBodyState& truth = vehicle_.true_state();
  estimator_.observe_truth(truth);
  estimate_ = estimator_.estimate();
  estimate_.tracked_features = tracked_features_;
  reference_ = server_.reference(truth.t_s);
  const double dt = steps_per_control_ * vehicle_.dt_s();
  vehicle_.flight_controller().send(controller_.compute(estimate_.state, reference_, dt));
  errors_.add(truth.p_world_body - reference_.p_world, frame_at(world_, reference_.p_world));
  account("control", t0);
  mission_tick();
}

void MissionFlight::mission_tick() {
  auto t0 = std::chrono::steady_clock::now();
  mission::MissionInputs in;
  in.t_s = now_s();
  in.estimate = estimate_;
  in.entrance = entrance_;
  in.field = &mapping_.distance_field();
  in.tunnel_dimension_m = world_.spec().size_m;
  in.clearance_m = edf_clearance();
  in.map_age_s = map_age_s();
  mission_.update(in);
  for (auto& e : mission_.take_events()) {
    log::info(std::string(mission::to_string(e.kind)) + ": " + e.text);
    pending_events_.push_back(std::move(e));
  }
  account("mission_planning", t0);
}

void MissionFlight::track_features(const GreyFrame& grey) {
  const auto t0 = std::chrono::steady_clock::now();
  const estimation::FeatureTrackResult r = tracker_.track(grey);
  account("feature_tracking", t0);
  if (r.tracked == 0 && r.detected_new == r.total) return;  // the first frame only detects
  tracked_features_ = r.tracked;
  // The paper's metric: the minimum over the flight in the tunnel.
  const MissionState s = mission_.state();
  if (s == MissionState::kInTunnel || s == MissionState::kExit) {
    result_.min_tracked_features = result_.min_tracked_features < 0
                                       ? r.tracked
                                       : std::min(result_.min_tracked_features, r.tracked);
  }
}

// The worker's thread-CPU per frame (on a shared machine wall time is mostly other processes),
// and the main thread's wall time spent waiting for it at hand-over (and copying the snapshot).
void MissionFlight::collect_mapping_costs() {
  for (const mapping::MapperTimings& t : mapping_.take_timings()) {
    result_.mapping_ms.add(t.total_time.cpu_ms);
    result_.module_wall_s["mapping_cpu"] += t.total_time.cpu_ms * 1e-3;
    result_.module_wall_s["mapping_worker_wall"] += t.total_time.wall_ms * 1e-3;
  }
  result_.module_wall_s["mapping_wait"] = mapping_.stats().handover_wall_s;
  if (mapping_.stats().frames != map_frames_seen_) {
    map_frames_seen_ = mapping_.stats().frames;
    map_updated_t_s_ = now_s();
  }
}

// Simulated time since the planner's map last changed (a hand-over published a frame).
double MissionFlight::map_age_s() const { return now_s() - map_updated_t_s_; }

void MissionFlight::camera_tick() {
  const RigidBodyState& truth = vehicle_.true_state();
  const int64_t now_ns = std::llround(truth.t_s * 1e9);
  // A stalled mapping worker (sim.fault.mapping_stall) takes no frame and hands none over: the
  // published EDF, and so the planner's map, freezes until it runs again.
  const bool stalled = faults_.mapping_stalled(truth.t_s);
  if (faults_.drop_camera_frame(truth.t_s)) {  // camera blackout: the driver delivers nothing
    if (!stalled) mapping_.idle_tick();
    collect_mapping_costs();
    return;
  }
  bool map = !stalled && mapping_.frame_due(truth.t_s, estimate_.state.p_world_body,
                                                  estimate_.state.q_world_body);
  const bool localise = mission_.wants_entrance_localisation();
  const bool track = feature_period_ns_ > 0 && now_ns >= next_feature_ns_;
  if (!map && !stalled) mapping_.idle_tick();
  if (!map && !localise && !track) {  // nobody needs this frame: do not render it
    collect_mapping_costs();
    return;
  }
  auto t0 = std::chrono::steady_clock::now();
  DepthFrame depth = camera_.render_depth(truth, truth.t_s);
  faults_.degrade_depth(depth, config_.camera.depth.noise_sigma_1m_m,
                        config_.camera.depth.noise_range_exponent);
  account("render_depth", t0);
  if (map && !mapping::depth_frame_usable(depth, config_.depth_quality)) {
    ++result_.depth_frames_rejected;  // too rough to be a surface: mapped as if it never came
    map = false;
    mapping_.idle_tick();
  }
  if (map) {
    // Rendered while the worker inserted the previous frame, which submit() hands over first.
    // The localiser below still reads this frame: the mapper gets a copy then.
    mapping_.submit(localise ? depth : std::move(depth), estimate_.state.p_world_body,
                    estimate_.state.q_world_body);
  }
  collect_mapping_costs();
  if (!localise && !track) return;
  t0 = std::chrono::steady_clock::now();
  // Blur follows the real motion: the camera extrapolates the state across the exposure.
  const GreyFrame grey = camera_.render_grey(std::vector<RigidBodyState>{truth}, truth.t_s);
  account("render_grey", t0);
  if (track) {
    next_feature_ns_ = now_ns + feature_period_ns_ - frame_period_ns_ / 2;
    track_features(grey);
  }
  if (!localise) return;
  t0 = std::chrono::steady_clock::now();
  localizer_.add_frames(grey, depth, estimate_.state.p_world_body, estimate_.state.q_world_body);
  entrance_ = localizer_.estimate();
  account("entrance_localisation", t0);
}

CommandAck MissionFlight::handle_command(const OperatorCommand& command) {
  CommandAck ack = mission_.handle(command, now_s());
  for (auto& e : mission_.take_events()) pending_events_.push_back(std::move(e));
  return ack;
}

std::vector<mission::MissionEvent> MissionFlight::take_events() {
  std::vector<mission::MissionEvent> out;
  out.swap(pending_events_);
  return out;
}

bool MissionFlight::step() {
  if (over_) return false;
  const int64_t now_ns = step_ * std::llround(1e9 * vehicle_.dt_s());
  if (step_ % steps_per_control_ == 0) control_tick();
  if (now_ns >= next_frame_ns_) {
    next_frame_ns_ += frame_period_ns_;
    camera_tick();
  }
  auto t0 = std::chrono::steady_clock::now();
  vehicle_.step();
  account("physics", t0);
  if (csv_ && step_ % steps_per_log_ == 0) {
    const sim::SectionQuery q = world_.section(reference_.p_world);
    csv_->write(vehicle_.true_state(), reference_, vehicle_.clearance_m(),
                frame_at(world_, reference_.p_world), q.s);
  }
  ++step_;
  if (mission_.state() == MissionState::kInTunnel) {
    const double v = vehicle_.true_state().v_world.norm();
    if (!(result_.min_tunnel_speed_mps <= v)) result_.min_tunnel_speed_mps = v;
  }
  result_.flight.min_clearance_m =
      step_ == 1 ? vehicle_.clearance_m()
                 : std::min(result_.flight.min_clearance_m, vehicle_.clearance_m());
  if (options_.flight.realtime) {
    std::this_thread::sleep_until(wall_start_ + std::chrono::duration<double>(now_s()));
  }
  over_ = finished();
  return !over_;
}

bool MissionFlight::finished() {
  const double t = now_s();
  const MissionState s = mission_.state();
  if (vehicle_.crashed()) {
    result_.flight.outcome = "crash";
    return true;
  }
  if (s == MissionState::kStuck) {  // the mission gave up recovering: it hovers for the operator
    result_.flight.outcome = "stuck";
    result_.failure_reason = mission_.stats().stuck_reason;
    return true;
  }
  const bool resting =
      (s == MissionState::kHover || s == MissionState::kAbort) && server_.finished(t);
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
    result_.failure_reason = "no progress for " + text_num(config_.run.stuck_window_s) +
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
    std::string why = std::to_string(contacts.size()) + " wall contact(s) in " + r.state_reached;
    if (!contacts.empty()) {
      const sim::ContactEvent& c = contacts.front();
      why += ", first at t = " + text_num(c.t_s) + " s, s = " +
             text_num(world_.section(c.p_world).s) + " m along the axis, " +
             text_num(c.normal_speed_mps) + " m/s into the wall (part " + std::to_string(c.part) +
             ")";
    }
    return why;
  }
  if (r.flight.outcome == "timeout") {
    return "mission time limit " + text_num(config_.run.mission_time_limit_s) + " s in " +
           r.state_reached;
  }
  return r.abort_reason;
}

MissionResult MissionFlight::result() const {
  MissionResult r = result_;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  const mission::MissionStats st = mission_.stats();
  r.flight.wall_contacts = static_cast<int>(vehicle_.physics().contacts().size());
  r.flight.duration_s = now_s();
  r.flight.rmse = errors_.summary();
  r.flight.max_lateral_error_m = errors_.max_abs_lateral();
  r.flight.wall_time_s = wall;
  r.flight.realtime_factor = wall > 0.0 ? r.flight.duration_s / wall : 0.0;
  if (r.flight.outcome.empty()) r.flight.outcome = "timeout";
  r.state_reached = std::string(to_string(mission_.state()));
  if (const auto& e = mission_.entrance(); e && e->valid) {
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
  if (r.failure_reason.empty() && r.flight.outcome != "success") {
    r.failure_reason = failure_reason(r);
  }
  return r;
}

void MissionFlight::write_map_file() {
  if (options_.flight.log_dir.empty()) return;
  const std::string path = options_.flight.log_dir + "/map.bt";
  map_codec::write_bt(mapping_.settled_mapper().occupancy().octree(), path);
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
