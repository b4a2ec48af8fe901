// TEST FIXTURE, not the vehicle: a scripted stand-in for tunnelfly-vehicle at the edge of the
// ground-only tests (map streaming and replay at volumes a real flight does not reach quickly,
// rate limiting, the WebSocket handshake). It speaks the real wire through the real adapter
// (transport::VehicleLink) and ships a real OctoMap of a straight 0.6 m tube via map_codec. The
// flight is scripted and the command policy is a minimal stand-in (FixturePolicy below); the real
// policy is vehicle/mission's, exercised by the tests against tunnelfly-vehicle. Wall clock.
//
//   fake_vehicle_fixture [--vehicle-id tf1] [--await-after 1.5] [--state-rate 20]
//                        [--tunnel-length 6] [--map-period 0.2] [--full-every 2]
//                        [--duration 0 (forever)]
#include <octomap/OcTree.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "common/map_codec/map_encoder.h"
#include "vehicle/transport/vehicle_link.h"

namespace {

using namespace tunnelfly;
using transport::VehicleLink;

// TEST FIXTURE policy, deliberately minimal: enough for the ground to relay accepted and rejected
// acks. Not the product's rules (those are mission::Mission::handle's).
struct FixtureDecision {
  bool execute = false;
  CommandAck ack;
};

FixtureDecision fixture_policy(const OperatorCommand& c, MissionState state,
                               const transport::VehicleLinkConfig& link) {
  const auto reject = [&](std::string why) {
    return FixtureDecision{false, {c.command_id, CommandResult::kRejected, std::move(why)}};
  };
  if (c.kind == CommandKind::kConfirmEntrance && state != MissionState::kAwaitOperator) {
    return reject("fixture: confirm only in AWAIT_OPERATOR");
  }
  if (c.kind == CommandKind::kSetSpeed &&
      (!std::isfinite(c.value) || c.value < link.speed_min_mps || c.value > link.speed_max_mps)) {
    return reject("fixture: speed outside the advertised range");
  }
  if (state == MissionState::kAbort && c.kind != CommandKind::kAbort) {
    return reject("fixture: aborted");
  }
  return {true, {c.command_id, CommandResult::kAccepted, "fixture: ok"}};
}

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

double wall_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

constexpr double kTunnelRadius = 0.3;  // [m] 0.6 m tunnel (paper)
constexpr double kAxisZ = 1.0;         // [m] tunnel axis height
constexpr double kResolution = 0.04;   // [m] map resolution (follow-up system)

struct Options {
  std::string vehicle_id = "tf1";
  double await_after_s = 1.5;
  double state_rate_hz = 20.0;
  double tunnel_length_m = 6.0;
  double map_period_s = 0.2;
  double reveal_step_m = 0.5;  // tunnel axis revealed per map update
  double full_every_m = 2.0;
  double duration_s = 0.0;
  int domain_id = 0;
};

// Reveals the tube wall a few decimetres of axis at a time (--reveal-step), as a mapping vehicle
// would.
class TunnelMap {
 public:
  explicit TunnelMap(double length_m) : tree_(kResolution), length_m_(length_m) {}

  // Adds the wall between x0 and x1; returns the voxel indices that changed.
  std::vector<Eigen::Vector3i> reveal(double x0, double x1) {
    std::vector<Eigen::Vector3i> changed;
    const int rings = static_cast<int>(std::ceil((x1 - x0) / kResolution));
    const int around = static_cast<int>(std::ceil(2 * M_PI * kTunnelRadius / kResolution));
    for (int i = 0; i < rings; ++i) {
      for (int k = 0; k < around; ++k) {
        const double a = 2 * M_PI * k / around;
        const octomap::point3d p(x0 + (i + 0.5) * kResolution, kTunnelRadius * std::cos(a),
                                 kAxisZ + kTunnelRadius * std::sin(a));
        const octomap::OcTreeKey key = tree_.coordToKey(p);
        tree_.updateNode(key, true);
        changed.emplace_back(int(key[0]) - 32768, int(key[1]) - 32768, int(key[2]) - 32768);
      }
    }
    return changed;
  }

  const octomap::OcTree& tree() const { return tree_; }
  double length_m() const { return length_m_; }

 private:
  octomap::OcTree tree_;
  double length_m_;
};

class FakeVehicle {
 public:
  explicit FakeVehicle(const Options& o)
      : options_(o), link_(make_link_config(o)), map_(o.tunnel_length_m) {}

