// ATTACKER at the edge of the security tests, not part of the product: a third process on the DDS
// domain that tries the attacks of docs/security.md that worked before DDS Security. With whatever identity and
// profile its environment gives it (none, the observer's, a rogue CA's) it tries to publish, for
// --duration seconds at 20 Hz: set_speed 2.5 and confirm_entrance to the vehicle (with a made-up
// and with a guessed ground session), a fake vehicle heartbeat and state at (100, 100, 100)
// claiming HOVER, and a forged ground heartbeat. It prints one line per writer it could or could
// not create ("writer tunnelfly/command: created" / "...: refused: <reason>") and "done".
//
//   dds_intruder --vehicle-id ID --domain N [--identity observer] [--duration 3]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <thread>

#include "common/messages/wire.h"

namespace {

using namespace tunnelfly;
using messages::Topic;

std::optional<dds_entity_t> try_writer(messages::Participant& p, Topic t) {
  try {
    const dds_entity_t w = p.create_writer(t);
    std::printf("writer %s: created\n", messages::topic_qos(t).name);
    return w;
  } catch (const std::exception& e) {
    std::printf("writer %s: refused: %s\n", messages::topic_qos(t).name, e.what());
    return std::nullopt;
  }
}

messages::CommandSample command(const std::string& vehicle_id, uint64_t id, CommandKind kind,
                                double value, uint64_t session) {
  messages::CommandSample c;
  c.vehicle_id = vehicle_id;
  c.session_id = session;
  c.command = {id, kind, value, "mallory"};
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS intruder (security test attacker)"};
  std::string vehicle_id = "tf1";
  int domain = 0;
  std::string identity = "observer";
  double duration_s = 3.0;
  app.add_option("--vehicle-id", vehicle_id);
  app.add_option("--domain", domain)->check(CLI::Range(0, 230));
  app.add_option("--identity", identity)->check(CLI::IsMember({"observer", "ground", "vehicle"}));
  app.add_option("--duration", duration_s)->check(CLI::Range(0.1, 60.0));
  CLI11_PARSE(app, argc, argv);
  setenv("TUNNELFLY_DDS_IDENTITY", identity.c_str(), 1);
  try {
    messages::Participant p(static_cast<uint32_t>(domain), messages::DdsIdentity::kObserver);
    const auto cmd = try_writer(p, Topic::kCommand);
    const auto ground_hb = try_writer(p, Topic::kGroundHeartbeat);
    const auto vehicle_hb = try_writer(p, Topic::kVehicleHeartbeat);
    const auto state = try_writer(p, Topic::kState);
    std::fflush(stdout);
    uint64_t id = 1000;
    const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    for (uint64_t seq = 1; std::chrono::steady_clock::now() < t_end; ++seq) {
      if (cmd) {
        for (uint64_t session : {uint64_t{0}, uint64_t{0xdeadbeef}}) {
          messages::write_command(*cmd, command(vehicle_id, ++id, CommandKind::kSetSpeed, 2.5, session));
          messages::write_command(*cmd, command(vehicle_id, ++id, CommandKind::kConfirmEntrance, 0.0, session));
        }
      }
      messages::HeartbeatSample hb;
      hb.vehicle_id = vehicle_id;
      hb.session_id = 0xbad;
      hb.seq = seq;
      hb.speed_min_mps = 0.1;
      hb.speed_max_mps = 99.0;
      if (ground_hb) messages::write_heartbeat(*ground_hb, hb);
      if (vehicle_hb) messages::write_heartbeat(*vehicle_hb, hb);
      if (state) {
        messages::StateSample s;
        s.p_world_body = Vec3(100, 100, 100);
        s.mission_state = MissionState::kHover;
        s.estimator_health = "ok";
        messages::write_state(*state, vehicle_id, s);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  } catch (const std::exception& e) {
    std::printf("participant refused: %s\n", e.what());
  }
  std::printf("done\n");
  return 0;
}
