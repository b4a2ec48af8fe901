#include "vehicle/onboard/onboard_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/log/log.h"
#include "vehicle/estimation/visual_frame.h"

namespace tunnelfly::onboard {
namespace {

// --speed (MissionSetup::speed_mps) is the desired speed the mission starts with.
mission::MissionConfig with_speed(mission::MissionConfig c, double speed_mps) {
  c.speed_default_mps = speed_mps;
  return c;
}

}  // namespace

OnboardStack::OnboardStack(const OnboardConfig& config, const MissionSetup& setup,
                           Airframe& airframe, RgbdCameraDriver& camera, PoseEstimator& estimator)
    : airframe_(airframe),
      camera_(camera),
      estimator_(estimator),
      config_(config),
      setup_(setup),
      mapping_(config.mapping),
      localizer_(config.entrance),
      tracker_(config.features),
      controller_(config.se3),
      server_(config.trajectory),
      planner_(planner_on_map(config.planner, config.mapping)),
      mission_(with_speed(config.mission, setup.speed_mps), planner_, server_) {
  mission_.set_auto_confirm(setup.auto_confirm);
  const double tick_s = airframe.tick_s();
  tick_ns_ = std::llround(1e9 * tick_s);
  ticks_per_control_ = ticks_per_period(tick_s, config.control_rate_hz, "run.control_rate_hz");
  frame_period_ns_ = std::llround(1e9 * camera.frame_period_s());
  if (config.feature_rate_hz > 0.0) {
    feature_period_ns_ = std::llround(1e9 / config.feature_rate_hz);
  } else if (estimator.uses_frames()) {
    throw std::invalid_argument(
        "run.feature_rate_hz = 0, but the pose estimator tracks camera features: set a frame "
        "rate (e.g. 15 Hz)");
  }
  server_.hold(setup.p_world_start, setup.yaw_start_rad);
}

void OnboardStack::account(const char* module, std::chrono::steady_clock::time_point since) {
  stats_.module_wall_s[module] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void OnboardStack::tick() {
  for (const ImuSample& s : airframe_.take_imu()) estimator_.add_imu(s);
  const int64_t now_ns = tick_ * tick_ns_;
  controlled_ = tick_ % ticks_per_control_ == 0;
  if (controlled_) control_tick();
  if (now_ns >= next_frame_ns_) {
    next_frame_ns_ += frame_period_ns_;
    camera_tick();
  }
  ++tick_;
}

double OnboardStack::edf_clearance() const {
  const mapping::DistanceField& field = mapping_.distance_field();
  const Vec3& p = estimate_.state.p_world_body;
  return field.is_known(p) ? field.distance(p) : std::numeric_limits<double>::quiet_NaN();
}

void OnboardStack::control_tick() {
  auto t0 = std::chrono::steady_clock::now();
  const double t = now_s();
  estimate_ = estimator_.estimate(t);
  estimate_.tracked_features = tracked_features_;
  reference_ = server_.reference(t);
  const double dt = ticks_per_control_ * airframe_.tick_s();
  airframe_.flight_controller().send(controller_.compute(estimate_.state, reference_, dt));
  account("control", t0);
  mission_tick();
}

void OnboardStack::mission_tick() {
  auto t0 = std::chrono::steady_clock::now();
  mission::MissionInputs in;
  in.t_s = now_s();
  in.estimate = estimate_;
  in.entrance = entrance_;
  in.field = &mapping_.distance_field();
  in.tunnel_dimension_m = setup_.tunnel_dimension_m;
  in.clearance_m = edf_clearance();
  in.map_age_s = now_s() - map_updated_t_s_;
  mission_.update(in);
  for (auto& e : mission_.take_events()) {
    log::info(std::string(mission::to_string(e.kind)) + ": " + e.text);
    pending_events_.push_back(std::move(e));
  }
  account("mission_planning", t0);
}

// The feature rate, or every frame while fast (with hysteresis, so it does not flicker).
int64_t OnboardStack::tracking_period_ns() {
  const double speed = estimate_.state.v_world.norm();
  const double fast = config_.track_every_frame_above_mps;
  if (speed > fast) tracking_every_frame_ = true;
  if (speed < 0.8 * fast) tracking_every_frame_ = false;
  return tracking_every_frame_ ? std::min(frame_period_ns_, feature_period_ns_)
                               : feature_period_ns_;
}

void OnboardStack::track_features(const GreyFrame& grey, const DepthFrame& depth) {
  auto t0 = std::chrono::steady_clock::now();
  const estimation::FeatureTrackResult r =
      tracker_.track(grey, estimator_.predict_features(grey.t_s, grey.intrinsics, grey.extrinsics));
  account("feature_tracking", t0);
  if (estimator_.uses_frames()) {
    t0 = std::chrono::steady_clock::now();
    estimator_.add_frame(
        estimation::make_visual_frame(tracker_.features(), r.tracked, grey, depth));
    account("estimator_frames", t0);
  }
  if (r.tracked == 0 && r.detected_new == r.total) return;  // the first frame only detects
  tracked_features_ = r.tracked;
  // The paper's metric: the minimum over the flight in the tunnel.
  const MissionState s = mission_.state();
  if (s == MissionState::kInTunnel || s == MissionState::kExit) {
    int& m = stats_.min_tracked_features;
    m = m < 0 ? r.tracked : std::min(m, r.tracked);
  }
}

// The worker's thread-CPU per frame (on a shared machine wall time is mostly other processes),
// and the main thread's wall time spent waiting for it at hand-over (and copying the snapshot).
void OnboardStack::collect_mapping_costs() {
  for (const mapping::MapperTimings& t : mapping_.take_timings()) {
    stats_.mapping_ms.add(t.total_time.cpu_ms);
    stats_.mapping_stage_ms["lift"].add(t.lift_time.cpu_ms);
    stats_.mapping_stage_ms["filter"].add(t.filter_time.cpu_ms);
    stats_.mapping_stage_ms["octomap"].add(t.octomap_time.cpu_ms);
    stats_.mapping_stage_ms["edf"].add(t.edf_time.cpu_ms);
    stats_.module_wall_s["mapping_cpu"] += t.total_time.cpu_ms * 1e-3;
    stats_.module_wall_s["mapping_worker_wall"] += t.total_time.wall_ms * 1e-3;
  }
  stats_.module_wall_s["mapping_wait"] = mapping_.stats().handover_wall_s;
  if (mapping_.stats().frames != map_frames_seen_) {
    map_frames_seen_ = mapping_.stats().frames;
    map_updated_t_s_ = now_s();
  }
}

// The frame goes to the mapping worker unless it is too rough to be a surface; it is rendered while
// the worker inserts the previous frame, which submit() hands over first. With keep_copy the
// caller still reads `depth` (the localiser), so the mapper gets a copy.
void OnboardStack::map_frame(DepthFrame& depth, bool keep_copy) {
  if (!mapping::depth_frame_usable(depth, config_.depth_quality)) {
    ++stats_.depth_frames_rejected;  // mapped as if it never came
    mapping_.idle_tick();
    return;
  }
  mapping_.submit(keep_copy ? depth : std::move(depth), estimate_.state.p_world_body,
                  estimate_.state.q_world_body);
}

void OnboardStack::camera_tick() {
  const double t = now_s();
  const int64_t now_ns = std::llround(t * 1e9);
  const bool stalled = setup_.mapping_stalled && setup_.mapping_stalled(t);
  if (!camera_.frame_arrived()) {
    if (!stalled) mapping_.idle_tick();
    collect_mapping_costs();
    return;
  }
  const bool map =
      !stalled && mapping_.frame_due(t, estimate_.state.p_world_body, estimate_.state.q_world_body);
  const bool localise = mission_.wants_entrance_localisation();
  const bool track = feature_period_ns_ > 0 && now_ns >= next_feature_ns_;
  if (!map && !stalled) mapping_.idle_tick();
  if (!map && !localise && !track) {  // nobody needs this frame: do not fetch it
    collect_mapping_costs();
    return;
  }
  auto t0 = std::chrono::steady_clock::now();
  DepthFrame depth = camera_.depth();
  account("render_depth", t0);
  if (map) map_frame(depth, localise || (track && estimator_.uses_frames()));
  collect_mapping_costs();
  if (!localise && !track) return;
  t0 = std::chrono::steady_clock::now();
  const GreyFrame grey = camera_.grey();
  account("render_grey", t0);
  if (track) {
    next_feature_ns_ = now_ns + tracking_period_ns() - frame_period_ns_ / 2;
    track_features(grey, depth);
  }
  if (!localise) return;
  t0 = std::chrono::steady_clock::now();
  localizer_.add_frames(grey, depth, estimate_.state.p_world_body, estimate_.state.q_world_body);
  entrance_ = localizer_.estimate();
  account("entrance_localisation", t0);
}

CommandAck OnboardStack::handle_command(const OperatorCommand& command) {
  CommandAck ack = mission_.handle(command, now_s());
  for (auto& e : mission_.take_events()) pending_events_.push_back(std::move(e));
  return ack;
}

std::vector<mission::MissionEvent> OnboardStack::take_events() {
  std::vector<mission::MissionEvent> out;
  out.swap(pending_events_);
  return out;
}

}  // namespace tunnelfly::onboard