  void run() {
    const double t0 = wall_s();
    double next_state = t0, next_map = t0, next_exec = t0;
    publish_static();
    std::printf("fake_vehicle_fixture: ready vehicle %s\n", options_.vehicle_id.c_str());
    std::fflush(stdout);
    while (!g_stop) {
      const double now = wall_s();
      if (options_.duration_s > 0 && now - t0 > options_.duration_s) break;
      link_.heartbeat(now);
      report_ground_link(now);
      handle_commands(now);
      fly(now, now - t0);
      if (now >= next_map) {
        publish_map(now);
        next_map += options_.map_period_s;
      }
      if (now >= next_state) {
        publish_state(now);
        next_state += 1.0 / options_.state_rate_hz;
      }
      if (now >= next_exec) {
        publish_executed(now);
        next_exec += 0.5;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const transport::LinkStats& st = link_.stats();
    std::printf("fake_vehicle_fixture: summary map_bytes=%zu writes_ok=%llu write_failures=%llu\n",
                map_bytes_, static_cast<unsigned long long>(st.writes_ok),
                static_cast<unsigned long long>(st.write_failures));
    std::fflush(stdout);
  }

 private:
  static transport::VehicleLinkConfig make_link_config(const Options& o) {
    transport::VehicleLinkConfig c;
    c.vehicle_id = o.vehicle_id;
    c.domain_id = o.domain_id;
    return c;
  }

  // One line per change of the vehicle's view of the ground link, as the real vehicle would act on
  // it (tests assert the ground's heartbeats never stop while it is attacked).
  void report_ground_link(double now) {
    const bool lost = link_.link_lost(now);
    if (std::isinf(link_.ground_heartbeat_age_s(now)) || lost == ground_lost_) return;
    ground_lost_ = lost;
    std::printf("fake_vehicle_fixture: ground link %s\n", lost ? "lost" : "up");
    std::fflush(stdout);
  }

  void set_state(MissionState to, double now, const std::string& why) {
    if (to == state_) return;
    link_.publish_event({0, now, state_, to, messages::EventLevel::kInfo, why});
    state_ = to;
  }

  void publish_static() {
    messages::TrajectorySample centre{1, messages::TrajectoryKind::kCentreLine, wall_s(), {}};
    for (double x = -0.5; x <= map_.length_m() + 1e-9; x += 0.25)
      centre.points.emplace_back(x, 0, kAxisZ);
    link_.publish_trajectory(centre);
    messages::MarkerSample markers{wall_s(), {1, 2, 3, 4}, {}, {0, 0, 0, 0}};
    for (double y : {-0.45, 0.45})
      for (double z : {kAxisZ - 0.45, kAxisZ + 0.45}) markers.p_world.emplace_back(0.0, y, z);
    markers_ = markers;
  }

  void publish_map(double now) {
    if (revealed_m_ >= map_.length_m()) return;
    const double x1 = std::min(map_.length_m(), revealed_m_ + options_.reveal_step_m);
    const auto changed = map_.reveal(revealed_m_, x1);
    revealed_m_ = x1;
    // First update (and every full_every_m of tunnel) as a full snapshot, the rest as regions.
    const bool full = !sent_full_ || std::fmod(x1, options_.full_every_m) < 1e-6;
    const map_codec::MapUpdate u =
        full ? encoder_.encode_full(map_.tree()) : encoder_.encode_region(map_.tree(), changed);
    // The encoder numbers every update; a full snapshot keeps the chain contiguous.
    map_bytes_ += u.zstd_bytes.size();
    if (!link_.publish_map(u, now)) {
      std::fprintf(stderr, "fake_vehicle_fixture: map write failed: %s\n",
                   link_.stats().last_write_error.c_str());
    }
    sent_full_ = true;
  }

  void publish_state(double now) {
    messages::StateSample s;
    s.t_s = now;
    s.p_world_body = p_;
    s.v_world = Vec3(speed_now_, 0, 0);
    s.mission_state = state_;
    s.speed_setpoint_mps = speed_setpoint_;
    s.clearance_m = kTunnelRadius - 0.2 + 0.01 * std::sin(now);
    s.tracked_features = 40 + static_cast<int>(10 * std::sin(now * 0.7));
    s.landmark_observations = 30 + static_cast<int>(10 * std::sin(now * 0.7));
    s.reprojection_rms_px = 0.5;
    s.estimator_health = "ok";
    link_.publish_state(s);
  }

  void publish_executed(double now) {
    executed_.push_back(p_);
    link_.publish_trajectory({++executed_id_, messages::TrajectoryKind::kExecuted, now, executed_});
  }

  void handle_commands(double now) {
    for (const OperatorCommand& c : link_.poll_commands()) {
      const FixtureDecision d = fixture_policy(c, state_, link_.config());
      if (d.execute) execute(c, now);
      link_.ack(d.ack);
    }
  }

  void execute(const OperatorCommand& c, double now) {
    switch (c.kind) {
      case CommandKind::kConfirmEntrance:
        set_state(MissionState::kApproach, now, "operator confirmed");
        break;
      case CommandKind::kSetSpeed:
        speed_setpoint_ = c.value;
        break;
      case CommandKind::kHold:
        held_ = true;
        break;
      case CommandKind::kResume:
        held_ = false;
        break;
      case CommandKind::kAbort:
        set_state(MissionState::kAbort, now, "operator abort");
        break;
    }
  }

  void fly(double now, double elapsed) {
    const double dt = last_fly_s_ > 0 ? now - last_fly_s_ : 0.0;
    last_fly_s_ = now;
    switch (state_) {
      case MissionState::kInit:
        set_state(MissionState::kTakeoffHover, now, "takeoff");
        break;
      case MissionState::kTakeoffHover:
        p_.z() = std::min(kAxisZ, p_.z() + dt * 2.0);
        if (elapsed > 0.3 * options_.await_after_s)
          set_state(MissionState::kLocaliseEntrance, now, "hovering");
        break;
      case MissionState::kLocaliseEntrance:
        localise(now, elapsed);
        break;
      case MissionState::kAwaitOperator:
        break;
      case MissionState::kApproach:
      case MissionState::kInTunnel:
      case MissionState::kExit:
        advance(now, dt);
        break;
      case MissionState::kHover:
      case MissionState::kAbort:
      case MissionState::kRecover:  // the fake never stops in the tunnel; here only for -Wswitch
      case MissionState::kStuck:
        speed_now_ = 0.0;
        break;
    }
  }

  void localise(double now, double elapsed) {
    const double progress = std::clamp(elapsed / options_.await_after_s, 0.0, 1.0);
    for (int& c : markers_.counts) c += 1;
    markers_.t_s = now;
    if (now - last_localise_pub_s_ > 0.2 ||
        progress >= 1.0) {  // the final estimate always goes out
      link_.publish_markers(markers_);
      link_.publish_entrance(
          {now, Vec3(0, 0, kAxisZ), Vec3::UnitX(), 0.5 + 0.45 * progress,
           progress < 1.0 ? "localising from 4 markers" : "localised from 4 markers"});
      last_localise_pub_s_ = now;
    }
    if (progress >= 1.0) set_state(MissionState::kAwaitOperator, now, "entrance localised");
  }

  void advance(double now, double dt) {
    speed_now_ = held_ ? 0.0 : speed_setpoint_;
    p_.x() += speed_now_ * dt;
    if (state_ == MissionState::kApproach && p_.x() >= 0.0)
      set_state(MissionState::kInTunnel, now, "entered");
    if (state_ == MissionState::kInTunnel && p_.x() >= map_.length_m())
      set_state(MissionState::kExit, now, "exit reached");
    if (state_ == MissionState::kExit && p_.x() >= map_.length_m() + 0.5)
      set_state(MissionState::kHover, now, "done");
  }

  Options options_;
  VehicleLink link_;
  TunnelMap map_;
  map_codec::MapEncoder encoder_;
  MissionState state_ = MissionState::kInit;
  bool ground_lost_ = true;  // until the first ground heartbeat
  Vec3 p_ = Vec3(-1.0, 0.0, 0.2);
  double speed_setpoint_ = 1.0;
  double speed_now_ = 0.0;
  bool held_ = false;
  double revealed_m_ = 0.0;
  bool sent_full_ = false;
  double last_fly_s_ = 0.0;
  double last_localise_pub_s_ = 0.0;
  messages::MarkerSample markers_;
  std::vector<Vec3> executed_;
  uint64_t executed_id_ = 0;
  std::size_t map_bytes_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"TEST FIXTURE: scripted vehicle for ground-station tests"};
  Options o;
  app.add_option("--vehicle-id", o.vehicle_id);
  app.add_option("--await-after", o.await_after_s, "Seconds until AWAIT_OPERATOR")
      ->check(CLI::PositiveNumber);
  app.add_option("--state-rate", o.state_rate_hz)->check(CLI::Range(1.0, 1000.0));
  app.add_option("--tunnel-length", o.tunnel_length_m)->check(CLI::Range(0.5, 500.0));
  app.add_option("--reveal-step", o.reveal_step_m, "Metres of tunnel per map update")
      ->check(CLI::Range(0.1, 20.0));
  app.add_option("--map-period", o.map_period_s)->check(CLI::Range(0.01, 10.0));
  app.add_option("--full-every", o.full_every_m, "Metres of tunnel between full snapshots")
      ->check(CLI::Range(0.5, 1e6));
  app.add_option("--duration", o.duration_s,
                 "Exit after this many seconds (0: run until signalled)");
  app.add_option("--domain", o.domain_id)->check(CLI::Range(0, 230));
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    FakeVehicle(o).run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake_vehicle_fixture: %s\n", e.what());
    return 2;
  }
  return 0;
}
