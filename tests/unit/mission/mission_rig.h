#pragma once
// Test rig: a real TunnelPlanner and TrajectoryServer around the Mission, a "vehicle" that follows
// the reference exactly (the server's reference is fed back as the pose estimate), an entrance
// localiser stand-in and an analytic distance field. Fakes only at the test's edges.
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/params/param_set.h"
#include "tests/unit/mission/square_tube.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/mission/mission.h"
#include "vehicle/planning/tunnel_planner.h"

namespace tunnelfly::mission::testing {

inline control::TrajectoryServerConfig default_server_config() {
  ParamSet params;
  control::TrajectoryServerConfig config;
  control::declare_params(params, config);
  return config;
}

inline MissionConfig default_mission_config() {
  ParamSet params;
  MissionConfig config;
  declare_params(params, config);
  return config;
}

struct MissionRig {
  static constexpr double kDt = 0.01;  // update period [s] (100 Hz, a control tick)
  static constexpr double kD = 0.6;    // tunnel dimension [m]

  explicit MissionRig(MissionConfig config = default_mission_config(), double tunnel_length = 4.0)
      : tube(0.0, tunnel_length, 0.5 * kD),
        field(&tube),
        planner(planning::PlannerConfig{}),
        server(default_server_config()),
        mission(config, planner, server) {
    entrance.valid = true;
    entrance.status = "4 of 4 markers";
    entrance.center_world = Vec3(0, 0, 0);
    entrance.normal_world = Vec3::UnitX();
    entrance.confidence = 0.95;
    vehicle.p_world_body = Vec3(-3.0, 0.4, 0.2);  // hovering in front of the tunnel
  }

  // One tick: the vehicle takes the reference, then the mission sees it.
  void tick() {
    t = (++ticks) * kDt;
    const ReferenceState ref = server.reference(t);
    if (ticks > 1) {
      vehicle.p_world_body = ref.p_world;
      vehicle.v_world = ref.v_world;
      vehicle.q_world_body = Quat(Eigen::AngleAxisd(ref.yaw_rad, Vec3::UnitZ()));
    }
    vehicle.t_s = t;
    MissionInputs in;
    in.t_s = t;
    in.estimate.state = vehicle;
    in.estimate.healthy = healthy;
    in.estimate.health = healthy ? "ok" : "features lost";
    if (mission.wants_entrance_localisation())
      in.entrance = entrance_visible ? entrance : EntranceEstimate{};
    in.field = &field;
    in.tunnel_dimension_m = kD;
    in.clearance_m =
        clearance_override ? *clearance_override : field.distance(vehicle.p_world_body);
    mission.update(in);
    collect_events();
    if (on_tick) on_tick(*this);
  }

  // Ticks until pred() holds or t_max passes; returns whether pred() held.
  bool run_until(const std::function<bool()>& pred, double t_max) {
    while (t < t_max) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  bool run_until_state(MissionState s, double t_max) {
    return run_until([&] { return mission.state() == s; }, t_max);
  }
  void run_for(double duration) {
    const double t_end = t + duration;
    while (t < t_end - 1e-9) tick();
  }

  OperatorCommand command(CommandKind kind, double value = 0.0) {
    return {++next_id, kind, value, "test-operator"};
  }
  CommandAck send(CommandKind kind, double value = 0.0) {
    const CommandAck ack = mission.handle(command(kind, value), t);
    collect_events();
    return ack;
  }

  void collect_events() {
    static const bool verbose = std::getenv("TUNNELFLY_MISSION_VERBOSE") != nullptr;
    for (MissionEvent& e : mission.take_events()) {
      if (verbose) {
        std::cout << "  t=" << e.t_s << " [" << to_string(e.kind) << "] " << to_string(e.to) << ": "
                  << e.text << "\n";
      }
      events.push_back(std::move(e));
    }
  }
  // All event texts, one a line (for assertion messages).
  std::string events_text() const {
    std::string s;
    for (const MissionEvent& e : events) {
      s += std::to_string(e.t_s) + " " + std::string(to_string(e.to)) + ": " + e.text + "\n";
    }
    return s;
  }
  bool has_event_containing(const std::string& needle) const {
    for (const MissionEvent& e : events) {
      if (e.text.find(needle) != std::string::npos) return true;
    }
    return false;
  }

  std::vector<MissionState> state_sequence() const {
    std::vector<MissionState> seq;
    for (const MissionEvent& e : events) {
      if (e.kind == MissionEvent::Kind::kStateChange) seq.push_back(e.to);
    }
    return seq;
  }
  std::string last_state_text() const {
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      if (it->kind == MissionEvent::Kind::kStateChange) return it->text;
    }
    return "";
  }

  SquareTube tube;
  SwitchableField field;
  planning::TunnelPlanner planner;
  control::TrajectoryServer server;
  Mission mission;
  EntranceEstimate entrance;
  bool entrance_visible = true;
  bool healthy = true;
  std::optional<double> clearance_override;
  RigidBodyState vehicle;
  std::function<void(MissionRig&)> on_tick;
  std::vector<MissionEvent> events;
  double t = 0.0;
  long ticks = 0;
  uint64_t next_id = 0;
};

// Runs until the vehicle has come to rest (reference speed ~0) and stays so for a while.
inline void settle(MissionRig& rig, double max_s = 10.0) {
  const double t_end = rig.t + max_s;
  int still = 0;
  while (rig.t < t_end && still < 50) {
    rig.tick();
    still = rig.vehicle.v_world.norm() < 1e-6 ? still + 1 : 0;
  }
}

inline bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace tunnelfly::mission::testing
