// DDS Security end to end (docs/security.md): the REAL tunnelfly-vehicle and tunnelfly-ground on the
// secure profile, the WebSocket client playing the operator, and dds_intruder (a test ATTACKER)
// trying as a third process what worked before: commanding the vehicle and faking its telemetry.
// Three attackers: no security at all, a valid identity without publish rights (observer), and a
// forged "ground" identity from a rogue CA with the same subject name. None may move the vehicle,
// change its speed, or put a fake vehicle on the dashboard; the real operator keeps control.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <unistd.h>

#include "tests/integration/ground_test_support.h"

namespace tunnelfly::testing {
namespace {

using nlohmann::json;

constexpr double kToAwaitS = 120.0;
constexpr double kVehicleSpeedMps = 0.8;

std::string intruder_output(const Isolation& iso, const std::map<std::string, std::string>& env,
                            const std::string& identity) {
  ChildProcess intruder({built_program("tests/integration/dds_intruder"), "--vehicle-id",
                         iso.vehicle_id, "--domain", std::to_string(iso.domain), "--identity",
                         identity, "--duration", "3"},
                        env);
  EXPECT_TRUE(intruder.wait_for_line("done", 60.0).has_value()) << intruder.output();
  return intruder.output();
}

// A CA of the attacker's own with a "ground" identity of the same subject name as ours.
std::map<std::string, std::string> rogue_ca_env() {
  const std::string dir = built_program("tests/integration/rogue_ca_" + std::to_string(getpid()));
  const std::string cmd = "bash " + std::string(std::getenv("TUNNELFLY_SOURCE_DIR")) +
                          "/deploy/make-dds-identities.sh " + dir + " 2 > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::map<std::string, std::string> env = dds_env(DdsSecurity::kSecure);
  env["TUNNELFLY_DDS_SECURITY_DIR"] = dir;
  return env;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(DdsSecurity, AThirdProcessCannotCommandTheVehicleOrFakeItsTelemetry) {
  Isolation iso;
  auto vehicle = start_real_vehicle(iso, kVehicleSpeedMps);
  GroundProcess ground(iso);
  ASSERT_TRUE(ground.started()) << ground.process().output();
  Operator op(ground.port());
  ASSERT_TRUE(op.connected()) << op.ws().connect_error();
  ASSERT_TRUE(op.wait_state("AWAIT_OPERATOR", kToAwaitS)) << "last state " << op.last_state();
  const std::size_t before = op.ws().messages().size();

  // No security: it creates its writers, but the secure participants never match it.
  const std::string plain = intruder_output(iso, dds_env(DdsSecurity::kPlain), "observer");
  EXPECT_TRUE(contains(plain, "writer tunnelfly/command: created")) << plain;
  // A valid identity without publish rights: access control refuses every writer.
  const std::string observer = intruder_output(iso, dds_env(DdsSecurity::kSecure), "observer");
  EXPECT_TRUE(contains(observer, "writer tunnelfly/command: refused")) << observer;
  EXPECT_TRUE(contains(observer, "writer tunnelfly/state: refused")) << observer;
  EXPECT_TRUE(contains(observer, "Not Allowed By Security")) << observer;
  // A forged ground from another CA: its writers exist locally, authentication fails remotely.
  const std::string rogue = intruder_output(iso, rogue_ca_env(), "ground");
  EXPECT_TRUE(contains(rogue, "done")) << rogue;

  // THEN nothing the attackers sent reached the vehicle or the dashboard.
  const std::vector<json> ms = op.ws().messages();
  int states = 0;
  for (std::size_t i = before; i < ms.size(); ++i) {
    const json& m = ms[i];
    if (!m.is_object()) continue;
    const std::string type = m.value("type", "");
    if (type == "state") {
      ++states;
      const json p = m["p"];
      EXPECT_LT(std::abs(p[0].get<double>()), 50.0) << m.dump();
      EXPECT_EQ(m.value("mission_state", ""), "AWAIT_OPERATOR") << m.dump();
      EXPECT_NEAR(m.value("speed_setpoint_mps", 0.0), kVehicleSpeedMps, 1e-9) << m.dump();
    } else if (type == "link") {
      EXPECT_LE(m.value("speed_max_mps", 0.0), 2.5) << m.dump();
    } else if (type == "event") {
      EXPECT_FALSE(contains(m.dump(), "mallory")) << m.dump();
    }
  }
  EXPECT_GT(states, 20);  // the real vehicle kept streaming through the attacks
  // AND the real operator still commands the vehicle.
  const json ack = op.command("set_speed", 1.0);
  EXPECT_EQ(ack.value("result", ""), "accepted") << ack.dump();
  ASSERT_TRUE(op.ws().wait_until(
      [](const std::vector<json>& all) {
        const json s = find_last(all, "state");
        return !s.is_null() && std::abs(s.value("speed_setpoint_mps", 0.0) - 1.0) < 1e-9;
      },
      10.0));
}

}  // namespace
}  // namespace tunnelfly::testing
